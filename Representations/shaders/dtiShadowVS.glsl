//DTI::Dec
in vec3 dtiFiberIdsMC;
uniform mat4 dtiMCLightMatrix;
//DTI::FiberIds
//DTI::Impl
  dtiLightCoordVSOutput = (dtiMCLightMatrix * vertexMC).xyz * 0.5 + 0.5;
  dtiIdsVSOutput = dtiPackFiberIds(dtiFiberIdsMC);
