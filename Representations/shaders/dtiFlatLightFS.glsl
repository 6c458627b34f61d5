//DTI::Impl
  // Shadows without line lighting: VTK's flat colours, the diffuse part dimmed in shadow.
  gl_FragData[0] = vec4(ambientColor + dtiLit * diffuseColor, opacity);
