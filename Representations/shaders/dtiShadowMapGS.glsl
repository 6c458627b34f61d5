//VTK::System::Dec

// Wide lines of the shadow-map pass: each segment becomes a quad dtiHalfWidthNDC * 2 wide in
// the map (orthographic light, w = 1), extended by half its width at both ends so that the
// joints of a polyline leave no gaps (the overlap is the fiber's own, inside the lookup's
// self-window). Core profile contexts such as ParaView's GUI refuse glLineWidth > 1, so the
// rasterizer cannot be asked for wide lines; this stage is compiled in only when the map's
// lines are wider than one texel.
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;

uniform float dtiHalfWidthNDC;
flat in uvec2 dtiIdsVS[];
flat out uvec2 dtiIds;

// Segments shorter than this in the map's coordinates (in which the data's bounding sphere has
// radius 1, isotropically: ~1e-6 of the data's size, the resolution of float positions) are
// degenerate: a zero-length fiber (all points identical) draws nothing on screen, so it must
// not cast a shadow either.
const float dtiDegenerateLength = 1e-6;

void main()
{
  vec3 segment = gl_in[1].gl_Position.xyz - gl_in[0].gl_Position.xyz;
  if (dot(segment, segment) <= dtiDegenerateLength * dtiDegenerateLength)
  {
    return; // nothing emitted
  }
  vec2 p0 = gl_in[0].gl_Position.xy;
  vec2 p1 = gl_in[1].gl_Position.xy;
  vec2 d = p1 - p0;
  float len = length(d);
  // A segment seen end-on from the light (not degenerate: it has a length along the light)
  // covers a square of the line's width.
  vec2 t = len > 0.0 ? d / len : vec2(1.0, 0.0);
  vec2 along = t * dtiHalfWidthNDC;
  vec2 across = vec2(-t.y, t.x) * dtiHalfWidthNDC;
  float z0 = gl_in[0].gl_Position.z;
  float z1 = gl_in[1].gl_Position.z;
  // Flat ids of the provoking (last) vertex, as a one-texel line would have them.
  uvec2 ids = dtiIdsVS[1];
  dtiIds = ids;
  gl_Position = vec4(p0 - along + across, z0, 1.0);
  EmitVertex();
  dtiIds = ids;
  gl_Position = vec4(p0 - along - across, z0, 1.0);
  EmitVertex();
  dtiIds = ids;
  gl_Position = vec4(p1 + along + across, z1, 1.0);
  EmitVertex();
  dtiIds = ids;
  gl_Position = vec4(p1 + along - across, z1, 1.0);
  EmitVertex();
  EndPrimitive();
}
