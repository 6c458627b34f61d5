// vtkDTIImplicitRegions.h: ParaView's implicit functions (the Box, Sphere, Plane and Cylinder
// that the Clip filter offers, with their 3D widgets) as the VTK-free regions of
// Filters/Core/DTIRegion.h, for DTI Fiber Tracking and DTI Fiber Selection.
//
// Why a conversion and not vtkImplicitFunction::FunctionValue: "passes through" is decided on
// segments, exactly (DTIRegion.h), which needs the shape, not only its function's sign at the
// vertices. The conversion is checked against FunctionValue at the shape's own landmarks, so
// that a subclass that changes the function's meaning is refused instead of misread.
#pragma once

#include "DTIRegion.h"

#include <string>

class vtkImplicitFunction;

namespace dtivtk
{
/// `function` (vtkBox and vtkPVBox, vtkSphere, vtkPlane and vtkPVPlane with its Offset,
/// vtkCylinder and vtkPVCylinder; each with its linear Transform) as a region. False with why
/// for any other implicit function, a non-linear transform or a degenerate shape.
bool RegionOf(vtkImplicitFunction* function, dti::Region& region, std::string& why);

/// Appends the region of `function` (null: nothing) to `regions`; false with why.
bool AddRegion(vtkImplicitFunction* function, const char* role, std::vector<dti::Region>& regions,
  std::string& why);
} // namespace dtivtk
