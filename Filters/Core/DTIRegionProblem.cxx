// DTIRegionProblem.cxx: what is wrong with a region or a set of regions (DTIRegion.h), in
// words for vtkErrorMacro.
#include "DTIRegion.h"

#include <Eigen/LU>

#include <cmath>
#include <cstddef>
#include <string>
#include <utility>

namespace dti
{
namespace
{
bool AllFinite(const Vector3& v)
{
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

std::string MapProblem(const Affine3& map)
{
  if (!map.linear.allFinite() || !AllFinite(map.translation))
  {
    return "its transform has a non-finite entry";
  }
  const double det = map.linear.determinant();
  if (!std::isfinite(det) || det == 0.0)
  {
    return "its transform is singular (determinant " + std::to_string(det) + ")";
  }
  return std::string();
}

std::string LabelsProblem(const Region& r)
{
  std::size_t voxels = 1;
  for (int k = 0; k < 3; ++k)
  {
    if (r.dims[k] <= 0)
    {
      return "the label image has no voxels (dimensions " + std::to_string(r.dims[0]) + " x " +
        std::to_string(r.dims[1]) + " x " + std::to_string(r.dims[2]) + ")";
    }
    voxels *= static_cast<std::size_t>(r.dims[k]);
  }
  if (!r.wanted || r.wanted->size() != voxels)
  {
    return "the label mask has " + std::to_string(r.wanted ? r.wanted->size() : 0) +
      " entries, expected one per voxel (" + std::to_string(voxels) + ")";
  }
  return std::string();
}

std::string ShapeProblem(const Region& r)
{
  switch (r.shape)
  {
    case RegionShape::Box:
      if (!AllFinite(r.lo) || !AllFinite(r.hi))
        return "the box has a non-finite bound";
      if ((r.lo.array() > r.hi.array()).any())
        return "the box has a lower bound above its upper bound";
      return std::string();
    case RegionShape::Sphere:
    case RegionShape::Cylinder:
      if (!AllFinite(r.center))
        return "the centre is not finite";
      if (!std::isfinite(r.radius) || r.radius < 0.0)
        return "the radius is " + std::to_string(r.radius) + ", expected a finite value >= 0";
      if (r.shape == RegionShape::Cylinder && (!AllFinite(r.axis) || r.axis.squaredNorm() == 0.0))
        return "the cylinder's axis is zero or not finite";
      return std::string();
    case RegionShape::Plane:
      if (!AllFinite(r.origin))
        return "the plane's origin is not finite";
      if (!AllFinite(r.normal) || r.normal.squaredNorm() == 0.0)
        return "the plane's normal is zero or not finite";
      return std::string();
    case RegionShape::Labels:
      return LabelsProblem(r);
  }
  return "unknown region shape " + std::to_string(static_cast<int>(r.shape));
}
} // namespace

std::string Region::Problem() const
{
  const std::string shape = ShapeProblem(*this);
  return shape.empty() ? MapProblem(this->worldToLocal) : shape;
}

std::string RegionSet::Problem() const
{
  if (this->include.size() > 64)
  {
    return "at most 64 include regions are supported, got " +
      std::to_string(this->include.size());
  }
  const std::pair<const char*, const std::vector<Region>*> lists[] = { { "include",
                                                                         &this->include },
    { "exclude", &this->exclude }, { "end", &this->end } };
  for (const auto& [name, regions] : lists)
  {
    for (std::size_t i = 0; i < regions->size(); ++i)
    {
      const std::string problem = (*regions)[i].Problem();
      if (!problem.empty())
      {
        return std::string(name) + " region " + std::to_string(i) + ": " + problem;
      }
    }
  }
  return std::string();
}
} // namespace dti
