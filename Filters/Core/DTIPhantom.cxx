// DTIPhantom.cxx: analytic tensor fields (see DTIPhantom.h; formulas in docs/phantom.md).
#include "DTIPhantom.h"

#include "DTIRandom.h"

#include "DTIMeasures.h"
#include "DTIPhantomBasics.h"
#include "DTIPhantomNoise.h"

#include <Eigen/Geometry> // cross()

#include <algorithm>
#include <cmath>

namespace dti
{
namespace phantom
{
using namespace detail; // DTIPhantomBasics.h
namespace
{
/// Spacing magnitudes are capped here so that (n - 1) s never overflows.
constexpr double kMaxSpacing = 1e290;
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

Tensor Isotropic(double d)
{
  return d * Tensor::Identity();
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
