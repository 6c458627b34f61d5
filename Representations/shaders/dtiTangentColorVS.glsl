//DTI::Impl
  // Model coordinates: the data's own axes, as in direction-encoded colour maps.
  dtiTangentColorVSOutput = abs(dtiTangentMC);
