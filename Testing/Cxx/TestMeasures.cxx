// TestMeasures.cxx: Table 1 measures and Eq. (1) normalized eigenvalues (DTIMeasures.h).
#include "DTIEigenSystem.h"
#include "DTIMeasures.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <random>
#include <string>

namespace
{
using dti::Measures;
using dti::Vector3;
constexpr double kEps = DBL_EPSILON;

// Table 1 evaluated literally in long double, for positive eigenvalues of moderate scale.
struct Reference
{
  long double cl, cp, cs, fa, ra, mu1, mu2, j4;
  long double ln[3];
};

Reference Literal(long double l1, long double l2, long double l3)
{
  Reference r;
  r.mu1 = (l1 + l2 + l3) / 3;
  r.mu2 = ((l1 - l2) * (l1 - l2) + (l2 - l3) * (l2 - l3) + (l1 - l3) * (l1 - l3)) / 9;
  r.j4 = l1 * l1 + l2 * l2 + l3 * l3;
  r.cl = (l1 - l2) / (3 * r.mu1);
  r.cp = 2 * (l2 - l3) / (3 * r.mu1);
  r.cs = l3 / r.mu1;
  r.fa = 3 / std::sqrt(2.0L) * std::sqrt(r.mu2 / r.j4);
  r.ra = std::sqrt(r.mu2) / (std::sqrt(2.0L) * r.mu1);
  r.ln[0] = l1 / (3 * r.mu1);
  r.ln[1] = l2 / (3 * r.mu1);
  r.ln[2] = l3 / (3 * r.mu1);
  return r;
}

// Every documented invariant, for any input.
void ExpectInvariants(const Measures& m, const std::string& where)
{
  for (double v : { m.cl, m.cp, m.cs, m.fa, m.ra, m.normalized[0], m.normalized[1],
         m.normalized[2] })
  {
    EXPECT_TRUE(std::isfinite(v)) << where;
    EXPECT_GE(v, 0.0) << where;
    EXPECT_LE(v, 1.0) << where;
  }
  EXPECT_NEAR(m.cl + m.cp + m.cs, 1.0, 4 * kEps) << where;
  EXPECT_NEAR(m.normalized.sum(), 1.0, 4 * kEps) << where;
  EXPECT_GE(m.normalized[0], m.normalized[1]) << where;
  EXPECT_GE(m.normalized[1], m.normalized[2]) << where;
  EXPECT_TRUE(std::isfinite(m.md)) << where;
  EXPECT_FALSE(std::isnan(m.mu1) || std::isnan(m.mu2) || std::isnan(m.j4)) << where;
  EXPECT_GE(m.mu1, 0.0) << where;
  EXPECT_GE(m.mu2, 0.0) << where;
  EXPECT_GE(m.j4, 0.0) << where;
}

void ExpectIsotropicLimit(const Measures& m, const std::string& where)
{
  EXPECT_EQ(m.cl, 0.0) << where;
  EXPECT_EQ(m.cp, 0.0) << where;
  EXPECT_EQ(m.cs, 1.0) << where;
  EXPECT_EQ(m.fa, 0.0) << where;
  EXPECT_EQ(m.ra, 0.0) << where;
  for (int i = 0; i < 3; ++i)
  {
    EXPECT_EQ(m.normalized[i], 1.0 / 3.0) << where;
  }
}
} // namespace

// ---------------------------------------------------------------------------------------------
// Hand-computed values
TEST(Measures, Linear100)
{
  const Measures m = dti::ComputeMeasures(Vector3(1, 0, 0));
  EXPECT_DOUBLE_EQ(m.cl, 1.0);
  EXPECT_DOUBLE_EQ(m.cp, 0.0);
  EXPECT_DOUBLE_EQ(m.cs, 0.0);
  EXPECT_DOUBLE_EQ(m.fa, 1.0);
  EXPECT_DOUBLE_EQ(m.ra, 1.0);
  EXPECT_DOUBLE_EQ(m.md, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.mu1, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.mu2, 2.0 / 9.0);
  EXPECT_DOUBLE_EQ(m.j4, 1.0);
  EXPECT_EQ(m.normalized, Vector3(1, 0, 0));
  EXPECT_FALSE(m.nonPositive);
  EXPECT_TRUE(m.valid);
}

TEST(Measures, Planar110)
{
  const Measures m = dti::ComputeMeasures(Vector3(1, 1, 0));
  EXPECT_DOUBLE_EQ(m.cl, 0.0);
  EXPECT_DOUBLE_EQ(m.cp, 1.0);
  EXPECT_DOUBLE_EQ(m.cs, 0.0);
  EXPECT_DOUBLE_EQ(m.fa, std::sqrt(0.5)); // 3/sqrt2 * sqrt((2/9) / 2)
  EXPECT_DOUBLE_EQ(m.ra, 0.5);            // sqrt(2/9) / (sqrt2 * 2/3)
  EXPECT_DOUBLE_EQ(m.md, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.mu2, 2.0 / 9.0);
  EXPECT_DOUBLE_EQ(m.j4, 2.0);
  EXPECT_DOUBLE_EQ(m.normalized[0], 0.5);
  EXPECT_DOUBLE_EQ(m.normalized[1], 0.5);
  EXPECT_DOUBLE_EQ(m.normalized[2], 0.0);
}

TEST(Measures, Spherical111)
{
  const Measures m = dti::ComputeMeasures(Vector3(1, 1, 1));
  EXPECT_EQ(m.cl, 0.0);
  EXPECT_EQ(m.cp, 0.0);
  EXPECT_EQ(m.cs, 1.0);
  EXPECT_EQ(m.fa, 0.0);
  EXPECT_EQ(m.ra, 0.0);
  EXPECT_DOUBLE_EQ(m.md, 1.0);
  EXPECT_DOUBLE_EQ(m.mu2, 0.0);
  EXPECT_DOUBLE_EQ(m.j4, 3.0);
  EXPECT_DOUBLE_EQ(m.normalized[0], 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.normalized[2], 1.0 / 3.0);
}

TEST(Measures, General321)
{
  // mu1 = 2, mu2 = (1 + 1 + 4) / 9 = 2/3, J4 = 14.
  const Measures m = dti::ComputeMeasures(Vector3(3, 2, 1));
  EXPECT_DOUBLE_EQ(m.cl, 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(m.cp, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.cs, 0.5);
  EXPECT_DOUBLE_EQ(m.fa, 3.0 / std::sqrt(2.0) * std::sqrt((2.0 / 3.0) / 14.0));
  EXPECT_DOUBLE_EQ(m.ra, std::sqrt(2.0 / 3.0) / (std::sqrt(2.0) * 2.0));
  EXPECT_NEAR(m.fa, 0.46291004988627571, 1e-15);
  EXPECT_DOUBLE_EQ(m.mu1, 2.0);
  EXPECT_DOUBLE_EQ(m.mu2, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.j4, 14.0);
  EXPECT_DOUBLE_EQ(m.normalized[0], 0.5);
  EXPECT_DOUBLE_EQ(m.normalized[1], 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.normalized[2], 1.0 / 6.0);
}

TEST(Measures, WhiteMatterLike)
{
  // l = (1.7, 0.3, 0.3) x 1e-3 mm^2/s. FA by the usual formula
  // sqrt(3/2) |l - mean| / |l| = sqrt(1.96 / 3.07) = 0.79902...
  const Measures m = dti::ComputeMeasures(Vector3(1.7e-3, 0.3e-3, 0.3e-3));
  EXPECT_NEAR(m.fa, std::sqrt(1.96 / 3.07), 1e-15);
  EXPECT_NEAR(m.fa, 0.799, 1e-3);
  EXPECT_NEAR(m.cl, 1.4 / 2.3, 1e-15);
  EXPECT_NEAR(m.cp, 0.0, 1e-15);
  EXPECT_NEAR(m.cs, 0.9 / 2.3, 1e-15);
  EXPECT_NEAR(m.ra, 1.4 / 2.3, 1e-15); // sqrt(3.92 / 9) / (sqrt2 * 2.3 / 3)
  EXPECT_NEAR(m.md, 2.3e-3 / 3, 1e-18);
  EXPECT_NEAR(m.normalized[0], 1.7 / 2.3, 1e-15);
  EXPECT_NEAR(m.normalized[1], 0.3 / 2.3, 1e-15);

  // The same through the eigen-analysis of a rotated tensor, both solvers.
  Eigen::Matrix3d r =
    Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const dti::Tensor d = r * Eigen::Vector3d(1.7e-3, 0.3e-3, 0.3e-3).asDiagonal() * r.transpose();
  for (dti::EigenSolver s : { dti::EigenSolver::Iterative, dti::EigenSolver::ClosedForm })
  {
    const Measures md = dti::ComputeMeasures(dti::ComputeEigenSystem(d, s).values);
    EXPECT_NEAR(md.fa, m.fa, 1e-14);
    EXPECT_NEAR(md.cl, m.cl, 1e-14);
  }
}

TEST(Measures, AgreeWithTable1Literally)
{
  std::mt19937_64 rng(71);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n = 0; n < 20000; ++n)
  {
    const double l1 = 0.1 + u(rng);
    const double l2 = l1 * u(rng);
    const double l3 = l2 * u(rng);
    const Measures m = dti::ComputeMeasures(Vector3(l1, l2, l3));
    const Reference r = Literal(l1, l2, l3);
    const double tol = 8 * kEps;
    ASSERT_NEAR(m.cl, static_cast<double>(r.cl), tol) << n;
    ASSERT_NEAR(m.cp, static_cast<double>(r.cp), tol) << n;
    ASSERT_NEAR(m.cs, static_cast<double>(r.cs), tol) << n;
    ASSERT_NEAR(m.fa, static_cast<double>(r.fa), tol) << n;
    ASSERT_NEAR(m.ra, static_cast<double>(r.ra), tol) << n;
    ASSERT_NEAR(m.mu1, static_cast<double>(r.mu1), tol * static_cast<double>(r.mu1)) << n;
    ASSERT_NEAR(m.mu2, static_cast<double>(r.mu2), 16 * kEps * static_cast<double>(r.j4)) << n;
    ASSERT_NEAR(m.j4, static_cast<double>(r.j4), tol * static_cast<double>(r.j4)) << n;
    for (int i = 0; i < 3; ++i)
    {
      ASSERT_NEAR(m.normalized[i], static_cast<double>(r.ln[i]), tol) << n;
    }
    ASSERT_DOUBLE_EQ(m.md, (l1 + l2 + l3) / 3);
    ExpectInvariants(m, std::to_string(n));
  }
}

// ---------------------------------------------------------------------------------------------
// Special inputs
TEST(Measures, ZeroIsTheIsotropicLimit)
{
  const Measures m = dti::ComputeMeasures(Vector3::Zero());
  ExpectIsotropicLimit(m, "zero");
  EXPECT_EQ(m.md, 0.0);
  EXPECT_EQ(m.mu1, 0.0);
  EXPECT_EQ(m.mu2, 0.0);
  EXPECT_EQ(m.j4, 0.0);
  EXPECT_FALSE(m.nonPositive);
  EXPECT_TRUE(m.valid);
  EXPECT_FALSE(dti::ComputeMeasures(Vector3(0.0, -0.0, -0.0)).nonPositive);
}

TEST(Measures, NegativeEigenvaluesAreClamped)
{
  // (1, 0.5, -0.2) is measured as (1, 0.5, 0): cl = 0.5 / 1.5, cp = 1 / 1.5, cs = 0.
  const Measures m = dti::ComputeMeasures(Vector3(1, 0.5, -0.2));
  EXPECT_TRUE(m.nonPositive);
  EXPECT_TRUE(m.valid);
  EXPECT_DOUBLE_EQ(m.cl, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.cp, 2.0 / 3.0);
  EXPECT_EQ(m.cs, 0.0);
  const Measures clamped = dti::ComputeMeasures(Vector3(1, 0.5, 0));
  EXPECT_EQ(m.fa, clamped.fa);
  EXPECT_EQ(m.ra, clamped.ra);
  EXPECT_EQ(m.normalized, clamped.normalized);
  EXPECT_EQ(m.mu1, clamped.mu1);
  EXPECT_DOUBLE_EQ(m.md, 1.3 / 3.0); // signed mean of the data
  EXPECT_FALSE(clamped.nonPositive);
  ExpectInvariants(m, "(1, 0.5, -0.2)");

  // Strongly indefinite: (1, -5, -7) -> (1, 0, 0): the linear case.
  const Measures s = dti::ComputeMeasures(Vector3(1, -5, -7));
  EXPECT_TRUE(s.nonPositive);
  EXPECT_DOUBLE_EQ(s.cl, 1.0);
  EXPECT_DOUBLE_EQ(s.fa, 1.0);
  EXPECT_DOUBLE_EQ(s.ra, 1.0);
  EXPECT_DOUBLE_EQ(s.md, -11.0 / 3.0);
  ExpectInvariants(s, "(1, -5, -7)");
}

TEST(Measures, NegativeDefiniteIsTheIsotropicLimit)
{
  for (const Vector3& l : { Vector3(-1, -2, -3), Vector3(0, -1, -1), Vector3(-1e-300, -1, -1e300) })
  {
    const Measures m = dti::ComputeMeasures(l);
    ExpectIsotropicLimit(m, "negative definite");
    EXPECT_TRUE(m.nonPositive);
    EXPECT_TRUE(m.valid);
    EXPECT_EQ(m.mu1, 0.0);
    EXPECT_LE(m.md, 0.0);
    EXPECT_TRUE(std::isfinite(m.md));
  }
  EXPECT_DOUBLE_EQ(dti::ComputeMeasures(Vector3(-1, -2, -3)).md, -2.0);
}

TEST(Measures, NonFiniteEigenvalues)
{
  const double bad[] = { std::numeric_limits<double>::quiet_NaN(),
    std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity() };
  for (double b : bad)
  {
    for (int i = 0; i < 3; ++i)
    {
      Vector3 l(1.7e-3, 0.3e-3, 0.2e-3);
      l[i] = b;
      const Measures m = dti::ComputeMeasures(l);
      const std::string where = "l[" + std::to_string(i) + "] = " + std::to_string(b);
      EXPECT_FALSE(m.valid) << where;
      ExpectIsotropicLimit(m, where);
      EXPECT_EQ(m.md, 0.0) << where;
      EXPECT_EQ(m.mu1, 0.0) << where;
      EXPECT_EQ(m.mu2, 0.0) << where;
      EXPECT_EQ(m.j4, 0.0) << where;
      EXPECT_FALSE(m.nonPositive) << where;
    }
  }
}

TEST(Measures, UnsortedInputIsSorted)
{
  const Measures sorted = dti::ComputeMeasures(Vector3(3, 2, 1));
  for (const Vector3& l : { Vector3(1, 2, 3), Vector3(2, 3, 1), Vector3(1, 3, 2) })
  {
    const Measures m = dti::ComputeMeasures(l);
    EXPECT_EQ(m.cl, sorted.cl);
    EXPECT_EQ(m.cp, sorted.cp);
    EXPECT_EQ(m.fa, sorted.fa);
    EXPECT_EQ(m.normalized, sorted.normalized);
  }
}

// ---------------------------------------------------------------------------------------------
// Scale invariance and random inputs of every kind
TEST(Measures, ScaleInvariance)
{
  std::mt19937_64 rng(73);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n = 0; n < 2000; ++n)
  {
    const double l2 = u(rng);
    const Vector3 base(1.0, l2, l2 * u(rng));
    const Measures m0 = dti::ComputeMeasures(base);
    for (double s : { 1e-300, 1e-200, 1e-30, 1e-3, 1e30, 1e200, 1e300 })
    {
      const Measures m = dti::ComputeMeasures(base * s);
      const std::string where = std::to_string(std::log10(s));
      EXPECT_NEAR(m.cl, m0.cl, 4 * kEps) << where;
      EXPECT_NEAR(m.cp, m0.cp, 4 * kEps) << where;
      EXPECT_NEAR(m.cs, m0.cs, 4 * kEps) << where;
      EXPECT_NEAR(m.fa, m0.fa, 4 * kEps) << where;
      EXPECT_NEAR(m.ra, m0.ra, 4 * kEps) << where;
      EXPECT_NEAR(m.normalized[1], m0.normalized[1], 4 * kEps) << where;
      EXPECT_NEAR(m.md / s, m0.md, 4 * kEps) << where;
      EXPECT_NEAR(m.mu1 / s, m0.mu1, 4 * kEps) << where;
      ExpectInvariants(m, where);
    }
    // Powers of two: bit-identical dimensionless measures.
    for (int k : { -900, -100, 100, 900 })
    {
      const Measures m = dti::ComputeMeasures(base * std::ldexp(1.0, k));
      EXPECT_EQ(m.fa, m0.fa);
      EXPECT_EQ(m.cl, m0.cl);
      EXPECT_EQ(m.cp, m0.cp);
      EXPECT_EQ(m.cs, m0.cs);
      EXPECT_EQ(m.ra, m0.ra);
      EXPECT_EQ(m.normalized, m0.normalized);
    }
  }
}

TEST(Measures, HugeEigenvaluesNeverGiveNaN)
{
  // mu2 and J4 are squares in the tensor's units: beyond ~1e154 they overflow to Inf (documented),
  // but never to NaN, and the dimensionless measures stay exact.
  const Measures iso = dti::ComputeMeasures(Vector3(1e200, 1e200, 1e200));
  EXPECT_EQ(iso.mu2, 0.0);
  EXPECT_TRUE(std::isinf(iso.j4));
  EXPECT_EQ(iso.fa, 0.0);
  EXPECT_EQ(iso.cs, 1.0);
  const Measures lin = dti::ComputeMeasures(Vector3(DBL_MAX, 0, 0));
  EXPECT_DOUBLE_EQ(lin.fa, 1.0);
  EXPECT_DOUBLE_EQ(lin.cl, 1.0);
  EXPECT_TRUE(std::isfinite(lin.md));
  EXPECT_DOUBLE_EQ(lin.mu1, DBL_MAX / 3);
  ExpectInvariants(lin, "DBL_MAX");
  const Measures all = dti::ComputeMeasures(Vector3(DBL_MAX, DBL_MAX, DBL_MAX));
  EXPECT_TRUE(std::isfinite(all.md));
  EXPECT_DOUBLE_EQ(all.md, DBL_MAX);
  EXPECT_EQ(all.cs, 1.0);
  ExpectInvariants(all, "3 x DBL_MAX");
}

TEST(Measures, RandomInputsOfEveryKind)
{
  std::mt19937_64 rng(79);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> ex(-300, 300), kind(0, 5);
  for (int n = 0; n < 100000; ++n)
  {
    Vector3 l;
    const double s = std::pow(10.0, ex(rng));
    for (int i = 0; i < 3; ++i)
    {
      switch (kind(rng))
      {
        case 0:
          l[i] = 0.0;
          break;
        case 1:
          l[i] = s; // repeated values
          break;
        default:
          l[i] = u(rng) * s;
      }
    }
    std::sort(l.data(), l.data() + 3, [](double a, double b) { return a > b; });
    const Measures m = dti::ComputeMeasures(l);
    const std::string where = std::to_string(l[0]) + " " + std::to_string(l[1]) + " " +
      std::to_string(l[2]);
    ASSERT_TRUE(m.valid) << where;
    EXPECT_EQ(m.nonPositive, l[2] < 0) << where;
    ExpectInvariants(m, where);
    if (HasFailure())
    {
      return;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// EigenvaluesFromShape
TEST(EigenvaluesFromShape, HandComputed)
{
  EXPECT_EQ(dti::EigenvaluesFromShape(1, 0, 0, 3), Vector3(3, 0, 0));
  EXPECT_EQ(dti::EigenvaluesFromShape(0, 1, 0, 2), Vector3(1, 1, 0));
  EXPECT_EQ(dti::EigenvaluesFromShape(0, 0, 1, 3), Vector3(1, 1, 1));
  // cl = cp = cs = 1/3, trace 3: l3 = 1/3, l2 = 1/3 + 1/2, l1 = l2 + 1.
  const Vector3 l = dti::EigenvaluesFromShape(1.0 / 3, 1.0 / 3, 1.0 / 3, 3);
  EXPECT_DOUBLE_EQ(l[2], 1.0 / 3);
  EXPECT_DOUBLE_EQ(l[1], 1.0 / 3 + 0.5);
  EXPECT_DOUBLE_EQ(l[0], 1.0 / 3 + 1.5);
}

TEST(EigenvaluesFromShape, InvertsComputeMeasures)
{
  std::mt19937_64 rng(83);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n = 0; n < 20000; ++n)
  {
    // Uniform on the (cl, cp, cs) simplex.
    double a = u(rng), b = u(rng);
    if (a + b > 1)
    {
      a = 1 - a;
      b = 1 - b;
    }
    const double cl = a, cp = b, cs = 1 - a - b;
    const double trace = 2.1e-3 * (0.5 + u(rng));
    const Vector3 l = dti::EigenvaluesFromShape(cl, cp, cs, trace);
    EXPECT_GE(l[0], l[1]);
    EXPECT_GE(l[1], l[2]);
    EXPECT_NEAR(l.sum(), trace, 4 * kEps * trace);
    const Measures m = dti::ComputeMeasures(l);
    EXPECT_NEAR(m.cl, cl, 8 * kEps) << n;
    EXPECT_NEAR(m.cp, cp, 8 * kEps) << n;
    EXPECT_NEAR(m.cs, cs, 8 * kEps) << n;
    EXPECT_NEAR(3 * m.md, trace, 4 * kEps * trace) << n;

    // And the other way round: measures of random eigenvalues give them back.
    const double r1 = 1.0 + u(rng);
    const double r2 = r1 * u(rng);
    const Vector3 lr(r1, r2, r2 * u(rng));
    const Measures mr = dti::ComputeMeasures(lr);
    const Vector3 back = dti::EigenvaluesFromShape(mr.cl, mr.cp, mr.cs, 3 * mr.mu1);
    EXPECT_LT((back - lr).cwiseAbs().maxCoeff(), 8 * kEps * lr[0]) << n;
    if (HasFailure())
    {
      return;
    }
  }
}
