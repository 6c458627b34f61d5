//VTK::System::Dec

// Stores, per texel, the line nearest to the light: R = fiber id + 1 (0 stays "no line"), G =
// (segment id mod 2^16) << 16 | its depth along the light in 16 bits. One texel then answers the
// main pass's whole question (whose line, and is it in front) with one read of 8 bytes: on a
// software rasterizer the shadows' cost is the cache misses of those reads, one per texture.
flat in uvec2 dtiIds;
out uvec2 dtiShadowIdsOut;

void main()
{
  uint depth16 = uint(clamp(gl_FragCoord.z, 0.0, 1.0) * 65535.0 + 0.5);
  dtiShadowIdsOut = uvec2(dtiIds.x, ((dtiIds.y & 0xffffu) << 16u) | depth16);
}
