// (fiber id + 1, segment id) from the "dtiFiberIds" attribute of vtkDTILineAttributes:
// (fiber id & 0xffff, fiber id >> 16, index of the vertex in its fiber), floats that hold
// integers exactly. 0 stays free for "no line" in the shadow map. Shared by the shadow-map pass
// (dtiShadowMapVS.glsl) and the main pass (dtiShadowVS.glsl).
uvec2 dtiPackFiberIds(vec3 ids)
{
  return uvec2(uint(ids.x) + (uint(ids.y) << 16u) + 1u, uint(ids.z));
}
