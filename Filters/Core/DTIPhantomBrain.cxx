// DTIPhantomBrain.cxx: the brain-like pattern (DTIPhantom.h, Pattern::BrainLike): a dense union
// of curved and straight bundles, formulas in docs/phantom.md.
#include "DTIPhantomBasics.h"

namespace dti
{
namespace phantom
{
namespace detail
{
namespace
{
// BrainLike: bundles in the centred normalized coordinates q = 2 u - 1 in [-1, 1]^3.

struct Bundle
{
  bool arc;
  double cx, cy, cz; ///< arc: centre of the circle; line: a point on the axis
  int axis1, axis2;  ///< arc: the circle lies in the plane of these coordinate axes
  double dx, dy, dz; ///< line: direction (normalized in use)
  double size;       ///< arc: radius; line: half-length
  double angle0, angle1; ///< arc: angular range in degrees, from axis1 towards axis2
  double radius1;    ///< cross-section radius: arc in-plane (radial); line along k1
  double radius2;    ///< cross-section radius: arc along the plane normal; line along k2
  int reference;     ///< line: the coordinate axis that k1 and e2 are built from
};

// The table is documented in docs/phantom.md (BrainLike); keep both in sync.
constexpr Bundle kBrainBundles[] = {
  // 0 callosal arch: x-y plane, over the centre, broad along z
  { true, 0.0, -0.35, 0.0, 0, 1, 0, 0, 0, 0.65, 10.0, 170.0, 0.25, 1.15, 0 },
  // 1, 2 projection bundles (corticospinal-like), oblique in x-y, spread along z
  { false, -0.5, 0.0, 0.0, 0, 0, -0.2, 1.0, 0.0, 1.2, 0, 0, 0.18, 1.15, 0 },
  { false, 0.5, 0.0, 0.0, 0, 0, 0.2, 1.0, 0.0, 1.2, 0, 0, 0.18, 1.15, 0 },
  // 3, 4 cingulum-like: straight along z above the arch
  { false, -0.2, 0.62, 0.0, 0, 0, 0.0, 0.0, 1.0, 0.9, 0, 0, 0.14, 0.14, 0 },
  { false, 0.2, 0.62, 0.0, 0, 0, 0.0, 0.0, 1.0, 0.9, 0, 0, 0.14, 0.14, 0 },
  // 5, 6 arcuate-like: C-shaped arcs in the y-z plane, lateral
  { true, -0.8, -0.1, 0.0, 2, 1, 0, 0, 0, 0.55, -40.0, 220.0, 0.16, 0.16, 0 },
  { true, 0.8, -0.1, 0.0, 2, 1, 0, 0, 0, 0.55, -40.0, 220.0, 0.16, 0.16, 0 },
  // 7, 8 U-fibers: small arcs under the top surface, opening upwards
  { true, -0.5, 0.95, 0.0, 0, 1, 0, 0, 0, 0.25, 200.0, 340.0, 0.09, 0.8, 0 },
  { true, 0.5, 0.95, 0.0, 0, 1, 0, 0, 0, 0.25, 200.0, 340.0, 0.09, 0.8, 0 },
  // 9 oblique bundle through the lower part, in 3D
  { false, 0.0, -0.7, 0.0, 0, 0, 1.0, 0.25, 0.6, 1.6, 0, 0, 0.2, 0.25, 1 },
  // 10, 11 inferior longitudinal: straight along z, low and lateral
  { false, -0.55, -0.75, 0.0, 0, 0, 0.0, 0.0, 1.0, 0.95, 0, 0, 0.18, 0.18, 0 },
  { false, 0.55, -0.75, 0.0, 0, 0, 0.0, 0.0, 1.0, 0.95, 0, 0, 0.18, 0.18, 0 },
  // 12, 13 forceps-like: U-shaped arcs in the x-z plane near the front and back faces
  { true, 0.0, 0.2, 1.0, 0, 2, 0, 0, 0, 0.6, 190.0, 350.0, 0.18, 0.3, 0 },
  { true, 0.0, 0.2, -1.0, 0, 2, 0, 0, 0, 0.6, 10.0, 170.0, 0.18, 0.3, 0 },
};
constexpr int kBrainBundleCount = static_cast<int>(sizeof(kBrainBundles) / sizeof(Bundle));

/// Weight (0 outside) and tangent direction in q of bundle b at q.
double BundleWeight(const Bundle& b, const Vector3& q, Vector3& tangent, Vector3& reference)
{
  const Vector3 centre(b.cx, b.cy, b.cz);
  const Vector3 p = q - centre;
  double d1 = 0.0;
  double d2 = 0.0;
  if (b.arc)
  {
    const Vector3 a1 = Vector3::Unit(b.axis1);
    const Vector3 a2 = Vector3::Unit(b.axis2);
    const Vector3 normal = a1.cross(a2);
    const double px = p.dot(a1);
    const double py = p.dot(a2);
    const double rp = std::hypot(px, py);
    if (!(rp > 0.0))
    {
      return 0.0;
    }
    double phi = std::atan2(py, px) * (180.0 / kPi) - b.angle0;
    phi -= 360.0 * std::floor(phi / 360.0);
    if (phi > b.angle1 - b.angle0)
    {
      return 0.0;
    }
    d1 = rp - b.size;
    d2 = p.dot(normal);
    tangent = (-py * a1 + px * a2) / rp;
    reference = normal;
  }
  else
  {
    const Vector3 t = Normalized(Vector3(b.dx, b.dy, b.dz));
    const double s = p.dot(t);
    if (std::abs(s) > b.size)
    {
      return 0.0;
    }
    const Vector3 perp = p - s * t;
    const Vector3 k1 = Perpendicular(t, Vector3::Unit(b.reference));
    const Vector3 k2 = t.cross(k1);
    d1 = perp.dot(k1);
    d2 = perp.dot(k2);
    tangent = t;
    reference = Vector3::Unit(b.reference);
  }
  const double delta2 = (d1 / b.radius1) * (d1 / b.radius1) + (d2 / b.radius2) * (d2 / b.radius2);
  return delta2 < 1.0 ? 1.0 - delta2 : 0.0;
}

/// World direction of a q-space tangent: scaled by the box's half extents (relative to the
/// largest) so that the fibers are the images of the q-space curves; q-space tangent if the
/// scaling annihilates it (degenerate axes).
Vector3 WorldDirection(const Geometry& g, const Vector3& tangent)
{
  const Vector3 e = g.extent.cwiseAbs();
  const double m = e.maxCoeff();
  if (m > 0.0)
  {
    const Vector3 w = (e / m).cwiseProduct(tangent);
    if (w.norm() > 1e-12)
    {
      return Normalized(w);
    }
  }
  return Normalized(tangent);
}

} // namespace

BrainSample BrainAt(const Parameters& p, const Geometry& g, const Vector3& x)
{
  Vector3 q = 2.0 * Normalized01(g, x) - Vector3::Ones();
  q = q.cwiseMax(-kMaxNormalized).cwiseMin(kMaxNormalized);
  BrainSample s;
  double total = 0.0;
  const Vector3 lambda = BundleLambda(p);
  for (int i = 0; i < kBrainBundleCount; ++i)
  {
    Vector3 tangent;
    Vector3 reference;
    const double w = BundleWeight(kBrainBundles[i], q, tangent, reference);
    if (!(w > 0.0))
    {
      continue;
    }
    const Vector3 e1 = WorldDirection(g, tangent);
    const Vector3 e2 = Perpendicular(e1, reference);
    s.d += w * FromFrame(e1, e2, e1.cross(e2), lambda);
    total += w;
    ++s.count;
    s.direction = e1;
  }
  if (s.count > 0)
  {
    s.d /= total;
  }
  return s;
}
} // namespace detail
} // namespace phantom
} // namespace dti
