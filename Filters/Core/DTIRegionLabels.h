// DTIRegionLabels.h: the label region's tests, used by DTIRegion.cxx (internal to the core).
//
// Points are in continuous voxel indices (the region's worldToLocal applied) and finite.
// Voxel (i, j, k) is the closed cube [i - 0.5, i + 0.5] x ...; points on a face, an edge or a
// corner belong to every voxel around them. LabelsMeet walks the voxels the segment passes
// through (Amanatides and Woo, 1987) and stops at the first wanted one.
#pragma once

#include "DTIRegion.h"

namespace dti
{
bool LabelsContain(const Region& labels, const Vector3& index);
bool LabelsMeet(const Region& labels, const Vector3& aIndex, const Vector3& bIndex);
} // namespace dti
