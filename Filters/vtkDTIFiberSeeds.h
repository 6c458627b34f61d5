// vtkDTIFiberSeeds.h: the seeds of vtkDTIFiberTracking, generated on demand from their index:
// the points of a seed source, or the voxels of the volume or of one slice, with SeedsPerVoxel
// jittered seeds per voxel reproducible from RandomSeed (nothing per seed is stored).
#pragma once

#include "DTIRandom.h"
#include "DTITensorField.h"

#include <vtkDataSet.h>

#include <algorithm>
#include <array>
#include <cstdint>

namespace dtivtk
{
using dti::Vector3;

struct FiberSeeds
{
  vtkDataSet* source = nullptr; // points of the seed source, or null: built-in seeding
  const dti::TensorGrid* grid = nullptr;
  std::array<int, 3> lo{ { 0, 0, 0 } }, count{ { 0, 0, 0 } }; // voxel range of the region
  int perVoxel = 1;
  std::uint64_t key = 0;

  vtkIdType Size() const
  {
    if (this->source)
      return this->source->GetNumberOfPoints();
    return static_cast<vtkIdType>(this->count[0]) * this->count[1] * this->count[2] *
      this->perVoxel;
  }

  Vector3 At(vtkIdType s) const
  {
    if (this->source)
    {
      double x[3];
      this->source->GetPoint(s, x);
      return Vector3(x[0], x[1], x[2]);
    }
    const vtkIdType v = s / this->perVoxel;
    const vtkIdType i = v % this->count[0];
    const vtkIdType j = (v / this->count[0]) % this->count[1];
    const vtkIdType l = v / (static_cast<vtkIdType>(this->count[0]) * this->count[1]);
    Vector3 ijk(this->lo[0] + i, this->lo[1] + j, this->lo[2] + l);
    if (this->perVoxel > 1)
    {
      // The jitter of seed k of voxel v is a pure function of (RandomSeed, s): thread-free.
      const std::uint64_t base =
        dti::SplitMix64(this->key ^ dti::SplitMix64(static_cast<std::uint64_t>(s)));
      const std::array<int, 3>& n = this->grid->Dimensions();
      for (int a = 0; a < 3; ++a)
      {
        // Uniform in the voxel's box, clipped to the domain (see DTITensorField.h).
        const double low = n[a] == 1 ? -0.5 : std::max(ijk[a] - 0.5, 0.0);
        const double high = n[a] == 1 ? 0.5 : std::min(ijk[a] + 0.5, n[a] - 1.0);
        ijk[a] = low + (high - low) * dti::Uniform01(base + static_cast<std::uint64_t>(a));
      }
    }
    return this->grid->IndexToWorld(ijk);
  }
};

} // namespace dtivtk
