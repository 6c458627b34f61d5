// DTIRegion.cxx: exact point and segment tests of the regions of interest (DTIRegion.h).
//
// Every test maps the points into the shape's local frame first; an affine map takes segments
// to segments, so the local tests below are exact segment tests. Select() maps each point once
// per region and keeps the previous point's result, so a segment costs one mapping.
#include "DTIRegion.h"

#include "DTIRegionLabels.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dti
{
namespace
{
bool AllFinite(const Vector3& v)
{
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// ---- Box: outcodes first (both ends beyond one face: a miss; one end inside: a hit), then
// the slab test for the segments that straddle corners.
constexpr unsigned kNotFinite = 64;

unsigned BoxCode(const Region& r, const Vector3& p)
{
  unsigned code = 0;
  for (int k = 0; k < 3; ++k)
  {
    code |= static_cast<unsigned>(p[k] < r.lo[k]) << (2 * k);
    code |= static_cast<unsigned>(p[k] > r.hi[k]) << (2 * k + 1);
  }
  // x - x is 0 for finite x, NaN for NaN and infinities: one test for the three coordinates.
  const double zero = (p.x() - p.x()) + (p.y() - p.y()) + (p.z() - p.z());
  return zero == 0.0 ? code : kNotFinite;
}

// Liang-Barsky clipping of [a, b] against the closed box (a, b finite, local coordinates).
bool SlabsMeet(const Vector3& lo, const Vector3& hi, const Vector3& a, const Vector3& b)
{
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k)
  {
    const double d = b[k] - a[k];
    if (d == 0.0)
    {
      if (a[k] < lo[k] || a[k] > hi[k])
      {
        return false;
      }
      continue;
    }
    double u = (lo[k] - a[k]) / d, v = (hi[k] - a[k]) / d;
    if (u > v)
    {
      std::swap(u, v);
    }
    t0 = std::max(t0, u);
    t1 = std::min(t1, v);
    if (t0 > t1)
    {
      return false;
    }
  }
  return true;
}

bool BoxSegment(const Region& r, const Vector3& a, const Vector3& b, unsigned ca, unsigned cb)
{
  if (((ca | cb) & kNotFinite) || (ca & cb))
  {
    return false;
  }
  return ca == 0 || cb == 0 || SlabsMeet(r.lo, r.hi, a, b);
}

// ---- Sphere and cylinder: the closest point of the segment to a centre (the cylinder's after
// projecting out the axis). The end points are tested first, so that a segment from a point
// that is in the region meets it whatever the rounding of the closest point.
double SquaredDistanceToSegment(const Vector3& a, const Vector3& b, const Vector3& c)
{
  const Vector3 d = b - a;
  const double dd = d.squaredNorm();
  const double t = dd > 0.0 ? std::clamp((c - a).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (a + t * d - c).squaredNorm();
}

bool RoundMeets(const Vector3& a, const Vector3& b, const Vector3& c, double radius)
{
  for (int k = 0; k < 3; ++k) // both ends beyond one face of the bounding cube: a miss
  {
    if ((a[k] < c[k] - radius && b[k] < c[k] - radius) ||
      (a[k] > c[k] + radius && b[k] > c[k] + radius))
    {
      return false;
    }
  }
  const double r2 = radius * radius;
  return (a - c).squaredNorm() <= r2 || (b - c).squaredNorm() <= r2 ||
    SquaredDistanceToSegment(a, b, c) <= r2;
}

// The component of p - center perpendicular to the axis.
Vector3 OffAxis(const Region& r, const Vector3& p)
{
  const Vector3 v = p - r.center;
  return v - (v.dot(r.axis) / r.axis.squaredNorm()) * r.axis;
}

// ---- Every shape, on points already in local coordinates and finite.
bool ContainsLocal(const Region& r, const Vector3& p)
{
  switch (r.shape)
  {
    case RegionShape::Box:
      return BoxCode(r, p) == 0;
    case RegionShape::Sphere:
      return (p - r.center).squaredNorm() <= r.radius * r.radius;
    case RegionShape::Plane:
      return (p - r.origin).dot(r.normal) >= 0.0;
    case RegionShape::Cylinder:
      return OffAxis(r, p).squaredNorm() <= r.radius * r.radius;
    case RegionShape::Labels:
      return LabelsContain(r, p);
  }
  return false;
}

bool MeetsLocal(const Region& r, const Vector3& a, const Vector3& b)
{
  switch (r.shape)
  {
    case RegionShape::Box:
      return BoxSegment(r, a, b, BoxCode(r, a), BoxCode(r, b));
    case RegionShape::Sphere:
      return RoundMeets(a, b, r.center, r.radius);
    case RegionShape::Plane:
    {
      const double sa = (a - r.origin).dot(r.normal), sb = (b - r.origin).dot(r.normal);
      return (sa <= 0.0 && sb >= 0.0) || (sa >= 0.0 && sb <= 0.0);
    }
    case RegionShape::Cylinder:
      return RoundMeets(OffAxis(r, a), OffAxis(r, b), Vector3::Zero(), r.radius);
    case RegionShape::Labels:
      return LabelsMeet(r, a, b);
  }
  return false;
}

template <typename T>
Vector3 Point(const T* xyz, std::size_t i)
{
  return Vector3(static_cast<double>(xyz[3 * i]), static_cast<double>(xyz[3 * i + 1]),
    static_cast<double>(xyz[3 * i + 2]));
}

// Whether any segment of the fiber meets a box: the hot loop of the selection filter.
template <typename T>
bool FiberMeetsBox(const Region& r, const T* xyz, std::size_t count)
{
  Vector3 previous = r.worldToLocal.Apply(Point(xyz, 0));
  unsigned previousCode = BoxCode(r, previous);
  if (count == 1)
  {
    return previousCode == 0;
  }
  for (std::size_t i = 1; i < count; ++i)
  {
    const Vector3 p = r.worldToLocal.Apply(Point(xyz, i));
    const unsigned code = BoxCode(r, p);
    if (BoxSegment(r, previous, p, previousCode, code))
    {
      return true;
    }
    previous = p;
    previousCode = code;
  }
  return false;
}

template <typename T>
bool FiberMeets(const Region& r, const T* xyz, std::size_t count)
{
  if (count == 0)
  {
    return false;
  }
  if (r.shape == RegionShape::Box)
  {
    return FiberMeetsBox(r, xyz, count);
  }
  Vector3 previous = r.worldToLocal.Apply(Point(xyz, 0));
  bool previousFinite = AllFinite(previous);
  if (count == 1)
  {
    return previousFinite && MeetsLocal(r, previous, previous);
  }
  for (std::size_t i = 1; i < count; ++i)
  {
    const Vector3 p = r.worldToLocal.Apply(Point(xyz, i));
    const bool finite = AllFinite(p);
    if (finite && previousFinite && MeetsLocal(r, previous, p))
    {
      return true;
    }
    previous = p;
    previousFinite = finite;
  }
  return false;
}

template <typename T>
bool SelectFiber(const RegionSet& regions, const T* xyz, std::size_t count)
{
  for (const Region& r : regions.end)
  {
    if (count == 0 || !(r.Contains(Point(xyz, 0)) || r.Contains(Point(xyz, count - 1))))
    {
      return false;
    }
  }
  for (const Region& r : regions.exclude)
  {
    if (FiberMeets(r, xyz, count))
    {
      return false;
    }
  }
  for (const Region& r : regions.include)
  {
    if (!FiberMeets(r, xyz, count))
    {
      return false;
    }
  }
  return true;
}

} // namespace

bool Region::Contains(const Vector3& world) const
{
  const Vector3 p = this->worldToLocal.Apply(world);
  return AllFinite(p) && ContainsLocal(*this, p);
}

bool Region::Meets(const Vector3& a, const Vector3& b) const
{
  const Vector3 pa = this->worldToLocal.Apply(a), pb = this->worldToLocal.Apply(b);
  return AllFinite(pa) && AllFinite(pb) && MeetsLocal(*this, pa, pb);
}


Region Region::Box(const Vector3& lo, const Vector3& hi)
{
  Region r;
  r.shape = RegionShape::Box;
  r.lo = lo;
  r.hi = hi;
  return r;
}

Region Region::Sphere(const Vector3& center, double radius)
{
  Region r;
  r.shape = RegionShape::Sphere;
  r.center = center;
  r.radius = radius;
  return r;
}

Region Region::Plane(const Vector3& origin, const Vector3& normal)
{
  Region r;
  r.shape = RegionShape::Plane;
  r.origin = origin;
  r.normal = normal;
  return r;
}

Region Region::Cylinder(const Vector3& center, const Vector3& axis, double radius)
{
  Region r;
  r.shape = RegionShape::Cylinder;
  r.center = center;
  r.axis = axis;
  r.radius = radius;
  return r;
}


bool Select(const RegionSet& regions, const float* xyz, std::size_t count)
{
  return SelectFiber(regions, xyz, count);
}

bool Select(const RegionSet& regions, const double* xyz, std::size_t count)
{
  return SelectFiber(regions, xyz, count);
}

void RegionWalk::Start(const Vector3& seed)
{
  this->Met = 0;
  this->Hit = false;
  this->Add(seed, seed);
}

bool RegionWalk::Add(const Vector3& a, const Vector3& b)
{
  if (this->Hit)
  {
    return false;
  }
  for (const Region& r : this->Regions->exclude)
  {
    if (r.Meets(a, b))
    {
      this->Hit = true;
      return false;
    }
  }
  const std::size_t n = this->Regions->include.size();
  for (std::size_t i = 0; i < n; ++i)
  {
    const std::uint64_t bit = std::uint64_t(1) << i;
    if (!(this->Met & bit) && this->Regions->include[i].Meets(a, b))
    {
      this->Met |= bit;
    }
  }
  return true;
}

bool RegionWalk::Accepts(const Vector3& first, const Vector3& last) const
{
  const std::size_t n = this->Regions->include.size();
  const std::uint64_t all = n >= 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << n) - 1;
  if (this->Hit || this->Met != all)
  {
    return false;
  }
  for (const Region& r : this->Regions->end)
  {
    if (!r.Contains(first) && !r.Contains(last))
    {
      return false;
    }
  }
  return true;
}
} // namespace dti
