//VTK::System::Dec

// Stores (fiber id + 1, segment id) of the line nearest to the light; 0 stays "no line".
flat in uvec2 dtiIds;
out uvec2 dtiShadowIdsOut;

void main()
{
  dtiShadowIdsOut = dtiIds;
}
