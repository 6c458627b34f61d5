//DTI::Dec
// Unit tangent per vertex (vtkDTILineAttributes' "dtiTangent"), model coordinates.
in vec3 dtiTangentMC;
