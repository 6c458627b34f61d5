//DTI::Dec
// Tangents transform with the model-view matrix itself (not its inverse transpose).
uniform mat3 dtiTangentMatrix;
uniform mat4 dtiMCVCMatrix;
//DTI::Impl
  dtiTangentVCVSOutput = dtiTangentMatrix * dtiTangentMC;
  dtiVertexVCVSOutput = (dtiMCVCMatrix * vertexMC).xyz;
