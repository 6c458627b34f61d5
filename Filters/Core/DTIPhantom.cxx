// DTIPhantom.cxx: analytic tensor fields (see DTIPhantom.h; formulas in docs/phantom.md).
#include "DTIPhantom.h"

#include "DTIRandom.h"

#include "DTIMeasures.h"
#include "DTIPhantomNoise.h"

#include <Eigen/Geometry> // cross()

#include <algorithm>
#include <cmath>

namespace dti
{
namespace phantom
{
namespace
{
constexpr double kPi = 3.14159265358979323846;
/// Spacing magnitudes are capped here so that (n - 1) s never overflows.
constexpr double kMaxSpacing = 1e290;
/// Normalized coordinates far outside the box are capped here (BrainLike), which changes nothing
/// (no bundle reaches that far) and keeps every product finite.
constexpr double kMaxNormalized = 1e3;

bool Finite(const Vector3& v)
{
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

double FiniteOr(double value, double fallback)
{
  return std::isfinite(value) ? value : fallback;
}

/// The parameters with every non-finite or out-of-range value replaced (see docs/phantom.md,
/// "Robustness"), so that no formula below can produce NaN or Inf.
Parameters Sanitized(const Parameters& in)
{
  const Parameters defaults;
  Parameters p = in;
  for (int a = 0; a < 3; ++a)
  {
    p.dimensions[a] = std::max(1, in.dimensions[a]);
    const double s = FiniteOr(in.spacing[a], defaults.spacing[a]);
    p.spacing[a] = std::clamp(s, -kMaxSpacing, kMaxSpacing);
    p.bundleEigenvalues[a] = FiniteOr(in.bundleEigenvalues[a], defaults.bundleEigenvalues[a]);
  }
  p.trace = FiniteOr(in.trace, defaults.trace);
  p.minimumLinearity = std::clamp(FiniteOr(in.minimumLinearity, 0.0), 0.0, 1.0);
  p.helixPitch = FiniteOr(in.helixPitch, defaults.helixPitch);
  const Vector3 direction(in.bundleDirection[0], in.bundleDirection[1], in.bundleDirection[2]);
  if (!Finite(direction) || direction.cwiseAbs().maxCoeff() == 0.0)
  {
    p.bundleDirection = defaults.bundleDirection;
  }
  p.backgroundDiffusivity = FiniteOr(in.backgroundDiffusivity, defaults.backgroundDiffusivity);
  p.noiseLevel = FiniteOr(in.noiseLevel, 0.0);
  return p;
}

/// Unit vector along v (v must be finite and non-zero); scaled first so that neither tiny nor
/// huge components underflow or overflow.
Vector3 Normalized(const Vector3& v)
{
  const double m = v.cwiseAbs().maxCoeff();
  if (!(m > 0.0) || !std::isfinite(m))
  {
    return Vector3::Zero();
  }
  const Vector3 s = v / m;
  return s / s.norm();
}

/// Box geometry of sanitized parameters: voxel-centre extents E = (n - 1) s (signed) per axis.
struct Geometry
{
  Vector3 extent;    ///< (n - 1) s per axis, mm (signed like the spacing)
  Vector3 spacing;   ///< mm
  double radius;     ///< R: half the smaller of the non-degenerate x and y extents (0 if none)
  double axisRadius; ///< r0: half the xy diagonal of a voxel (Circles/Helix isotropic core)
};

Geometry MakeGeometry(const Parameters& p)
{
  Geometry g;
  for (int a = 0; a < 3; ++a)
  {
    g.spacing[a] = p.spacing[a];
    g.extent[a] = (p.dimensions[a] - 1) * p.spacing[a];
  }
  const double ex = std::abs(g.extent.x());
  const double ey = std::abs(g.extent.y());
  if (ex > 0.0 && ey > 0.0)
  {
    g.radius = 0.5 * std::min(ex, ey);
  }
  else
  {
    g.radius = 0.5 * std::max(ex, ey); // the non-degenerate one, or 0
  }
  g.axisRadius = 0.5 * std::hypot(g.spacing.x(), g.spacing.y());
  return g;
}

/// Normalized coordinates u, v, w: 0 at the first voxel centre, 1 at the last, 0.5 along an
/// axis with a single voxel (or zero spacing). Not clamped: outside the box they leave [0, 1].
Vector3 Normalized01(const Geometry& g, const Vector3& x)
{
  Vector3 u;
  for (int a = 0; a < 3; ++a)
  {
    const double e = g.extent[a];
    if (e == 0.0)
    {
      u[a] = 0.5;
    }
    else
    {
      const double minimum = -0.5 * e;
      u[a] = (x[a] - minimum) / e;
      if (!std::isfinite(u[a]))
      {
        u[a] = (x[a] > 0.0) == (e > 0.0) ? kMaxNormalized : -kMaxNormalized;
      }
    }
  }
  return u;
}

Tensor Isotropic(double d)
{
  return d * Tensor::Identity();
}

/// D = sum_k lambda_k e_k e_k^T, built entry by entry so that it is exactly symmetric.
Tensor FromFrame(const Vector3& e1, const Vector3& e2, const Vector3& e3, const Vector3& lambda)
{
  const Vector3* e[3] = { &e1, &e2, &e3 };
  Tensor d;
  for (int i = 0; i < 3; ++i)
  {
    for (int j = i; j < 3; ++j)
    {
      double sum = 0.0;
      for (int k = 0; k < 3; ++k)
      {
        sum += lambda[k] * ((*e[k])[i] * (*e[k])[j]);
      }
      d(i, j) = sum;
      d(j, i) = sum;
    }
  }
  return d;
}

Vector3 BundleLambda(const Parameters& p)
{
  return Vector3(p.bundleEigenvalues[0], p.bundleEigenvalues[1], p.bundleEigenvalues[2]);
}

double BundleMeanDiffusivity(const Parameters& p)
{
  return (p.bundleEigenvalues[0] + p.bundleEigenvalues[1] + p.bundleEigenvalues[2]) / 3.0;
}

/// The bundle's e1 is its unique principal direction only if bundleEigenvalues[0] is the
/// strictly largest value.
bool BundleHasDirection(const Parameters& p)
{
  return p.bundleEigenvalues[0] > p.bundleEigenvalues[1] &&
    p.bundleEigenvalues[0] > p.bundleEigenvalues[2];
}

/// A unit vector perpendicular to unit e1: `reference` made perpendicular to e1 (Gram-Schmidt);
/// if that is (nearly) parallel to e1, the coordinate axis along which e1 has its smallest
/// magnitude component (the first on ties) instead.
Vector3 Perpendicular(const Vector3& e1, const Vector3& reference)
{
  Vector3 r = reference - reference.dot(e1) * e1;
  if (r.norm() > 1e-6)
  {
    return Normalized(r);
  }
  int k = 0;
  for (int a = 1; a < 3; ++a)
  {
    if (std::abs(e1[a]) < std::abs(e1[k]))
    {
      k = a;
    }
  }
  const Vector3 axis = Vector3::Unit(k);
  return Normalized(axis - axis.dot(e1) * e1);
}

// ---------------------------------------------------------------------------------------------
// Fig. 4 patterns

struct Shape
{
  double cl, cp, cs;
};

Shape Fig4Shape(const Parameters& p, const Vector3& u)
{
  const double m = p.minimumLinearity;
  const double v = std::clamp(u.y(), 0.0, 1.0);
  switch (p.pattern)
  {
    case Pattern::LinearToPlanar:
      return { m + (1.0 - m) * (1.0 - v), (1.0 - m) * v, 0.0 };
    case Pattern::LinearToSpherical:
      return { m + (1.0 - m) * (1.0 - v), 0.0, (1.0 - m) * v };
    default: // RotatingPlane
      return { m, 1.0 - m, 0.0 };
  }
}

/// e2 of RotatingPlane: (0, cos t, sin t), t = (pi / 2) u (u clamped to [0, 1]).
Vector3 RotatingPlaneE2(const Vector3& u)
{
  const double theta = 0.5 * kPi * std::clamp(u.x(), 0.0, 1.0);
  return Vector3(0.0, std::cos(theta), std::sin(theta));
}

bool InFig4Support(const Vector3& u)
{
  for (int a = 0; a < 3; ++a)
  {
    if (!(u[a] >= 0.1 && u[a] <= 0.9))
    {
      return false;
    }
  }
  return true;
}

Tensor Fig4Tensor(const Parameters& p, const Vector3& u)
{
  const Shape s = Fig4Shape(p, u);
  const Vector3 lambda = EigenvaluesFromShape(s.cl, s.cp, s.cs, p.trace);
  const Vector3 e1 = Vector3::UnitX();
  if (p.pattern == Pattern::RotatingPlane)
  {
    const Vector3 e2 = RotatingPlaneE2(u);
    return FromFrame(e1, e2, e1.cross(e2), lambda);
  }
  return FromFrame(e1, Vector3::UnitY(), Vector3::UnitZ(), lambda);
}

// ---------------------------------------------------------------------------------------------
// Circles and Helix

bool InAnnulus(const Geometry& g, double r)
{
  return r >= 0.2 * g.radius && r <= 0.9 * g.radius;
}

bool NearAxis(const Geometry& g, double r)
{
  return !(r > g.axisRadius) || !(r > 0.0);
}

/// The frame of Circles/Helix at x (r > 0): e1 = phi-hat (Circles) or the helix tangent.
void CircularFrame(const Parameters& p, const Vector3& x, double r, Vector3& e1, Vector3& e2,
  Vector3& e3)
{
  const Vector3 radial(x.x() / r, x.y() / r, 0.0);
  const Vector3 azimuthal(-x.y() / r, x.x() / r, 0.0);
  e2 = radial;
  if (p.pattern == Pattern::Circles)
  {
    e1 = azimuthal;
    e3 = Vector3::UnitZ();
    return;
  }
  // Helix: tangent of (r cos t, r sin t, c t) is r phi-hat + c z-hat, c = pitch / (2 pi).
  const double c = p.helixPitch / (2.0 * kPi);
  e1 = Normalized(Vector3(r * azimuthal.x(), r * azimuthal.y(), c));
  e3 = e1.cross(e2);
}

// ---------------------------------------------------------------------------------------------
// ObliqueBundle

void ObliqueFrame(const Parameters& p, Vector3& e1, Vector3& e2, Vector3& e3)
{
  e1 = Normalized(Vector3(p.bundleDirection[0], p.bundleDirection[1], p.bundleDirection[2]));
  // e2: the coordinate axis along which e1 has its smallest |component| (first on ties),
  // made perpendicular to e1.
  e2 = Perpendicular(e1, Vector3::Zero());
  e3 = e1.cross(e2);
}

/// Distance of x from the line through the origin along unit e1, without overflow.
double DistanceFromAxis(const Vector3& x, const Vector3& e1)
{
  const double m = x.cwiseAbs().maxCoeff();
  if (!(m > 0.0))
  {
    return 0.0;
  }
  const Vector3 s = x / m;
  return (s - s.dot(e1) * e1).norm() * m;
}

// ---------------------------------------------------------------------------------------------
// Crossing

struct CrossingState
{
  bool inX, inY;
};

CrossingState CrossingAt(const Geometry& g, const Vector3& x)
{
  const double rho = 0.25 * g.radius;
  return { std::hypot(x.y(), x.z()) <= rho, std::hypot(x.x(), x.z()) <= rho };
}

Tensor CrossingBundleX(const Parameters& p)
{
  return FromFrame(Vector3::UnitX(), Vector3::UnitY(), Vector3::UnitZ(), BundleLambda(p));
}

Tensor CrossingBundleY(const Parameters& p)
{
  return FromFrame(Vector3::UnitY(), -Vector3::UnitX(), Vector3::UnitZ(), BundleLambda(p));
}

// ---------------------------------------------------------------------------------------------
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

struct BrainSample
{
  Tensor d = Tensor::Zero();
  int count = 0;           ///< bundles with positive weight
  Vector3 direction = Vector3::Zero(); ///< e1 of the single bundle when count == 1
};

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

} // namespace

// ---------------------------------------------------------------------------------------------

std::array<double, 3> Origin(const Parameters& in)
{
  const Parameters p = Sanitized(in);
  std::array<double, 3> origin;
  for (int a = 0; a < 3; ++a)
  {
    origin[a] = -((p.dimensions[a] - 1) * p.spacing[a]) / 2.0;
  }
  return origin;
}

namespace
{
/// TensorAt and ExactDirection share this evaluation.
struct Sample
{
  Tensor d;
  Vector3 direction;
};

Sample Evaluate(const Parameters& in, const Vector3& x)
{
  const Parameters p = Sanitized(in);
  const Tensor background = Isotropic(p.backgroundDiffusivity);
  if (!Finite(x))
  {
    return { background, Vector3::Zero() };
  }
  const Geometry g = MakeGeometry(p);
  switch (p.pattern)
  {
    case Pattern::LinearToPlanar:
    case Pattern::LinearToSpherical:
    case Pattern::RotatingPlane:
    {
      const Vector3 u = Normalized01(g, x);
      if (p.background && !InFig4Support(u))
      {
        return { background, Vector3::Zero() };
      }
      const Shape s = Fig4Shape(p, u);
      const bool defined = s.cl > 0.0 && p.trace > 0.0;
      return { Fig4Tensor(p, u), defined ? Vector3(Vector3::UnitX()) : Vector3(Vector3::Zero()) };
    }
    case Pattern::Circles:
    case Pattern::Helix:
    {
      const double r = std::hypot(x.x(), x.y());
      if (p.background && !InAnnulus(g, r))
      {
        return { background, Vector3::Zero() };
      }
      if (NearAxis(g, r))
      {
        return { Isotropic(BundleMeanDiffusivity(p)), Vector3::Zero() };
      }
      Vector3 e1, e2, e3;
      CircularFrame(p, x, r, e1, e2, e3);
      return { FromFrame(e1, e2, e3, BundleLambda(p)),
        BundleHasDirection(p) ? e1 : Vector3(Vector3::Zero()) };
    }
    case Pattern::ObliqueBundle:
    {
      Vector3 e1, e2, e3;
      ObliqueFrame(p, e1, e2, e3);
      if (p.background && !(DistanceFromAxis(x, e1) <= 0.3 * g.radius))
      {
        return { background, Vector3::Zero() };
      }
      return { FromFrame(e1, e2, e3, BundleLambda(p)),
        BundleHasDirection(p) ? e1 : Vector3(Vector3::Zero()) };
    }
    case Pattern::Crossing:
    {
      const CrossingState c = CrossingAt(g, x);
      const Vector3 none = Vector3::Zero();
      const bool directed = BundleHasDirection(p);
      if (c.inX && c.inY)
      {
        const Tensor sum = CrossingBundleX(p) + CrossingBundleY(p);
        return { 0.5 * sum, none };
      }
      if (c.inX)
      {
        return { CrossingBundleX(p), directed ? Vector3(Vector3::UnitX()) : none };
      }
      if (c.inY)
      {
        return { CrossingBundleY(p), directed ? Vector3(Vector3::UnitY()) : none };
      }
      return { background, none };
    }
    case Pattern::BrainLike:
    default:
    {
      const BrainSample s = BrainAt(p, g, x);
      if (s.count == 0)
      {
        return { background, Vector3::Zero() };
      }
      const bool single = s.count == 1 && BundleHasDirection(p);
      return { s.d, single ? s.direction : Vector3(Vector3::Zero()) };
    }
  }
}
} // namespace

Tensor TensorAt(const Parameters& p, const Vector3& x)
{
  return Evaluate(p, x).d;
}

Vector3 ExactDirection(const Parameters& p, const Vector3& x)
{
  return Evaluate(p, x).direction;
}

Tensor VoxelTensor(const Parameters& in, int i, int j, int k)
{
  const Parameters p = Sanitized(in);
  const std::array<double, 3> origin = Origin(p);
  const Vector3 x(origin[0] + i * p.spacing[0], origin[1] + j * p.spacing[1],
    origin[2] + k * p.spacing[2]);
  const Tensor d = TensorAt(p, x);
  const double sigma = std::abs(p.noiseLevel * (p.trace / 3.0));
  if (!(sigma > 0.0) || !std::isfinite(sigma))
  {
    return d;
  }
  const std::int64_t nx = p.dimensions[0];
  const std::int64_t ny = p.dimensions[1];
  const std::int64_t linear =
    static_cast<std::int64_t>(i) + nx * (static_cast<std::int64_t>(j) + ny * k);
  return AddNoise(d, NoiseTensor(p.noiseSeed, static_cast<std::uint64_t>(linear), sigma));
}
} // namespace phantom
} // namespace dti
