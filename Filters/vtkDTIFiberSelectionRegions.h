// vtkDTIFiberSelectionRegions.h: ParaView's implicit functions and a label image as the
// regions of Filters/Core/DTIRegion.h, for DTI Fiber Selection and DTI Fiber Tracking (one
// conversion, so that tracking with regions and selecting afterwards decide alike). Each
// function's conversion is checked against its own FunctionValue at landmarks around the shape,
// so that a subclass that changes the function's meaning is refused instead of misread.
#pragma once

#include "DTIRegion.h"

#include <vtkType.h>

#include <initializer_list>
#include <string>
#include <vector>

class vtkImageData;
class vtkImplicitFunction;

namespace dtivtk
{
namespace selection
{
/// The region an implicit function describes, its transform included: vtkBox (vtkPVBox: its
/// bounds and the transform its position, rotation and length make), vtkSphere, vtkPlane
/// (vtkPVPlane's offset included), vtkCylinder (vtkPVCylinder). False, with `why` set, for any
/// other function, a transform that is not linear, or a region dti::Region::Problem() refuses.
bool RegionFromFunction(vtkImplicitFunction* function, dti::Region& region, std::string& why);

/// The later of `own` and the modification times of the functions that are set: a filter's
/// GetMTime, so that moving a region's widget re-executes it.
vtkMTimeType LatestMTime(vtkMTimeType own, std::initializer_list<vtkImplicitFunction*> functions);

/// One label region per value of `labels` over the image's point scalars (one component, any
/// numeric type): world mm to voxel indices through origin, spacing, direction and extent.
/// False, with `why` set, when the image has no scalars, several components, no voxels or a
/// singular geometry, or a label is not finite. Labels that no voxel carries are listed in
/// `absent` (the caller warns: such an include region selects nothing).
bool LabelRegions(vtkImageData* image, const std::vector<double>& labels,
  std::vector<dti::Region>& regions, std::vector<double>& absent, std::string& why);
} // namespace selection
} // namespace dtivtk

namespace dtivtk
{
namespace selection
{
/// The regions of vtkDTIFiberSelection's properties: a null function or an empty label list
/// asks nothing; each include label is an include region of its own (the fiber must meet each),
/// all exclude labels one exclude region each. False, with `why` set, on a bad region, labels
/// asked for without a label image, or a bad label image. `warning` (possibly empty): what the
/// caller should warn about (a label image that is not used, labels no voxel carries).
bool BuildRegionSet(vtkImplicitFunction* include, vtkImplicitFunction* exclude,
  vtkImplicitFunction* end, vtkImageData* labels, const std::vector<double>& includeLabels,
  const std::vector<double>& excludeLabels, dti::RegionSet& regions, std::string& why,
  std::string& warning);
} // namespace selection
} // namespace dtivtk
