// RegionTestUtilities.h: random shapes, segments and fibers, and the brute-force references of
// TestRegion.cxx and TestRegionSelect.cxx (dense sampling along a segment + Contains).
#pragma once

#include "DTIRegion.h"
#include "RandomRotation.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace dtitest
{
using dti::Affine3;
using dti::Region;
using dti::RegionShape;
using dti::Vector3;

inline double Uniform(std::mt19937_64& rng, double lo, double hi)
{
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline Vector3 UniformPoint(std::mt19937_64& rng, double lo, double hi)
{
  return Vector3(Uniform(rng, lo, hi), Uniform(rng, lo, hi), Uniform(rng, lo, hi));
}

/// A rotation with an anisotropic scale and a translation, as a transformed implicit function.
inline Affine3 RandomAffine(std::mt19937_64& rng)
{
  Affine3 map;
  const Eigen::Matrix3d rotation = RandomRotation(rng).cast<double>();
  const Vector3 scale(Uniform(rng, 0.5, 2.0), Uniform(rng, 0.5, 2.0), Uniform(rng, 0.5, 2.0));
  map.linear = scale.asDiagonal() * rotation;
  map.translation = UniformPoint(rng, -0.5, 0.5);
  return map;
}

/// A segment in [-3, 3]^3: long, short (a step of a fiber), or of zero length.
inline void RandomSegment(std::mt19937_64& rng, Vector3& a, Vector3& b)
{
  a = UniformPoint(rng, -3.0, 3.0);
  const double kind = Uniform(rng, 0.0, 1.0);
  if (kind < 0.45)
    b = UniformPoint(rng, -3.0, 3.0);
  else if (kind < 0.95)
    b = a + UniformPoint(rng, -0.6, 0.6);
  else
    b = a;
}

/// The region grown (delta > 0) or shrunk (delta < 0) by |delta| in local coordinates; false
/// when shrinking leaves nothing. Boxes grow by delta on every side: a superset of the
/// Minkowski sum with a ball of radius delta.
inline bool Inflate(const Region& r, double delta, Region& out)
{
  out = r;
  switch (r.shape)
  {
    case RegionShape::Box:
      out.lo = r.lo - Vector3::Constant(delta);
      out.hi = r.hi + Vector3::Constant(delta);
      return (out.lo.array() <= out.hi.array()).all();
    case RegionShape::Sphere:
    case RegionShape::Cylinder:
      out.radius = r.radius + delta;
      return out.radius >= 0.0;
    default:
      return true;
  }
}

/// Whether one of n + 1 evenly spaced points of [a, b] (the ends exactly) is in the region.
inline bool SampledMeets(const Region& r, const Vector3& a, const Vector3& b, int n)
{
  for (int i = 0; i <= n; ++i)
  {
    const Vector3 p = i == n ? b : Vector3(a + (double(i) / n) * (b - a));
    if (r.Contains(p))
      return true;
  }
  return false;
}

/// The brute-force verdict on a segment: Definitely (a sample is in the region shrunk by the
/// sampling distance: the segment meets it), Never (no sample is in the region grown by it:
/// the segment cannot meet it), or Undecided (it passes within a sample of the boundary).
enum class Verdict
{
  Definitely,
  Never,
  Undecided
};

inline Verdict BruteForce(const Region& r, const Vector3& a, const Vector3& b, int n)
{
  const double spacing = (b - a).norm() / n;
  const double delta = r.worldToLocal.linear.norm() * spacing / 2 + 1e-9;
  Region shrunk, grown;
  if (Inflate(r, -delta, shrunk) && SampledMeets(shrunk, a, b, n))
    return Verdict::Definitely;
  Inflate(r, delta, grown);
  return SampledMeets(grown, a, b, n) ? Verdict::Undecided : Verdict::Never;
}

/// A fiber of `count` points, a random walk of steps 0.2 to 1.5 mm that turns gently.
inline std::vector<double> RandomFiber(std::mt19937_64& rng, int count)
{
  std::vector<double> xyz;
  Vector3 p = UniformPoint(rng, -4.0, 4.0);
  Vector3 direction = UniformPoint(rng, -1.0, 1.0).normalized();
  for (int i = 0; i < count; ++i)
  {
    xyz.insert(xyz.end(), { p.x(), p.y(), p.z() });
    direction = (direction + 0.4 * UniformPoint(rng, -1.0, 1.0)).normalized();
    p += Uniform(rng, 0.2, 1.5) * direction;
  }
  return xyz;
}

/// A labels region over a dims[0] x dims[1] x dims[2] grid, each voxel wanted with the given
/// probability, `worldToIndex` mapping world mm to voxel indices.
inline Region RandomLabels(std::mt19937_64& rng, const int dims[3], double probability,
  const Affine3& worldToIndex)
{
  Region r;
  r.shape = RegionShape::Labels;
  r.worldToLocal = worldToIndex;
  std::copy(dims, dims + 3, r.dims);
  const std::size_t voxels = std::size_t(dims[0]) * dims[1] * dims[2];
  auto wanted = std::make_shared<std::vector<std::uint8_t>>(voxels);
  for (auto& w : *wanted)
    w = Uniform(rng, 0.0, 1.0) < probability ? 1 : 0;
  r.wanted = wanted;
  return r;
}

/// The labels region as the union of its wanted voxels' closed cubes, each a transformed box:
/// the exact reference of the voxel walk.
inline bool LabelsByCubes(const Region& labels, const Vector3& a, const Vector3& b)
{
  for (int k = 0; k < labels.dims[2]; ++k)
    for (int j = 0; j < labels.dims[1]; ++j)
      for (int i = 0; i < labels.dims[0]; ++i)
      {
        const std::size_t index =
          (std::size_t(k) * labels.dims[1] + j) * std::size_t(labels.dims[0]) + i;
        if (!(*labels.wanted)[index])
          continue;
        const Vector3 voxel(i, j, k);
        Region cube = Region::Box(voxel - Vector3::Constant(0.5), voxel + Vector3::Constant(0.5));
        cube.worldToLocal = labels.worldToLocal;
        if (cube.Meets(a, b))
          return true;
      }
  return false;
}
} // namespace dtitest
