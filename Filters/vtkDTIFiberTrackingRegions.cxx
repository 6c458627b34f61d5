// vtkDTIFiberTracking's regions of interest (a translation unit of its own, as
// vtkDTIFiberTrackingResults.cxx): the implicit functions as properties, converted into the
// tracker's dti::RegionSet as DTI Fiber Selection converts them (vtkDTIFiberSelectionRegions.h).
#include "vtkDTIFiberTracking.h"

#include "DTIRegion.h"
#include "vtkDTIFiberSelectionRegions.h"

#include <vtkImplicitFunction.h>

#include <algorithm>
#include <string>

void vtkDTIFiberTracking::SetIncludeRegion(vtkImplicitFunction* region)
{
  vtkSetObjectBodyMacro(IncludeRegion, vtkImplicitFunction, region);
}

void vtkDTIFiberTracking::SetExcludeRegion(vtkImplicitFunction* region)
{
  vtkSetObjectBodyMacro(ExcludeRegion, vtkImplicitFunction, region);
}

void vtkDTIFiberTracking::SetEndRegion(vtkImplicitFunction* region)
{
  vtkSetObjectBodyMacro(EndRegion, vtkImplicitFunction, region);
}

vtkMTimeType vtkDTIFiberTracking::GetMTime()
{
  return dtivtk::selection::LatestMTime(
    this->Superclass::GetMTime(), { this->IncludeRegion, this->ExcludeRegion, this->EndRegion });
}

bool vtkDTIFiberTracking::MakeRegions(dti::RegionSet& regions)
{
  std::string why, warning;
  if (!dtivtk::selection::BuildRegionSet(this->IncludeRegion, this->ExcludeRegion,
        this->EndRegion, nullptr, {}, {}, regions, why, warning))
  {
    vtkErrorMacro("Cannot track fibers: " << why << ".");
    return false;
  }
  return true;
}
