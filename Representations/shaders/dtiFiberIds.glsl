// (fiber id + 1, segment id) from the "dtiFiberIds" attribute of vtkDTILineAttributes:
// (fiber id & 0xffff, fiber id >> 16, index of the vertex in its fiber), floats that hold
// integers exactly. 0 stays free for "no line" in the shadow map. dtiFiberIdOffset makes the
// ids unique across the representations that share a view's shadow map (each caster's fibers
// start after the previous casters' fibers). Shared by the shadow-map pass
// (dtiShadowMapVS.glsl) and the main pass (dtiShadowVS.glsl).
uniform int dtiFiberIdOffset;
uvec2 dtiPackFiberIds(vec3 ids)
{
  return uvec2(uint(ids.x) + (uint(ids.y) << 16u) + uint(dtiFiberIdOffset) + 1u, uint(ids.z));
}
