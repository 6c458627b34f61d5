// DTIRegion.h: regions of interest that select fibers (DTI Fiber Selection, and the same
// regions given to DTI Fiber Tracking), VTK-free.
//
// A region is a closed set in world millimetres: a box, a sphere, a plane, an infinite
// cylinder (each possibly transformed by an affine map, as ParaView's implicit functions are),
// or the voxels of a label image that carry one of a set of wanted labels.
//
// Contract (tested in Testing/Cxx/TestRegion.cxx against brute force):
// - A fiber is a polyline p0 .. p(n-1). It "meets" a region when one of its closed segments
//   [p(i), p(i+1)] has a point in the region (a fiber of one point: when that point is in it).
//   Segments, not vertices: a 2 mm step over a 0.1 mm thick box, or across a plane, meets it.
// - Plane: for Include and Exclude the region is the plane itself (a segment meets it when its
//   ends are on different sides or one is on it); for End it is the closed half-space on the
//   side the normal points to (an end point "in" a plane would be a measure-zero event).
//   Contains() is that half-space test; Meets() is the crossing test.
// - Box: local coordinates in [lo, hi] (closed). Sphere: |local - center| <= radius.
//   Cylinder: distance of local to the line (center, axis) <= radius, unbounded along the axis.
//   worldToLocal maps a world point into the shape's own frame first (the implicit function's
//   transform); an affine map takes segments to segments, so the tests stay exact.
// - Labels: worldToLocal maps world mm to continuous voxel indices (voxel (i,j,k) at integer
//   coordinates); a point belongs to the voxel nearest to it (the cube [i-0.5, i+0.5] x ...),
//   points outside [-0.5, dims-0.5] to none. A segment meets the region when it passes through
//   (or touches) a voxel whose wanted[] byte is non-zero: an exact voxel walk (Amanatides-Woo),
//   not sampling.
// - Selection: a fiber is selected when it meets every include region, meets no exclude
//   region, and every end region contains its first or its last point. With no regions at all
//   every fiber is selected. NaN or infinite points meet nothing and are in nothing.
// - Precision: the tests run in double on the points as given (float points are widened
//   exactly), so the tracker (which tests the points it outputs, rounded as it outputs them) and
//   the selection filter on its output decide alike, to the bit.
// - Speed: a box test is a handful of multiplies per segment after the points are mapped once;
//   Select() stops at the first exclude hit, and at the end of the fiber otherwise. Thread-safe:
//   every function is const on shared regions.
#pragma once

#include "DTITensor.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace dti
{
/// x -> linear * x + translation.
struct Affine3
{
  Eigen::Matrix3d linear = Eigen::Matrix3d::Identity();
  Vector3 translation = Vector3::Zero();
  Vector3 Apply(const Vector3& x) const { return this->linear * x + this->translation; }
};

enum class RegionShape : int
{
  Box = 0,
  Sphere = 1,
  Plane = 2,
  Cylinder = 3,
  Labels = 4
};

struct Region
{
  RegionShape shape = RegionShape::Box;
  Affine3 worldToLocal; ///< applied to every point before the shape's test
  Vector3 lo = Vector3::Zero(), hi = Vector3::Zero(); ///< Box, local coordinates
  Vector3 center = Vector3::Zero(); ///< Sphere, Cylinder (a point on the axis)
  double radius = 0.0;              ///< Sphere, Cylinder
  Vector3 origin = Vector3::Zero(); ///< Plane
  Vector3 normal = Vector3::UnitZ(); ///< Plane (need not be unit length; non-zero)
  Vector3 axis = Vector3::UnitZ();  ///< Cylinder (need not be unit length; non-zero)
  int dims[3] = { 0, 0, 0 };        ///< Labels
  /// Labels: one byte per voxel, x fastest; non-zero = a wanted label. Shared, never copied.
  std::shared_ptr<const std::vector<std::uint8_t>> wanted;

  /// Whether the point is in the region (Plane: the half-space the normal points to).
  bool Contains(const Vector3& world) const;
  /// Whether the closed segment [a, b] (world) has a point in the region (Plane: crosses it).
  bool Meets(const Vector3& a, const Vector3& b) const;
  /// An empty string if the region is usable, else what is wrong (for vtkErrorMacro): a box
  /// with lo > hi, a negative or non-finite radius, a zero normal or axis, a singular or
  /// non-finite map, Labels without dims or with a wanted[] of the wrong size.
  std::string Problem() const;

  static Region Box(const Vector3& lo, const Vector3& hi);
  static Region Sphere(const Vector3& center, double radius);
  static Region Plane(const Vector3& origin, const Vector3& normal);
  static Region Cylinder(const Vector3& center, const Vector3& axis, double radius);
};

struct RegionSet
{
  std::vector<Region> include; ///< the fiber must meet each of these (at most 64)
  std::vector<Region> exclude; ///< and none of these
  std::vector<Region> end;     ///< and each of these must contain its first or last point
  bool Empty() const { return include.empty() && exclude.empty() && end.empty(); }
  std::string Problem() const; ///< first region's problem, or more than 64 include regions
};

/// Whether the fiber of `count` points (x y z interleaved, world mm) is selected by `regions`.
bool Select(const RegionSet& regions, const float* xyz, std::size_t count);
bool Select(const RegionSet& regions, const double* xyz, std::size_t count);

/// The same decision, made segment by segment while a fiber is traced (DTI Fiber Tracking):
/// reset with Start (the seed: a fiber of one point meets what contains it), every new segment with Add (in any order of the two halves), then
/// ask Accepts with the fiber's final end points. Add returns false as soon as an exclude
/// region is met (the tracer may stop: the fiber is rejected whatever follows).
class RegionWalk
{
public:
  explicit RegionWalk(const RegionSet& regions) : Regions(&regions) {}
  void Start(const Vector3& seed);
  bool Add(const Vector3& a, const Vector3& b);
  bool Excluded() const { return this->Hit; }
  bool Accepts(const Vector3& first, const Vector3& last) const;

private:
  const RegionSet* Regions;
  std::uint64_t Met = 0; ///< bit i: include region i met
  bool Hit = false;      ///< an exclude region met
};
} // namespace dti
