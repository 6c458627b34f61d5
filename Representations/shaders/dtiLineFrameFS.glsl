//DTI::Dec
uniform vec3 dtiLightDirectionVC; // toward the light
//DTI::Impl
  // The line's frame at this fragment, shared by line lighting and the shadow test: unit
  // tangent T (zero on a fiber of zero length, which then counts as perpendicular to every
  // direction), V toward the camera, L (dtiLightDirectionVC) toward the light.
  vec3 dtiT = dtiTangentVCVSOutput;
  float dtiTLength = length(dtiT);
  dtiT = dtiTLength > 0.0 ? dtiT / dtiTLength : vec3(0.0);
  vec3 dtiV = cameraParallel == 1 ? vec3(0.0, 0.0, 1.0) : normalize(-dtiVertexVCVSOutput);
  float dtiLT = dot(dtiLightDirectionVC, dtiT);
  float dtiVT = dot(dtiV, dtiT);
  float dtiLit = 1.0;
