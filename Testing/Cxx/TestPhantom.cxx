// TestPhantom.cxx: the analytic phantoms of DTIPhantom.h against their formulas
// (docs/phantom.md): the Fig. 4 shapes, the known fibers, the crossing, the dense BrainLike field,
// support and background, the deterministic noise, degenerate parameters, symmetry.
#include "DTIEigenSystem.h"
#include "DTIMeasures.h"
#include "DTIPhantom.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <thread>
#include <vector>

namespace
{
using dti::Tensor;
using dti::Vector3;
using dti::phantom::Parameters;
using dti::phantom::Pattern;

constexpr double kPi = 3.14159265358979323846;

const Pattern kAllPatterns[] = { Pattern::LinearToPlanar, Pattern::LinearToSpherical,
  Pattern::RotatingPlane, Pattern::Circles, Pattern::Helix, Pattern::ObliqueBundle,
  Pattern::Crossing, Pattern::BrainLike };

Parameters Make(Pattern pattern, std::array<int, 3> dims = { { 32, 32, 8 } },
  std::array<double, 3> spacing = { { 2.0, 2.0, 2.0 } })
{
  Parameters p;
  p.pattern = pattern;
  p.dimensions = dims;
  p.spacing = spacing;
  return p;
}

/// World position of voxel (i, j, k), as vtkImageData computes it: origin + index * spacing.
Vector3 VoxelPoint(const Parameters& p, int i, int j, int k)
{
  const std::array<double, 3> o = dti::phantom::Origin(p);
  return Vector3(o[0] + i * p.spacing[0], o[1] + j * p.spacing[1], o[2] + k * p.spacing[2]);
}

/// Half the voxel-centre extent per axis, mm.
Vector3 HalfExtent(const Parameters& p)
{
  return Vector3(0.5 * (p.dimensions[0] - 1) * p.spacing[0],
    0.5 * (p.dimensions[1] - 1) * p.spacing[1], 0.5 * (p.dimensions[2] - 1) * p.spacing[2]);
}

/// R of Circles/Helix/ObliqueBundle/Crossing: half the smaller of the x and y extents.
double SupportRadius(const Parameters& p)
{
  const Vector3 h = HalfExtent(p);
  return std::min(h.x(), h.y());
}

struct Analysis
{
  dti::EigenSystem es;
  dti::Measures m;
};

Analysis Analyze(const Tensor& d)
{
  Analysis a;
  a.es = dti::ComputeEigenSystem(d);
  a.m = dti::ComputeMeasures(a.es.values);
  return a;
}

bool AllFinite(const Tensor& d)
{
  for (int i = 0; i < 9; ++i)
  {
    if (!std::isfinite(d(i)))
    {
      return false;
    }
  }
  return true;
}

bool ExactlySymmetric(const Tensor& d)
{
  return d(0, 1) == d(1, 0) && d(0, 2) == d(2, 0) && d(1, 2) == d(2, 1);
}

bool BitIdentical(const Tensor& a, const Tensor& b)
{
  for (int i = 0; i < 9; ++i)
  {
    if (!(a(i) == b(i)) || std::signbit(a(i)) != std::signbit(b(i)))
    {
      return false;
    }
  }
  return true;
}

double AbsDot(const Vector3& a, const Vector3& b)
{
  return std::abs(a.dot(b));
}

Vector3 BundleLambda(const Parameters& p)
{
  return Vector3(p.bundleEigenvalues[0], p.bundleEigenvalues[1], p.bundleEigenvalues[2]);
}

void ExpectIsotropic(const Tensor& d, double value, const char* where)
{
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      EXPECT_EQ(d(i, j), i == j ? value : 0.0) << where << " (" << i << ", " << j << ")";
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Geometry

TEST(Phantom, OriginCentresTheBox)
{
  Parameters p = Make(Pattern::LinearToPlanar, { { 32, 17, 1 } }, { { 2.0, 0.5, 3.0 } });
  const std::array<double, 3> o = dti::phantom::Origin(p);
  EXPECT_EQ(o[0], -31.0);
  EXPECT_EQ(o[1], -4.0);
  EXPECT_EQ(o[2], 0.0);
  // The last voxel centre is the mirror image of the first.
  const Vector3 first = VoxelPoint(p, 0, 0, 0);
  const Vector3 last = VoxelPoint(p, 31, 16, 0);
  EXPECT_EQ(first.x(), -last.x());
  EXPECT_EQ(first.y(), -last.y());
  EXPECT_EQ(first.z(), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Fig. 4 patterns

// (a): cl = m + (1 - m)(1 - v), cp = (1 - m) v, cs = 0, e1 = x, e2 = y, e3 = z.
TEST(Phantom, LinearToPlanarIsFig4a)
{
  for (double m : { 0.0, 0.25 })
  {
    Parameters p = Make(Pattern::LinearToPlanar, { { 9, 17, 5 } }, { { 1.5, 2.0, 2.5 } });
    p.minimumLinearity = m;
    for (int j = 0; j < 17; ++j)
    {
      const double v = j / 16.0;
      const double cl = m + (1.0 - m) * (1.0 - v);
      const double cp = (1.0 - m) * v;
      for (int i : { 0, 4, 8 })
      {
        for (int k : { 0, 2, 4 })
        {
          const Vector3 x = VoxelPoint(p, i, j, k);
          const Tensor d = dti::phantom::TensorAt(p, x);
          const Analysis a = Analyze(d);
          EXPECT_NEAR(a.m.cl, cl, 1e-9) << "m " << m << " v " << v;
          EXPECT_NEAR(a.m.cp, cp, 1e-9) << "m " << m << " v " << v;
          EXPECT_NEAR(a.m.cs, 0.0, 1e-9) << "m " << m << " v " << v;
          EXPECT_NEAR(d.trace(), p.trace, 1e-15);
          if (cl > 1e-6)
          {
            EXPECT_GT(AbsDot(a.es.e1(), Vector3::UnitX()), 1.0 - 1e-9) << "v " << v;
            EXPECT_EQ(dti::phantom::ExactDirection(p, x), Vector3::UnitX());
          }
          else
          {
            EXPECT_EQ(dti::phantom::ExactDirection(p, x), Vector3::Zero()) << "v " << v;
          }
          if (cp > 1e-6)
          {
            // The planar sines lie in the x-y plane: e2 = y, e3 = z (the view direction).
            EXPECT_GT(AbsDot(a.es.e3(), Vector3::UnitZ()), 1.0 - 1e-9) << "v " << v;
            if (cl > 1e-6)
            {
              EXPECT_GT(AbsDot(a.es.e2(), Vector3::UnitY()), 1.0 - 1e-9) << "v " << v;
            }
          }
        }
      }
    }
  }
}

// (b): cl = m + (1 - m)(1 - v), cs = (1 - m) v, cp = 0, e1 = x.
TEST(Phantom, LinearToSphericalIsFig4b)
{
  for (double m : { 0.0, 0.1 })
  {
    Parameters p = Make(Pattern::LinearToSpherical, { { 5, 21, 3 } });
    p.minimumLinearity = m;
    for (int j = 0; j < 21; ++j)
    {
      const double v = j / 20.0;
      const double cl = m + (1.0 - m) * (1.0 - v);
      const double cs = (1.0 - m) * v;
      for (int i = 0; i < 5; i += 2)
      {
        const Vector3 x = VoxelPoint(p, i, j, 1);
        const Tensor d = dti::phantom::TensorAt(p, x);
        const Analysis a = Analyze(d);
        EXPECT_NEAR(a.m.cl, cl, 1e-9) << "v " << v;
        EXPECT_NEAR(a.m.cp, 0.0, 1e-9) << "v " << v;
        EXPECT_NEAR(a.m.cs, cs, 1e-9) << "v " << v;
        EXPECT_NEAR(d.trace(), p.trace, 1e-15);
        if (cl > 1e-6)
        {
          EXPECT_GT(AbsDot(a.es.e1(), Vector3::UnitX()), 1.0 - 1e-9) << "v " << v;
          EXPECT_EQ(dti::phantom::ExactDirection(p, x), Vector3::UnitX());
        }
      }
    }
    // Top: spherical (with m = 0 exactly isotropic).
    const Analysis top = Analyze(dti::phantom::TensorAt(p, VoxelPoint(p, 2, 20, 1)));
    EXPECT_NEAR(top.m.cs, 1.0 - m, 1e-9);
  }
}

// (c): cp = 1 (cl = m, cp = 1 - m), e1 = x, e2 = (0, cos t, sin t), t = (pi / 2) u.
TEST(Phantom, RotatingPlaneIsFig4c)
{
  for (double m : { 0.0, 0.3 })
  {
    Parameters p = Make(Pattern::RotatingPlane, { { 17, 9, 5 } }, { { 2.0, 1.0, 3.0 } });
    p.minimumLinearity = m;
    for (int i = 0; i < 17; ++i)
    {
      const double theta = 0.5 * kPi * (i / 16.0);
      const Vector3 e2(0.0, std::cos(theta), std::sin(theta));
      const Vector3 normal(0.0, -std::sin(theta), std::cos(theta));
      for (int j : { 0, 4, 8 })
      {
        for (int k : { 0, 4 })
        {
          const Vector3 x = VoxelPoint(p, i, j, k);
          const Tensor d = dti::phantom::TensorAt(p, x);
          const Analysis a = Analyze(d);
          EXPECT_NEAR(a.m.cl, m, 1e-9);
          EXPECT_NEAR(a.m.cp, 1.0 - m, 1e-9);
          EXPECT_NEAR(a.m.cs, 0.0, 1e-9);
          EXPECT_NEAR(d.trace(), p.trace, 1e-15);
          // The diffusion plane, through its normal e3 (defined for every m).
          EXPECT_GT(AbsDot(a.es.e3(), normal), 1.0 - 1e-9) << "u " << i / 16.0;
          if (m > 0.0)
          {
            EXPECT_GT(AbsDot(a.es.e1(), Vector3::UnitX()), 1.0 - 1e-9);
            EXPECT_GT(AbsDot(a.es.e2(), e2), 1.0 - 1e-9) << "u " << i / 16.0;
            EXPECT_EQ(dti::phantom::ExactDirection(p, x), Vector3::UnitX());
          }
          else
          {
            // Purely planar: no fiber direction.
            EXPECT_EQ(dti::phantom::ExactDirection(p, x), Vector3::Zero());
          }
        }
      }
    }
    // Left: the plane is horizontal (x-y, normal z); right: vertical (x-z, normal y).
    const Analysis left = Analyze(dti::phantom::TensorAt(p, VoxelPoint(p, 0, 4, 2)));
    const Analysis right = Analyze(dti::phantom::TensorAt(p, VoxelPoint(p, 16, 4, 2)));
    EXPECT_GT(AbsDot(left.es.e3(), Vector3::UnitZ()), 1.0 - 1e-12);
    EXPECT_GT(AbsDot(right.es.e3(), Vector3::UnitY()), 1.0 - 1e-12);
  }
}

TEST(Phantom, Fig4TensorsHaveTheRequestedTraceAndEigenvalues)
{
  for (Pattern pattern :
    { Pattern::LinearToPlanar, Pattern::LinearToSpherical, Pattern::RotatingPlane })
  {
    Parameters p = Make(pattern, { { 6, 11, 4 } });
    p.trace = 3.0e-3;
    p.minimumLinearity = 0.2;
    for (int j = 0; j < 11; ++j)
    {
      const Analysis a = Analyze(dti::phantom::VoxelTensor(p, 2, j, 1));
      const double v = j / 10.0;
      const double m = p.minimumLinearity;
      double cl = m;
      double cp = 1.0 - m;
      double cs = 0.0;
      if (pattern == Pattern::LinearToPlanar)
      {
        cl = m + (1.0 - m) * (1.0 - v);
        cp = (1.0 - m) * v;
      }
      else if (pattern == Pattern::LinearToSpherical)
      {
        cl = m + (1.0 - m) * (1.0 - v);
        cp = 0.0;
        cs = (1.0 - m) * v;
      }
      const Vector3 expected = dti::EigenvaluesFromShape(cl, cp, cs, p.trace);
      EXPECT_LT((a.es.values - expected).norm(), 1e-15) << "pattern " << static_cast<int>(pattern);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Known fibers

/// Random points x in the box with r = |(x, y)| in [r0, r1] (world, mm).
std::vector<Vector3> RandomAnnulusPoints(const Parameters& p, double r0, double r1, int count,
  unsigned seed)
{
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Vector3 h = HalfExtent(p);
  std::vector<Vector3> points;
  while (static_cast<int>(points.size()) < count)
  {
    const double r = r0 + (r1 - r0) * unit(rng);
    const double phi = 2.0 * kPi * unit(rng);
    const double z = h.z() * (2.0 * unit(rng) - 1.0);
    points.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return points;
}

TEST(Phantom, CirclesE1IsTheAzimuthalDirection)
{
  Parameters p = Make(Pattern::Circles, { { 40, 40, 10 } });
  p.background = true;
  const double R = SupportRadius(p);
  for (const Vector3& x : RandomAnnulusPoints(p, 0.2 * R, 0.9 * R, 500, 1))
  {
    const Vector3 exact = dti::phantom::ExactDirection(p, x);
    const Vector3 phiHat = Vector3(-x.y(), x.x(), 0.0).normalized();
    EXPECT_GT(AbsDot(exact, phiHat), 1.0 - 1e-12);
    EXPECT_NEAR(exact.norm(), 1.0, 1e-12);
    const Analysis a = Analyze(dti::phantom::TensorAt(p, x));
    EXPECT_GT(AbsDot(a.es.e1(), exact), 1.0 - 1e-9);
    EXPECT_GT(AbsDot(a.es.e2(), Vector3(x.x(), x.y(), 0.0).normalized()), 1.0 - 1e-9);
    EXPECT_LT((a.es.values - BundleLambda(p)).norm(), 1e-15);
  }
}

TEST(Phantom, HelixE1IsTheTangentOfTheParametricHelix)
{
  for (double pitch : { 40.0, -25.0, 300.0 })
  {
    Parameters p = Make(Pattern::Helix, { { 40, 40, 20 } });
    p.helixPitch = pitch;
    p.background = true;
    const double R = SupportRadius(p);
    const double c = pitch / (2.0 * kPi);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int n = 0; n < 300; ++n)
    {
      // A point of the helix (r cos t, r sin t, c t + z0) and its tangent by central differences.
      const double r = R * (0.2 + 0.7 * unit(rng));
      const double t = 2.0 * kPi * unit(rng);
      const double z0 = HalfExtent(p).z() * (unit(rng) - 0.5);
      auto helix = [&](double s) { return Vector3(r * std::cos(s), r * std::sin(s), c * s + z0); };
      const double h = 1e-5;
      const Vector3 tangent = ((helix(t + h) - helix(t - h)) / (2.0 * h)).normalized();
      const Vector3 x = helix(t);
      const Vector3 exact = dti::phantom::ExactDirection(p, x);
      EXPECT_GT(AbsDot(exact, tangent), 1.0 - 1e-9) << "pitch " << pitch;
      const Analysis a = Analyze(dti::phantom::TensorAt(p, x));
      EXPECT_GT(AbsDot(a.es.e1(), exact), 1.0 - 1e-9);
      EXPECT_GT(AbsDot(a.es.e2(), Vector3(x.x(), x.y(), 0.0).normalized()), 1.0 - 1e-9);
      EXPECT_LT((a.es.values - BundleLambda(p)).norm(), 1e-15);
    }
  }
}

TEST(Phantom, HelixFibersKeepTheirRadius)
{
  // Integrating the exact direction field (RK4) from a point stays on the helix through it.
  Parameters p = Make(Pattern::Helix, { { 40, 40, 20 } });
  const double R = SupportRadius(p);
  Vector3 x(0.5 * R, 0.0, 0.0);
  const double step = 0.1;
  auto field = [&](const Vector3& y, const Vector3& previous)
  {
    Vector3 d = dti::phantom::ExactDirection(p, y);
    return d.dot(previous) < 0.0 ? Vector3(-d) : d;
  };
  Vector3 dir = dti::phantom::ExactDirection(p, x);
  const double c = p.helixPitch / (2.0 * kPi);
  double length = 0.0;
  for (int n = 0; n < 1000; ++n)
  {
    const Vector3 k1 = field(x, dir);
    const Vector3 k2 = field(x + 0.5 * step * k1, k1);
    const Vector3 k3 = field(x + 0.5 * step * k2, k2);
    const Vector3 k4 = field(x + step * k3, k3);
    dir = (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
    x += step * dir;
    length += step;
  }
  EXPECT_NEAR(std::hypot(x.x(), x.y()), 0.5 * R, 1e-6);
  // z advances by c per radian of azimuth: z = c * (arc length / sqrt(r^2 + c^2)).
  EXPECT_NEAR(std::abs(x.z()), std::abs(c) * length / std::hypot(0.5 * R, c), 1e-3);
}

TEST(Phantom, CirclesAndHelixAreIsotropicOnTheAxis)
{
  for (Pattern pattern : { Pattern::Circles, Pattern::Helix })
  {
    Parameters p = Make(pattern, { { 33, 33, 5 } });
    const double md = BundleLambda(p).sum() / 3.0;
    const double r0 = 0.5 * std::hypot(p.spacing[0], p.spacing[1]);
    for (const Vector3& x : { Vector3(0.0, 0.0, 0.0), Vector3(0.0, 0.0, 3.0),
           Vector3(0.6 * r0, 0.3 * r0, -1.0), VoxelPoint(p, 16, 16, 2) })
    {
      ExpectIsotropic(dti::phantom::TensorAt(p, x), md, "axis");
      EXPECT_EQ(dti::phantom::ExactDirection(p, x), Vector3::Zero());
    }
    // Just outside the core: the bundle tensor.
    const Analysis a = Analyze(dti::phantom::TensorAt(p, Vector3(1.01 * r0, 0.0, 0.0)));
    EXPECT_LT((a.es.values - BundleLambda(p)).norm(), 1e-15);
  }
}

TEST(Phantom, ObliqueBundleFollowsItsDirection)
{
  Parameters p = Make(Pattern::ObliqueBundle, { { 40, 40, 40 } });
  p.background = true;
  const Vector3 e1 = Vector3(1.0, 2.0, 3.0).normalized();
  // Documented e2: the coordinate axis of e1's smallest component (x), made perpendicular.
  const Vector3 e2 = (Vector3::UnitX() - e1.x() * e1).normalized();
  const double R = SupportRadius(p);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Vector3 h = HalfExtent(p);
  int tested = 0;
  while (tested < 300)
  {
    const Vector3 x(h.x() * unit(rng), h.y() * unit(rng), h.z() * unit(rng));
    const double distance = (x - x.dot(e1) * e1).norm();
    const Vector3 exact = dti::phantom::ExactDirection(p, x);
    if (distance > 0.3 * R * (1.0 + 1e-9))
    {
      EXPECT_EQ(exact, Vector3::Zero());
      ExpectIsotropic(dti::phantom::TensorAt(p, x), p.backgroundDiffusivity, "outside");
      continue;
    }
    if (distance > 0.3 * R * (1.0 - 1e-9))
    {
      continue; // on the boundary
    }
    ++tested;
    EXPECT_GT(AbsDot(exact, e1), 1.0 - 1e-12);
    const Analysis a = Analyze(dti::phantom::TensorAt(p, x));
    EXPECT_GT(AbsDot(a.es.e1(), exact), 1.0 - 1e-9);
    EXPECT_GT(AbsDot(a.es.e2(), e2), 1.0 - 1e-9);
    EXPECT_LT((a.es.values - BundleLambda(p)).norm(), 1e-15);
  }
  // Along an axis: e1 = z, e2 = x (smallest component, first on ties).
  p.bundleDirection = { { 0.0, 0.0, -5.0 } };
  const Analysis a = Analyze(dti::phantom::TensorAt(p, Vector3(0.0, 0.0, 10.0)));
  EXPECT_GT(AbsDot(a.es.e1(), Vector3::UnitZ()), 1.0 - 1e-12);
  EXPECT_GT(AbsDot(a.es.e2(), Vector3::UnitX()), 1.0 - 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Crossing

TEST(Phantom, CrossingIsOblateInTheOverlapAndLinearInTheArms)
{
  for (bool background : { false, true })
  {
    Parameters p = Make(Pattern::Crossing, { { 33, 33, 9 } });
    p.background = background;
    const double H = SupportRadius(p);
    const Vector3 l = BundleLambda(p);
    // Overlap: the average of the two bundles, diag((l1 + l2) / 2, (l1 + l2) / 2, l3).
    for (const Vector3& x : { Vector3(0.0, 0.0, 0.0), Vector3(0.1 * H, -0.1 * H, 0.05 * H) })
    {
      const Analysis a = Analyze(dti::phantom::TensorAt(p, x));
      EXPECT_GT(a.m.cp, a.m.cl);
      EXPECT_NEAR(a.m.cl, 0.0, 1e-9);
      EXPECT_NEAR(a.m.cp, 2.0 * (0.5 * (l[0] + l[1]) - l[2]) / l.sum(), 1e-9);
      EXPECT_LT((a.es.values - Vector3(0.5 * (l[0] + l[1]), 0.5 * (l[0] + l[1]), l[2])).norm(),
        1e-15);
      EXPECT_GT(AbsDot(a.es.e3(), Vector3::UnitZ()), 1.0 - 1e-9);
      EXPECT_EQ(dti::phantom::ExactDirection(p, x), Vector3::Zero());
    }
    // Arms: the bundle tensors.
    const Vector3 armX(0.7 * H, 0.1 * H, 0.0);
    const Vector3 armY(-0.1 * H, -0.7 * H, 0.1 * H);
    const Analysis ax = Analyze(dti::phantom::TensorAt(p, armX));
    const Analysis ay = Analyze(dti::phantom::TensorAt(p, armY));
    EXPECT_LT((ax.es.values - l).norm(), 1e-15);
    EXPECT_LT((ay.es.values - l).norm(), 1e-15);
    EXPECT_GT(ax.m.cl, ax.m.cp);
    EXPECT_GT(ay.m.cl, ay.m.cp);
    EXPECT_GT(AbsDot(ax.es.e1(), Vector3::UnitX()), 1.0 - 1e-12);
    EXPECT_GT(AbsDot(ay.es.e1(), Vector3::UnitY()), 1.0 - 1e-12);
    EXPECT_EQ(dti::phantom::ExactDirection(p, armX), Vector3::UnitX());
    EXPECT_EQ(dti::phantom::ExactDirection(p, armY), Vector3::UnitY());
    // Outside both bundles: the isotropic background, whatever p.background says.
    for (const Vector3& x : { Vector3(0.7 * H, 0.7 * H, 0.0), Vector3(0.0, 0.6 * H, 0.3 * H),
           Vector3(0.8 * H, 0.0, 0.26 * H) })
    {
      ExpectIsotropic(dti::phantom::TensorAt(p, x), p.backgroundDiffusivity, "crossing corner");
      EXPECT_EQ(dti::phantom::ExactDirection(p, x), Vector3::Zero());
    }
  }
}

// ---------------------------------------------------------------------------------------------
// BrainLike

double AnisotropicFraction(const Parameters& p, double* isotropicFraction = nullptr)
{
  long anisotropic = 0;
  long isotropic = 0;
  long total = 0;
  for (int k = 0; k < p.dimensions[2]; ++k)
  {
    for (int j = 0; j < p.dimensions[1]; ++j)
    {
      for (int i = 0; i < p.dimensions[0]; ++i)
      {
        const Tensor d = dti::phantom::VoxelTensor(p, i, j, k);
        const Analysis a = Analyze(d);
        anisotropic += a.m.fa > 0.4 ? 1 : 0;
        isotropic += d == p.backgroundDiffusivity * Tensor::Identity() ? 1 : 0;
        ++total;
      }
    }
  }
  if (isotropicFraction)
  {
    *isotropicFraction = static_cast<double>(isotropic) / total;
  }
  return static_cast<double>(anisotropic) / total;
}

TEST(Phantom, BrainLikeIsMostlyAnisotropic)
{
  for (std::array<int, 3> dims : { std::array<int, 3>{ { 32, 32, 8 } },
         std::array<int, 3>{ { 64, 64, 32 } }, std::array<int, 3>{ { 40, 48, 24 } } })
  {
    const Parameters p = Make(Pattern::BrainLike, dims, { { 1.0, 1.0, 1.5 } });
    double isotropic = 0.0;
    const double fraction = AnisotropicFraction(p, &isotropic);
    EXPECT_GE(fraction, 0.45) << dims[0] << "x" << dims[1] << "x" << dims[2];
    // It is a union of bundles in an isotropic background, not a filled box.
    EXPECT_GT(isotropic, 0.3);
    EXPECT_LT(fraction + isotropic, 1.0 + 1e-12);
  }
}

TEST(Phantom, BrainLikeSingleBundleRegionsFollowExactDirection)
{
  const Parameters p = Make(Pattern::BrainLike, { { 64, 64, 32 } }, { { 1.0, 1.0, 1.0 } });
  const Vector3 h = HalfExtent(p);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int directed = 0;
  int undirected = 0;
  for (int n = 0; n < 4000; ++n)
  {
    const Vector3 x(h.x() * unit(rng), h.y() * unit(rng), h.z() * unit(rng));
    const Vector3 exact = dti::phantom::ExactDirection(p, x);
    const Tensor d = dti::phantom::TensorAt(p, x);
    EXPECT_NEAR(d.trace(), d == p.backgroundDiffusivity * Tensor::Identity()
        ? 3.0 * p.backgroundDiffusivity : BundleLambda(p).sum(), 1e-15);
    if (exact == Vector3::Zero())
    {
      ++undirected;
      continue;
    }
    ++directed;
    const Analysis a = Analyze(d);
    EXPECT_NEAR(exact.norm(), 1.0, 1e-12);
    EXPECT_GT(AbsDot(a.es.e1(), exact), 1.0 - 1e-9);
    EXPECT_LT((a.es.values - BundleLambda(p)).norm(), 1e-15);
  }
  EXPECT_GT(directed, 1000);
  EXPECT_GT(undirected, 1000);
}

/// Streamline along e1 of the continuous field (midpoint rule) from x in both directions, until
/// FA < 0.3 or the box is left. Returns the length and the largest angle (degrees) between two
/// tangents of the line, oriented consistently along it (so up to 180 for a U-turn).
void Track(const Parameters& p, const Vector3& seed, double& length, double& maxTurnDegrees)
{
  const Vector3 h = HalfExtent(p);
  const double step = 0.25;
  std::vector<Vector3> tangents;
  length = 0.0;
  for (double sign : { 1.0, -1.0 })
  {
    Vector3 x = seed;
    Vector3 dir = sign * Analyze(dti::phantom::TensorAt(p, seed)).es.e1();
    for (int n = 0; n < 4000; ++n)
    {
      auto directionAt = [&](const Vector3& y, const Vector3& previous, bool& ok)
      {
        const Analysis a = Analyze(dti::phantom::TensorAt(p, y));
        ok = a.m.fa >= 0.3;
        const Vector3 e1 = a.es.e1();
        return e1.dot(previous) < 0.0 ? Vector3(-e1) : e1;
      };
      bool ok = false;
      const Vector3 k1 = directionAt(x, dir, ok);
      if (!ok)
      {
        break;
      }
      const Vector3 k2 = directionAt(x + 0.5 * step * k1, k1, ok);
      const Vector3 next = x + step * k2;
      if ((next.cwiseAbs() - h).maxCoeff() > 0.0)
      {
        break;
      }
      x = next;
      dir = k2;
      length += step;
      tangents.push_back(sign * dir); // oriented along the whole line
    }
  }
  maxTurnDegrees = 0.0;
  for (std::size_t a = 0; a < tangents.size(); a += 7)
  {
    for (std::size_t b = a + 1; b < tangents.size(); b += 7)
    {
      const double c = std::clamp(tangents[a].dot(tangents[b]), -1.0, 1.0);
      maxTurnDegrees = std::max(maxTurnDegrees, std::acos(c) * 180.0 / kPi);
    }
  }
}

TEST(Phantom, BrainLikeFibersAreLongAndCurved)
{
  const Parameters p = Make(Pattern::BrainLike, { { 64, 64, 32 } }, { { 1.0, 1.0, 1.0 } });
  const Vector3 h = HalfExtent(p); // 31.5 x 31.5 x 15.5 mm
  struct Seed
  {
    Vector3 q; // normalized centred coordinates
    double minimumLength;
    double minimumTurn;
  };
  const Seed seeds[] = {
    // The top of the callosal arch: over the centre and down both projection bundles (a long
    // inverted U, about 100 mm, turning by about 180 degrees).
    { Vector3(0.0, 0.3, 0.0), 2.5 * h.x(), 150.0 },
    // An arcuate arc (y-z plane): C-shaped, about 90 mm.
    { Vector3(0.8, -0.1, 0.55), 2.5 * h.x(), 120.0 },
    // A U-fiber under the top surface: short (about 21 mm), U-shaped (about 140 degrees).
    { Vector3(-0.5, 0.7, 0.3), 15.0, 100.0 },
  };
  for (const Seed& seed : seeds)
  {
    double length = 0.0;
    double turn = 0.0;
    Track(p, seed.q.cwiseProduct(h), length, turn);
    SCOPED_TRACE(::testing::Message() << "seed q = " << seed.q.transpose() << ", length "
                                      << length << " mm, turn " << turn << " degrees");
    EXPECT_GT(length, seed.minimumLength);
    EXPECT_GT(turn, seed.minimumTurn);
  }
}

// ---------------------------------------------------------------------------------------------
// Support and background

TEST(Phantom, BackgroundReplacesTheTensorOutsideTheSupportOnly)
{
  // Fig. 4 patterns: the box inset by 10 % on every side (u, v, w in [0.1, 0.9]).
  for (Pattern pattern :
    { Pattern::LinearToPlanar, Pattern::LinearToSpherical, Pattern::RotatingPlane })
  {
    Parameters off = Make(pattern, { { 21, 21, 11 } });
    Parameters on = off;
    on.background = true;
    for (int i = 0; i < 21; ++i)
    {
      for (int j = 0; j < 21; j += 4)
      {
        for (int k = 0; k < 11; k += 2)
        {
          const double u = i / 20.0, v = j / 20.0, w = k / 10.0;
          const bool inside = u > 0.1 - 1e-9 && u < 0.9 + 1e-9 && v > 0.1 - 1e-9 &&
            v < 0.9 + 1e-9 && w > 0.1 - 1e-9 && w < 0.9 + 1e-9;
          const bool onEdge = std::abs(u - 0.1) < 1e-9 || std::abs(u - 0.9) < 1e-9 ||
            std::abs(v - 0.1) < 1e-9 || std::abs(v - 0.9) < 1e-9 ||
            std::abs(w - 0.1) < 1e-9 || std::abs(w - 0.9) < 1e-9;
          if (onEdge)
          {
            continue;
          }
          const Tensor a = dti::phantom::VoxelTensor(on, i, j, k);
          const Tensor b = dti::phantom::VoxelTensor(off, i, j, k);
          if (inside)
          {
            EXPECT_TRUE(BitIdentical(a, b));
          }
          else
          {
            ExpectIsotropic(a, on.backgroundDiffusivity, "Fig. 4 outside");
            EXPECT_EQ(dti::phantom::ExactDirection(on, VoxelPoint(on, i, j, k)), Vector3::Zero());
            // Without the background the formula extends to the border (never isotropic here
            // except at the top of LinearToSpherical).
            if (!(pattern == Pattern::LinearToSpherical && j == 20))
            {
              EXPECT_GT(Analyze(b).m.fa, 0.1);
            }
          }
        }
      }
    }
  }
  // Circles / Helix: the annulus 0.2 R <= r <= 0.9 R.
  for (Pattern pattern : { Pattern::Circles, Pattern::Helix })
  {
    Parameters off = Make(pattern, { { 41, 31, 5 } });
    Parameters on = off;
    on.background = true;
    const double R = SupportRadius(on); // 30 mm (y)
    EXPECT_EQ(R, 30.0);
    for (double r : { 0.1, 0.19, 0.21, 0.5, 0.89, 0.91, 0.99 })
    {
      const Vector3 x(r * R * std::cos(1.0), r * R * std::sin(1.0), 2.0);
      const Tensor a = dti::phantom::TensorAt(on, x);
      const Tensor b = dti::phantom::TensorAt(off, x);
      if (r > 0.2 && r < 0.9)
      {
        EXPECT_TRUE(BitIdentical(a, b)) << r;
        EXPECT_NE(dti::phantom::ExactDirection(on, x), Vector3::Zero());
      }
      else
      {
        ExpectIsotropic(a, on.backgroundDiffusivity, "annulus outside");
        EXPECT_GT(Analyze(b).m.fa, 0.5) << r;
        EXPECT_EQ(dti::phantom::ExactDirection(on, x), Vector3::Zero());
        EXPECT_NE(dti::phantom::ExactDirection(off, x), Vector3::Zero());
      }
    }
  }
  // ObliqueBundle: the cylinder of radius 0.3 R around the axis through the centre.
  {
    Parameters off = Make(Pattern::ObliqueBundle, { { 31, 41, 21 } });
    Parameters on = off;
    on.background = true;
    const double R = SupportRadius(on);
    const Vector3 e1 = Vector3(1.0, 2.0, 3.0).normalized();
    const Vector3 across = Vector3::UnitX().cross(e1).normalized();
    for (double d : { 0.0, 0.1, 0.29, 0.31, 0.5 })
    {
      const Vector3 x = 4.0 * e1 + d * R * across;
      const Tensor a = dti::phantom::TensorAt(on, x);
      if (d < 0.3)
      {
        EXPECT_TRUE(BitIdentical(a, dti::phantom::TensorAt(off, x)));
      }
      else
      {
        ExpectIsotropic(a, on.backgroundDiffusivity, "oblique outside");
      }
    }
  }
  // Crossing and BrainLike: their bundles are the support, with or without p.background.
  for (Pattern pattern : { Pattern::Crossing, Pattern::BrainLike })
  {
    Parameters off = Make(pattern);
    Parameters on = off;
    on.background = true;
    on.backgroundDiffusivity = off.backgroundDiffusivity = 0.9e-3;
    int backgroundVoxels = 0;
    for (int k = 0; k < 8; ++k)
    {
      for (int j = 0; j < 32; ++j)
      {
        for (int i = 0; i < 32; ++i)
        {
          const Tensor a = dti::phantom::VoxelTensor(on, i, j, k);
          EXPECT_TRUE(BitIdentical(a, dti::phantom::VoxelTensor(off, i, j, k)));
          backgroundVoxels += a == 0.9e-3 * Tensor::Identity() ? 1 : 0;
        }
      }
    }
    EXPECT_GT(backgroundVoxels, 1000);
    ExpectIsotropic(
      dti::phantom::VoxelTensor(off, 0, 0, 0), 0.9e-3, "corner");
  }
}

// ---------------------------------------------------------------------------------------------
// Noise

TEST(Phantom, ZeroNoiseIsBitIdenticalToTensorAt)
{
  for (Pattern pattern : kAllPatterns)
  {
    Parameters p = Make(pattern, { { 16, 16, 4 } });
    p.noiseSeed = 99; // irrelevant without noise
    for (int k = 0; k < 4; ++k)
    {
      for (int j = 0; j < 16; ++j)
      {
        for (int i = 0; i < 16; ++i)
        {
          const Tensor a = dti::phantom::VoxelTensor(p, i, j, k);
          const Tensor b = dti::phantom::TensorAt(p, VoxelPoint(p, i, j, k));
          ASSERT_TRUE(BitIdentical(a, b)) << static_cast<int>(pattern) << " " << i << " " << j
                                          << " " << k;
        }
      }
    }
  }
}

std::vector<Tensor> AllVoxels(const Parameters& p, const std::vector<int>& order)
{
  std::vector<Tensor> out(order.size());
  const int nx = p.dimensions[0];
  const int ny = p.dimensions[1];
  for (int n : order)
  {
    out[n] = dti::phantom::VoxelTensor(p, n % nx, (n / nx) % ny, n / (nx * ny));
  }
  return out;
}

std::vector<int> Iota(int count)
{
  std::vector<int> order(count);
  std::iota(order.begin(), order.end(), 0);
  return order;
}

TEST(Phantom, NoiseIsDeterministicAndIndependentOfEvaluationOrder)
{
  Parameters p = Make(Pattern::Helix, { { 20, 18, 6 } });
  p.noiseLevel = 0.2;
  p.noiseSeed = 1234;
  const int count = 20 * 18 * 6;
  const std::vector<Tensor> forward = AllVoxels(p, Iota(count));
  std::vector<int> shuffled = Iota(count);
  std::mt19937 rng(5);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  const std::vector<Tensor> random = AllVoxels(p, shuffled);
  // Several threads, interleaved.
  std::vector<Tensor> threaded(count);
  {
    std::vector<std::thread> workers;
    const int threads = 4;
    for (int t = 0; t < threads; ++t)
    {
      workers.emplace_back([&, t]
        {
          for (int n = count - 1 - t; n >= 0; n -= threads)
          {
            threaded[n] = dti::phantom::VoxelTensor(p, n % 20, (n / 20) % 18, n / 360);
          }
        });
    }
    for (std::thread& w : workers)
    {
      w.join();
    }
  }
  Parameters same = p; // a fresh copy with the same seed
  const std::vector<Tensor> again = AllVoxels(same, Iota(count));
  Parameters other = p;
  other.noiseSeed = 1235;
  const std::vector<Tensor> different = AllVoxels(other, Iota(count));
  int differing = 0;
  for (int n = 0; n < count; ++n)
  {
    ASSERT_TRUE(BitIdentical(forward[n], random[n])) << n;
    ASSERT_TRUE(BitIdentical(forward[n], threaded[n])) << n;
    ASSERT_TRUE(BitIdentical(forward[n], again[n])) << n;
    ASSERT_TRUE(ExactlySymmetric(forward[n])) << n;
    differing += (forward[n] - different[n]).cwiseAbs().minCoeff() > 0.0 ? 1 : 0;
  }
  EXPECT_EQ(differing, count); // every entry of every voxel changes with the seed
  // The noise really is there.
  const Tensor clean = dti::phantom::TensorAt(p, VoxelPoint(p, 3, 4, 5));
  EXPECT_GT((forward[3 + 20 * (4 + 18 * 5)] - clean).cwiseAbs().minCoeff(), 0.0);
}

TEST(Phantom, NoiseHasTheDocumentedDistribution)
{
  // sigma = noiseLevel * trace / 3; diagonal N(0, sigma^2), off-diagonal N(0, sigma^2 / 2).
  Parameters p = Make(Pattern::LinearToPlanar, { { 64, 64, 16 } });
  p.noiseLevel = 0.1;
  p.noiseSeed = 2024;
  const double sigma = p.noiseLevel * p.trace / 3.0;
  const int entries[6][2] = { { 0, 0 }, { 1, 1 }, { 2, 2 }, { 0, 1 }, { 0, 2 }, { 1, 2 } };
  double sum[6] = {}, sum2[6] = {}, sum4[6] = {}, cross01 = 0.0, cross03 = 0.0;
  long n = 0;
  for (int k = 0; k < 16; ++k)
  {
    for (int j = 0; j < 64; ++j)
    {
      for (int i = 0; i < 64; ++i)
      {
        const Tensor noisy = dti::phantom::VoxelTensor(p, i, j, k);
        const Tensor noise = noisy - dti::phantom::TensorAt(p, VoxelPoint(p, i, j, k));
        ASSERT_TRUE(ExactlySymmetric(noisy));
        double z[6];
        for (int c = 0; c < 6; ++c)
        {
          z[c] = noise(entries[c][0], entries[c][1]) / sigma;
          sum[c] += z[c];
          sum2[c] += z[c] * z[c];
          sum4[c] += z[c] * z[c] * z[c] * z[c];
        }
        cross01 += z[0] * z[1];
        cross03 += z[0] * z[3];
        ++n;
      }
    }
  }
  for (int c = 0; c < 6; ++c)
  {
    const double expectedVariance = c < 3 ? 1.0 : 0.5;
    const double mean = sum[c] / n;
    const double variance = sum2[c] / n - mean * mean;
    EXPECT_LT(std::abs(mean), 5.0 * std::sqrt(expectedVariance / n)) << "entry " << c;
    EXPECT_NEAR(std::sqrt(variance / expectedVariance), 1.0, 0.02) << "entry " << c;
    // Gaussian: kurtosis 3.
    EXPECT_NEAR(sum4[c] / n / (variance * variance), 3.0, 0.15) << "entry " << c;
  }
  EXPECT_LT(std::abs(cross01 / n), 5.0 / std::sqrt(static_cast<double>(n)));
  EXPECT_LT(std::abs(cross03 / n), 5.0 * std::sqrt(0.5 / n));
}

TEST(Phantom, NoiseValuesArePinned)
{
  // The generator is specified bit for bit (splitmix64, Marsaglia's polar method, log from basic
  // operations): these values must be the same on every platform with IEEE doubles. The
  // voxel is in the Crossing background, where TensorAt is exactly 0.7e-3 I.
  Parameters p = Make(Pattern::Crossing);
  p.noiseLevel = 0.1;
  p.noiseSeed = 12345;
  ExpectIsotropic(dti::phantom::TensorAt(p, VoxelPoint(p, 0, 0, 0)), 0.7e-3, "pinned voxel");
  const Tensor d = dti::phantom::VoxelTensor(p, 0, 0, 0);
  const Tensor e = dti::phantom::VoxelTensor(p, 31, 30, 7);
  const double expected[12] = {
    0x1.4f6250452ce4ep-11, 0x1.52712654cb1b1p-11, 0x1.72ca709bf2922p-11,
    -0x1.06051d27a1154p-14, -0x1.f03fb1c6ba229p-17, -0x1.c4d7cb96f9306p-16,
    0x1.c732ed031ccap-11, 0x1.6b63f05bf5ed2p-11, 0x1.7b26720411721p-11,
    -0x1.3d8e2a4174c64p-18, -0x1.097b90e2dfc3cp-14, -0x1.7207433eac474p-20 };
  const double actual[12] = { d(0, 0), d(1, 1), d(2, 2), d(0, 1), d(0, 2), d(1, 2), e(0, 0),
    e(1, 1), e(2, 2), e(0, 1), e(0, 2), e(1, 2) };
  for (int c = 0; c < 12; ++c)
  {
    EXPECT_EQ(actual[c], expected[c]) << "value " << c;
  }
}

// ---------------------------------------------------------------------------------------------
// Robustness and symmetry

TEST(Phantom, DegenerateParametersGiveFiniteTensors)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Parameters> variants;
  auto add = [&](auto change)
  {
    Parameters p = Make(Pattern::LinearToPlanar, { { 9, 7, 3 } });
    change(p);
    variants.push_back(p);
  };
  add([](Parameters&) {});
  add([](Parameters& p) { p.dimensions = { { 1, 1, 1 } }; });
  add([](Parameters& p) { p.dimensions = { { 1, 12, 1 } }; });
  add([](Parameters& p) { p.dimensions = { { 12, 1, 4 } }; });
  add([](Parameters& p) { p.dimensions = { { 12, 10, 1 } }; });
  add([](Parameters& p) { p.dimensions = { { 0, -3, 2 } }; });
  add([](Parameters& p) { p.spacing = { { 1e-300, 1e-300, 1e-300 } }; });
  add([](Parameters& p) { p.spacing = { { 4e-320, 1e-310, 1.0 } }; });
  add([](Parameters& p) { p.spacing = { { 1e300, 1e300, 1e300 } }; });
  add([](Parameters& p) { p.spacing = { { 1e308, 1.7e308, 1.0 } }; });
  add([](Parameters& p) { p.spacing = { { 0.0, 0.0, 0.0 } }; });
  add([](Parameters& p) { p.spacing = { { -2.0, 2.0, -1.0 } }; });
  add([=](Parameters& p) { p.spacing = { { nan, inf, -inf } }; });
  add([](Parameters& p) { p.trace = 0.0; });
  add([](Parameters& p) { p.trace = -1e-3; });
  add([=](Parameters& p) { p.trace = nan; });
  add([](Parameters& p) { p.trace = 1e300; });
  add([](Parameters& p) { p.bundleEigenvalues = { { 0.0, 0.0, 0.0 } }; });
  add([](Parameters& p) { p.bundleEigenvalues = { { 1e-3, 1e-3, 1e-3 } }; });
  add([](Parameters& p) { p.bundleEigenvalues = { { 0.3e-3, 0.5e-3, 1.7e-3 } }; });
  add([=](Parameters& p) { p.bundleEigenvalues = { { nan, inf, 1e-3 } }; });
  add([](Parameters& p) { p.minimumLinearity = -1.0; });
  add([](Parameters& p) { p.minimumLinearity = 2.0; });
  add([=](Parameters& p) { p.minimumLinearity = nan; });
  add([](Parameters& p) { p.helixPitch = 0.0; });
  add([](Parameters& p) { p.helixPitch = 1e300; });
  add([](Parameters& p) { p.helixPitch = -1e-300; });
  add([=](Parameters& p) { p.helixPitch = inf; });
  add([](Parameters& p) { p.bundleDirection = { { 0.0, 0.0, 0.0 } }; });
  add([](Parameters& p) { p.bundleDirection = { { 0.0, 0.0, 1.0 } }; });
  add([](Parameters& p) { p.bundleDirection = { { 1e-300, 0.0, 0.0 } }; });
  add([](Parameters& p) { p.bundleDirection = { { 1e300, 1e300, -1e300 } }; });
  add([=](Parameters& p) { p.bundleDirection = { { nan, 1.0, 0.0 } }; });
  add([=](Parameters& p) { p.background = true; p.backgroundDiffusivity = nan; });
  add([](Parameters& p) { p.background = true; p.backgroundDiffusivity = 0.0; });
  add([](Parameters& p) { p.noiseLevel = 1e6; p.noiseSeed = ~0ull; });
  add([=](Parameters& p) { p.noiseLevel = nan; });
  add([=](Parameters& p) { p.noiseLevel = inf; });
  add([](Parameters& p) { p.noiseLevel = -0.5; p.spacing = { { 1e-300, 1e300, 0.0 } }; });

  const Vector3 probes[] = { Vector3(0.0, 0.0, 0.0), Vector3(1e6, -1e6, 3.0),
    Vector3(1e300, -1e300, 1e300), Vector3(1.7e308, 1.7e308, -1.7e308),
    Vector3(nan, 0.0, 0.0), Vector3(inf, -inf, 1.0), Vector3(1e-310, 0.0, -1e-310) };
  for (std::size_t v = 0; v < variants.size(); ++v)
  {
    for (Pattern pattern : kAllPatterns)
    {
      Parameters p = variants[v];
      p.pattern = pattern;
      SCOPED_TRACE(::testing::Message() << "variant " << v << " pattern "
                                        << static_cast<int>(pattern));
      const std::array<double, 3> o = dti::phantom::Origin(p);
      EXPECT_TRUE(std::isfinite(o[0]) && std::isfinite(o[1]) && std::isfinite(o[2]));
      const int nx = std::max(1, p.dimensions[0]);
      const int ny = std::max(1, p.dimensions[1]);
      const int nz = std::max(1, p.dimensions[2]);
      for (int k = 0; k < nz; ++k)
      {
        for (int j = 0; j < ny; ++j)
        {
          for (int i = 0; i < nx; ++i)
          {
            const Tensor d = dti::phantom::VoxelTensor(p, i, j, k);
            ASSERT_TRUE(AllFinite(d)) << i << " " << j << " " << k << "\n" << d;
            ASSERT_TRUE(ExactlySymmetric(d));
          }
        }
      }
      for (const Vector3& x : probes)
      {
        const Tensor d = dti::phantom::TensorAt(p, x);
        EXPECT_TRUE(AllFinite(d)) << x.transpose() << "\n" << d;
        EXPECT_TRUE(ExactlySymmetric(d));
        const Vector3 e = dti::phantom::ExactDirection(p, x);
        EXPECT_TRUE(std::isfinite(e.x()) && std::isfinite(e.y()) && std::isfinite(e.z()));
        EXPECT_TRUE(e == Vector3::Zero() || std::abs(e.norm() - 1.0) < 1e-12) << e.transpose();
      }
    }
  }
}

TEST(Phantom, EveryTensorIsSymmetricAndPositiveSemiDefinite)
{
  for (Pattern pattern : kAllPatterns)
  {
    for (bool background : { false, true })
    {
      Parameters p = Make(pattern, { { 24, 20, 6 } }, { { 1.5, 2.0, 2.5 } });
      p.background = background;
      for (int k = 0; k < 6; ++k)
      {
        for (int j = 0; j < 20; ++j)
        {
          for (int i = 0; i < 24; ++i)
          {
            const Tensor d = dti::phantom::VoxelTensor(p, i, j, k);
            ASSERT_TRUE(ExactlySymmetric(d));
            const Vector3 exact = dti::phantom::ExactDirection(p, VoxelPoint(p, i, j, k));
            ASSERT_TRUE(exact == Vector3::Zero() || std::abs(exact.norm() - 1.0) < 1e-12);
            const dti::EigenSystem es = dti::ComputeEigenSystem(d);
            EXPECT_GE(es.values[2], -1e-12 * std::abs(es.values[0]))
              << static_cast<int>(pattern) << " " << i << " " << j << " " << k;
          }
        }
      }
      p.noiseLevel = 0.3;
      p.noiseSeed = 77;
      for (int n = 0; n < 24 * 20 * 6; n += 5)
      {
        ASSERT_TRUE(ExactlySymmetric(dti::phantom::VoxelTensor(p, n % 24, (n / 24) % 20, n / 480)));
      }
    }
  }
}
} // namespace
