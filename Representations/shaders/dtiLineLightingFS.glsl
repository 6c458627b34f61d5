//DTI::Dec
uniform float dtiSpecularIntensity;
uniform vec3 dtiSpecularColor;
uniform float dtiSpecularPower;
//DTI::Impl
  // Line lighting, Peeters et al. 2006 Eqs. 2-4 (after Stalling, Zoeckler and Hege): a line
  // has a plane of normals; N is the one in the plane of T and L that maximizes L.N and V.R.
  // dtiT, dtiV, dtiLT, dtiVT and dtiLit (1, or less in shadow) come before this snippet.
  float dtiLN = sqrt(max(0.0, 1.0 - dtiLT * dtiLT));                         // Eq. 3
  float dtiVR = dtiLN * sqrt(max(0.0, 1.0 - dtiVT * dtiVT)) - dtiLT * dtiVT; // Eq. 4
  float dtiSpecularTerm = dtiVR > 0.0 ? pow(dtiVR, dtiSpecularPower) : 0.0;
  // Eq. 2: I = ka + kd (L.N) + ks (V.R)^n, with ka, kd in ambientColor and diffuseColor.
  vec3 dtiColor = ambientColor +
    dtiLit * (dtiLN * diffuseColor + dtiSpecularTerm * dtiSpecularIntensity * dtiSpecularColor);
  gl_FragData[0] = vec4(dtiColor, opacity);
