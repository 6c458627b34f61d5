// vtkDTITractProfileOutput.h: how vtkDTITractProfile writes its outputs: the profile's columns
// (a table's rows or a polyline's point arrays), the summary field data, the core fiber.
#pragma once

#include "DTITractProfile.h"

#include <vtkType.h>

#include <vector>

class vtkFieldData;
class vtkPolyData;

namespace dtivtk
{
namespace profile
{
/// Node, Position, Mean, StandardDeviation, Median, Percentile5, Percentile95, FiberCount, one
/// tuple per node, added to `target` in that order.
void AddProfileColumns(vtkFieldData* target,
  const std::vector<dti::profile::NodeStatistics>& nodes, const std::vector<double>& position);

/// Field data SkippedFibers, FlippedFibers (one int each) and ProfiledArray (the array's name).
void AddSummary(vtkFieldData* fd, vtkIdType skipped, vtkIdType flipped, const char* arrayName);

/// The core fiber as one polyline with the profile's columns as point arrays ("Mean" active).
void WriteCoreFiber(vtkPolyData* out, const std::vector<dti::profile::NodeStatistics>& nodes,
  const std::vector<double>& position);
} // namespace profile
} // namespace dtivtk
