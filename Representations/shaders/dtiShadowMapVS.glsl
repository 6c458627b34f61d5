//VTK::System::Dec

// Shadow-map pass of the illuminated lines (Peeters et al. 2006, section 4.2): the lines as
// seen from the light, each fragment carrying its line's identity instead of a colour.
in vec4 vertexMC;
// (fiber id & 0xffff, fiber id >> 16, index of the vertex in its fiber), exact in floats.
in vec3 dtiFiberIdsMC;
uniform mat4 dtiMCLightMatrix;
// Flat: a segment takes the ids of its provoking (last) vertex, i.e. segment id = index of
// its end point, the same rule the main pass uses. With wide lines the geometry stage
// (dtiShadowMapGS.glsl) passes them on.
#ifdef DTI_WIDE_LINES
flat out uvec2 dtiIdsVS;
#define dtiIds dtiIdsVS
#else
flat out uvec2 dtiIds;
#endif
//DTI::FiberIds

void main()
{
  gl_Position = dtiMCLightMatrix * vertexMC;
  dtiIds = dtiPackFiberIds(dtiFiberIdsMC);
}
