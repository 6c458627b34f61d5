//DTI::Impl
  // In shadow the diffuse and specular terms are dimmed (section 4.2), by the shadowed fraction
  // of the light's footprint, with |T x L| = sin(T, L) for the footprint's elongation.
  dtiLit = 1.0 - dtiShadowStrength *
    dtiShadowFraction(sqrt(max(0.0, 1.0 - dtiLT * dtiLT)));
