//DTI::Impl
  // After VTK's colour code: |T| replaces the colour, the opacity stays.
  vec3 dtiTangentRGB = length(dtiTangentColorVSOutput) > 0.0
    ? normalize(dtiTangentColorVSOutput) : vec3(0.5);
  ambientColor = ambientIntensity * dtiTangentRGB;
  diffuseColor = diffuseIntensity * dtiTangentRGB;
