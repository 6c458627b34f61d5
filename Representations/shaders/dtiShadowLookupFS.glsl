// Id shadow map lookup (Peeters et al. 2006, section 4.2), declarations of the main pass.
// Per texel, the line nearest the light: (fiber id + 1, (segment id mod 2^16) << 16 | depth16),
// its depth along the light in 16 bits only to order casters (dtiShadowMapFS.glsl).
uniform usampler2D dtiShadowIds;
uniform float dtiShadowMapSize;    // texels per side
uniform float dtiShadowStrength;   // 0: no darkening, 1: only ambient light in shadow
// World distance within which the fragment's own fiber counts as itself: half the shadow line
// width plus the reach of the filter taps.
uniform float dtiSelfReach;
uniform float dtiSegmentLength;    // typical segment length of the data (world units)
in vec3 dtiLightCoordVSOutput;     // light texture coordinates (xy) and depth (z), in [0, 1]
flat in uvec2 dtiIdsVSOutput;      // this fragment's (fiber id + 1, segment id)

// 1 when the texel holds a line in front of this fragment that is not the fragment's own
// neighbourhood: another fiber, or a part of the same fiber more than selfWindow segments away
// (a fiber that folds back does shadow itself). Ids alone decide self-shadowing, so no depth
// bias is needed; the depth only rejects lines behind the fragment, which a filter tap beside
// the fragment's own footprint can see.
float dtiOccluded(ivec2 texel, uint selfWindow, float depth)
{
  texel = clamp(texel, ivec2(0), ivec2(int(dtiShadowMapSize) - 1));
  uvec2 stored = texelFetch(dtiShadowIds, texel, 0).rg;
  if (stored.x == 0u)
  {
    return 0.0;
  }
  if (stored.x == dtiIdsVSOutput.x)
  {
    // Segment ids compare modulo 2^16 (the window is at most 2^15): only a fiber that comes
    // back over itself exactly a multiple of 65536 segments later would be taken for itself.
    uint d = ((stored.y >> 16u) - dtiIdsVSOutput.y) & 0xffffu;
    d = min(d, 65536u - d);
    if (d <= selfWindow)
    {
      return 0.0;
    }
  }
  uint own16 = uint(clamp(depth, 0.0, 1.0) * 65535.0 + 0.5);
  return (stored.y & 0xffffu) < own16 ? 1.0 : 0.0;
}

// Fraction of the light blocked at this fragment: the occlusion of the 4 texels around its
// light-space position, bilinearly weighted (percentage-closer filtering on ids), so a larger
// map sharpens the shadow's edges without moving them. sinLT = |L x T|: a segment seen end-on
// from the light covers its neighbours' texels over a longer arc, hence the wider window.
float dtiShadowFraction(float sinLT)
{
  float reach = dtiSelfReach / (max(dtiSegmentLength, 1e-30) * max(sinLT, 0.02));
  uint selfWindow = uint(min(1.0 + ceil(reach), 32768.0));
  vec2 t = dtiLightCoordVSOutput.xy * dtiShadowMapSize - 0.5;
  float depth = dtiLightCoordVSOutput.z;
  // Where one screen pixel spans a texel of the map or more, the 4-tap filter smooths below the
  // pixel's own size: the nearest texel alone draws the same shadow (its place still exact, its
  // edge as sharp as the pixels allow) for a quarter of the texture reads, which is most of the
  // shadows' cost on a software rasterizer. Finer than that, the filter keeps edges smooth.
  vec2 footprint = fwidth(t);
  if (min(footprint.x, footprint.y) >= 1.0)
  {
    return dtiOccluded(ivec2(floor(t + 0.5)), selfWindow, depth);
  }
  ivec2 base = ivec2(floor(t));
  vec2 w = t - floor(t);
  float o00 = dtiOccluded(base, selfWindow, depth);
  float o10 = dtiOccluded(base + ivec2(1, 0), selfWindow, depth);
  float o01 = dtiOccluded(base + ivec2(0, 1), selfWindow, depth);
  float o11 = dtiOccluded(base + ivec2(1, 1), selfWindow, depth);
  return mix(mix(o00, o10, w.x), mix(o01, o11, w.x), w.y);
}
