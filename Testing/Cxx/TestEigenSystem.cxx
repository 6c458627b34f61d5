// TestEigenSystem.cxx: the contract of DTIEigenSystem.h, for both solvers.
//
// Ground truth is the construction D = R diag(l) R^T (R a random rotation from a fixed-seed
// std::mt19937_64), evaluated in long double and rounded once to double. The bounds below are
// stated in units of eps = 2.2e-16 and of the relative eigenvalue gap g: a backward-stable
// solver gives eigenvector angle errors of about eps / g (the rounding of D alone moves the
// exact eigenvectors that much); the measured constants are in docs/eigen-solver-accuracy.md and
// the bounds leave a margin of a few times those.
#include "DTIEigenSystem.h"
#include "DTIMeasures.h"
#include "RandomRotation.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>

namespace
{
using dti::EigenSolver;
using dti::EigenStatus;
using dti::EigenSystem;
using dti::Tensor;
using dti::Vector3;
using LD = long double;
using Matrix3L = Eigen::Matrix<LD, 3, 3>;
constexpr double kEps = DBL_EPSILON;
constexpr double kPi = 3.14159265358979323846;

const char* Name(EigenSolver s)
{
  return s == EigenSolver::Iterative ? "Iterative" : "ClosedForm";
}

using dtitest::RandomRotation;

// D = R diag(l) R^T in long double, rounded to double (exactly symmetric).
Tensor Build(const Matrix3L& r, const Eigen::Matrix<LD, 3, 1>& l)
{
  const Matrix3L d = r * l.asDiagonal() * r.transpose();
  Tensor out;
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      out(i, j) = static_cast<double>(i <= j ? d(i, j) : d(j, i));
    }
  }
  return out;
}

Tensor Build(const Matrix3L& r, double l1, double l2, double l3)
{
  return Build(r, Eigen::Matrix<LD, 3, 1>(l1, l2, l3));
}

// Sign-insensitive angle between two directions.
double Angle(const Vector3& a, const Vector3& b)
{
  return std::atan2(a.cross(b).norm(), std::abs(a.dot(b)));
}

Vector3 Col(const Matrix3L& r, int i)
{
  return r.col(i).cast<double>();
}

// The sign convention applied to v: largest |component| (first on ties) positive.
Vector3 Conventional(Vector3 v)
{
  int k = 0;
  for (int i = 1; i < 3; ++i)
  {
    if (std::abs(v[i]) > std::abs(v[k]))
    {
      k = i;
    }
  }
  return v[k] < 0 ? Vector3(-v) : v;
}

// max_i |D e_i - l_i e_i| / max |l_i|
double Residual(const Tensor& d, const EigenSystem& es)
{
  const double scale = std::max(std::abs(es.values[0]), std::abs(es.values[2]));
  double r = 0;
  for (int i = 0; i < 3; ++i)
  {
    const Vector3 e = es.vectors.col(i);
    r = std::max(r, (d * e - es.values[i] * e).norm());
  }
  return r / scale;
}

// Orthonormal, right-handed, e3 = e1 x e2 exactly, the documented signs, sorted values. The
// callers use tol = 24 eps: BenchEigenSolvers measured |V^T V - I| up to 17.6 eps (Iterative; its
// e3 is the cross product of e1 and e2, each off unit length by a few eps) over 1e6 tensors.
void ExpectFrameContract(const EigenSystem& es, double tol, const std::string& where)
{
  const Eigen::Matrix3d& v = es.vectors;
  EXPECT_LE((v.transpose() * v - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), tol)
    << where;
  EXPECT_NEAR(v.determinant(), 1.0, tol) << where;
  const Vector3 cross = es.e1().cross(es.e2());
  for (int i = 0; i < 3; ++i)
  {
    EXPECT_EQ(es.e3()[i], cross[i]) << where << ": e3 must be e1 x e2";
  }
  for (int c = 0; c < 2; ++c)
  {
    const Vector3 e = v.col(c);
    EXPECT_EQ(Conventional(e), e) << where << ": sign convention of e" << c + 1;
  }
  EXPECT_GE(es.values[0], es.values[1]) << where;
  EXPECT_GE(es.values[1], es.values[2]) << where;
  EXPECT_TRUE(es.values.allFinite() && es.vectors.allFinite()) << where;
}

class EigenBothSolvers : public ::testing::TestWithParam<EigenSolver>
{
};

INSTANTIATE_TEST_SUITE_P(Solvers, EigenBothSolvers,
  ::testing::Values(EigenSolver::Iterative, EigenSolver::ClosedForm),
  [](const ::testing::TestParamInfo<EigenSolver>& info) { return std::string(Name(info.param)); });
} // namespace

// ---------------------------------------------------------------------------------------------
// Random rotations of known, well-separated eigensystems.
TEST_P(EigenBothSolvers, RandomRotationsOfKnownEigensystems)
{
  const EigenSolver solver = GetParam();
  std::mt19937_64 rng(0x5eed);
  std::uniform_real_distribution<double> u1(0.5e-3, 3e-3), ratio(0.05, 0.9);
  // Measured maxima over these samples (printed below): angle * g / eps 2.6 (Iterative) and
  // 15 (ClosedForm: its vector error grows as ~eps / g^2, and g goes down to 0.005 here);
  // eigenvalue error 7.9 and 20 eps (of l1); residual 8.3 and 24 eps. Bounds: 2-3x those.
  const double normalizedBound = solver == EigenSolver::Iterative ? 8.0 : 40.0;
  const double valueBound = solver == EigenSolver::Iterative ? 16 * kEps : 48 * kEps;
  const double residualBound = solver == EigenSolver::Iterative ? 16 * kEps : 64 * kEps;
  double worstNormalized = 0, worstValue = 0, worstResidual = 0;
  for (int n = 0; n < 20000; ++n)
  {
    const Matrix3L r = RandomRotation(rng);
    const double l1 = u1(rng);
    const double l2 = l1 * ratio(rng);
    const double l3 = l2 * ratio(rng);
    const double lt[3] = { l1, l2, l3 };
    const Tensor d = Build(r, l1, l2, l3);
    const EigenSystem es = dti::ComputeEigenSystem(d, solver);
    ASSERT_EQ(es.status, EigenStatus::Ok);
    EXPECT_TRUE(es.e1Defined);
    EXPECT_TRUE(es.e3Defined);
    const double g12 = (l1 - l2) / l1, g23 = (l2 - l3) / l1;
    const double gap[3] = { g12, std::min(g12, g23), g23 };
    for (int i = 0; i < 3; ++i)
    {
      const Vector3 truth = Col(r, i);
      const double angle = Angle(es.vectors.col(i), truth);
      worstNormalized = std::max(worstNormalized, angle * gap[i] / kEps);
      worstValue = std::max(worstValue, std::abs(es.values[i] - lt[i]) / l1);
      // Deterministic signs: the computed vector has the conventional sign of the truth.
      if (i < 2)
      {
        EXPECT_GT(es.vectors.col(i).dot(Conventional(truth)), 0.99);
      }
      if (angle * gap[i] / kEps > normalizedBound)
      {
        ADD_FAILURE() << "e" << i + 1 << " angle " << angle << " gap " << gap[i];
      }
    }
    if (n < 2000)
    {
      ExpectFrameContract(es, 24 * kEps, "sample " + std::to_string(n));
    }
    worstResidual = std::max(worstResidual, Residual(d, es));
    if (HasFailure())
    {
      FAIL() << "sample " << n << " with l = " << l1 << " " << l2 << " " << l3;
    }
  }
  EXPECT_LE(worstNormalized, normalizedBound) << Name(solver);
  EXPECT_LE(worstValue, valueBound) << Name(solver);
  EXPECT_LE(worstResidual, residualBound) << Name(solver);
  std::printf("[ measured ] %s: max angle*gap/eps %.2f, max value error %.2f eps, max residual "
              "%.2f eps\n",
    Name(solver), worstNormalized, worstValue / kEps, worstResidual / kEps);
}

TEST(EigenSystem, SolversAgreeOnWellSeparatedTensors)
{
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0.1, 1.0);
  for (int n = 0; n < 5000; ++n)
  {
    const double l3 = u(rng);
    const Tensor d = Build(RandomRotation(rng), l3 + 0.5 + u(rng), l3 + 0.25, l3);
    const EigenSystem a = dti::ComputeEigenSystem(d, EigenSolver::Iterative);
    const EigenSystem b = dti::ComputeEigenSystem(d, EigenSolver::ClosedForm);
    for (int i = 0; i < 3; ++i)
    {
      // Same signs (dot > 0), same directions to ~eps / gap.
      EXPECT_GT(a.vectors.col(i).dot(b.vectors.col(i)), 1.0 - 1e-12) << n << " e" << i + 1;
      EXPECT_NEAR(a.values[i], b.values[i], 1e-14 * a.values[0]);
    }
  }
}

TEST(EigenSystem, DefaultSolverIsTheDefaultArgument)
{
  const EigenSolver def = dti::DefaultEigenSolver();
  EXPECT_TRUE(def == EigenSolver::Iterative || def == EigenSolver::ClosedForm);
  std::mt19937_64 rng(5);
  for (int n = 0; n < 100; ++n)
  {
    const Tensor d = Build(RandomRotation(rng), 1.7e-3, 0.5e-3, 0.3e-3);
    const EigenSystem a = dti::ComputeEigenSystem(d);
    const EigenSystem b = dti::ComputeEigenSystem(d, def);
    EXPECT_EQ(a.values, b.values);
    EXPECT_EQ(a.vectors, b.vectors);
  }
}

TEST_P(EigenBothSolvers, AxisAlignedTensorsAndSignConvention)
{
  const EigenSolver solver = GetParam();
  {
    const EigenSystem es =
      dti::ComputeEigenSystem(Eigen::Vector3d(3, 2, 1).asDiagonal().toDenseMatrix(), solver);
    EXPECT_TRUE(es.values.isApprox(Vector3(3, 2, 1), 1e-15));
    EXPECT_TRUE(es.vectors.isApprox(Eigen::Matrix3d::Identity(), 1e-15)) << es.vectors;
  }
  {
    // diag(1, 2, 3): e1 = +z, e2 = +y, so e3 = z x y = -x.
    const EigenSystem es =
      dti::ComputeEigenSystem(Eigen::Vector3d(1, 2, 3).asDiagonal().toDenseMatrix(), solver);
    EXPECT_TRUE(es.values.isApprox(Vector3(3, 2, 1), 1e-15));
    EXPECT_LT((es.e1() - Vector3(0, 0, 1)).norm(), 1e-15) << es.vectors;
    EXPECT_LT((es.e2() - Vector3(0, 1, 0)).norm(), 1e-15) << es.vectors;
    EXPECT_LT((es.e3() - Vector3(-1, 0, 0)).norm(), 1e-15) << es.vectors;
  }
  {
    // e1 = +-(0.6, 0.8, 0), e2 = +-(0.8, -0.6, 0): the largest components (0.8) are positive,
    // and e3 = e1 x e2 = (0, 0, -1).
    Matrix3L r;
    r << 0.6L, 0.8L, 0, //
      0.8L, -0.6L, 0,   //
      0, 0, -1;         // orthogonal (det +1) with columns +-e1, +-e2, +-e3
    const Tensor d = Build(r, 5, 2, 1);
    const EigenSystem es = dti::ComputeEigenSystem(d, solver);
    EXPECT_LT((es.e1() - Vector3(0.6, 0.8, 0)).norm(), 1e-15) << es.vectors;
    EXPECT_LT((es.e2() - Vector3(0.8, -0.6, 0)).norm(), 1e-15) << es.vectors;
    EXPECT_LT((es.e3() - Vector3(0, 0, -1)).norm(), 1e-15) << es.vectors;
  }
}

// ---------------------------------------------------------------------------------------------
// Special inputs
TEST_P(EigenBothSolvers, ZeroTensor)
{
  Tensor negativeZeros = Tensor::Zero();
  negativeZeros(0, 0) = -0.0;
  negativeZeros(1, 2) = negativeZeros(2, 1) = -0.0;
  for (const Tensor& d : { Tensor(Tensor::Zero()), negativeZeros })
  {
    const EigenSystem es = dti::ComputeEigenSystem(d, GetParam());
    EXPECT_EQ(es.status, EigenStatus::Zero);
    EXPECT_TRUE(es.Valid());
    EXPECT_EQ(es.values, Vector3::Zero());
    EXPECT_EQ(es.vectors, Eigen::Matrix3d::Identity());
    EXPECT_FALSE(es.e1Defined);
    EXPECT_FALSE(es.e3Defined);
    const dti::Measures m = dti::ComputeMeasures(es.values);
    EXPECT_EQ(m.fa, 0.0);
    EXPECT_EQ(m.cs, 1.0);
  }
}

TEST_P(EigenBothSolvers, IsotropicTensors)
{
  for (double c : { 1.0, 0.1, 0.7e-3, 3.0, 1e-300, 1e300, -2.0 })
  {
    const Tensor d = Tensor::Identity() * c;
    const EigenSystem es = dti::ComputeEigenSystem(d, GetParam());
    const std::string where = "c = " + std::to_string(c);
    EXPECT_EQ(es.status, EigenStatus::Ok) << where;
    EXPECT_FALSE(es.e1Defined) << where;
    EXPECT_FALSE(es.e3Defined) << where;
    for (int i = 0; i < 3; ++i)
    {
      EXPECT_NEAR(es.values[i] / c, 1.0, 2 * kEps) << where;
    }
    ExpectFrameContract(es, 24 * kEps, where);
    EXPECT_LE(Residual(d, es), 4 * kEps) << where;
    const dti::Measures m = dti::ComputeMeasures(es.values);
    EXPECT_TRUE(m.valid);
    EXPECT_LE(m.fa, 1e-15) << where;
    EXPECT_LE(m.ra, 1e-15) << where;
    EXPECT_LE(m.cl + m.cp, 1e-15) << where;
    EXPECT_NEAR(m.cs, 1.0, 1e-15) << where;
    EXPECT_EQ(m.nonPositive, c < 0) << where;
  }
}

TEST_P(EigenBothSolvers, NearlyIsotropicTensors)
{
  // c I plus a deviatoric part 1e-13 c: all gaps far below kDegenerateGap.
  std::mt19937_64 rng(3);
  for (int n = 0; n < 500; ++n)
  {
    const LD c = 0.7e-3L;
    const Tensor d = Build(RandomRotation(rng), Eigen::Matrix<LD, 3, 1>(c * (1 + 2e-13L),
                                                  c * (1 + 1e-13L), c));
    const EigenSystem es = dti::ComputeEigenSystem(d, GetParam());
    EXPECT_EQ(es.status, EigenStatus::Ok);
    EXPECT_FALSE(es.e1Defined);
    EXPECT_FALSE(es.e3Defined);
    ExpectFrameContract(es, 24 * kEps, "nearly isotropic");
    EXPECT_LE(Residual(d, es), 8 * kEps);
    EXPECT_LE(dti::ComputeMeasures(es.values).fa, 1e-12);
  }
}

TEST_P(EigenBothSolvers, RepeatedEigenvalues)
{
  const EigenSolver solver = GetParam();
  struct Case
  {
    double l1, l2, l3;
    bool e1Defined, e3Defined;
  };
  // Oblate (l1 = l2), prolate (l2 = l3), the paper's cp = 1 and cl = 1 tensors.
  const Case cases[] = { { 2, 2, 1, false, true }, { 2, 1, 1, true, false },
    { 1.7e-3, 1.7e-3, 0.3e-3, false, true }, { 1.7e-3, 0.3e-3, 0.3e-3, true, false },
    { 1, 1, 0, false, true }, { 1, 0, 0, true, false }, { 1, -1, -1, true, false },
    { -1, -1, -3, false, true } };
  std::mt19937_64 rng(17);
  for (const Case& c : cases)
  {
    for (int n = 0; n < 500; ++n)
    {
      const Matrix3L r = RandomRotation(rng);
      const Tensor d = Build(r, c.l1, c.l2, c.l3);
      const EigenSystem es = dti::ComputeEigenSystem(d, solver);
      const std::string where = std::string(Name(solver)) + " l = " + std::to_string(c.l1) +
        " " + std::to_string(c.l2) + " " + std::to_string(c.l3);
      ASSERT_EQ(es.status, EigenStatus::Ok) << where;
      EXPECT_EQ(es.e1Defined, c.e1Defined) << where;
      EXPECT_EQ(es.e3Defined, c.e3Defined) << where;
      ExpectFrameContract(es, 24 * kEps, where);
      // Any basis of the degenerate eigenspace is valid, but it must be one: residual at
      // rounding level for all three vectors.
      EXPECT_LE(Residual(d, es), 8 * kEps) << where;
      const double scale = std::max(std::abs(c.l1), std::abs(c.l3));
      EXPECT_NEAR(es.values[0], c.l1, 8 * kEps * scale) << where;
      EXPECT_NEAR(es.values[1], c.l2, 8 * kEps * scale) << where;
      EXPECT_NEAR(es.values[2], c.l3, 8 * kEps * scale) << where;
      // The defined vector is accurate (its relative gap is >= 0.5 here).
      const int defined = c.e1Defined ? 0 : 2;
      EXPECT_LE(Angle(es.vectors.col(defined), Col(r, defined)), 8 * kEps) << where;
      if (HasFailure())
      {
        return;
      }
    }
  }
}

// Relative gaps from 1e-6 down to 1e-15 between two eigenvalues, the third well separated.
// What we get (both solvers; ClosedForm hands all of these to the Iterative solver because
// g < kClosedFormGuardGap, so the results are bit-identical):
//  - flags: the pair's flag is true for g >= 1e-9, false for g <= 1e-11; at g = 1e-10 (the
//    threshold itself) the computed gap falls on either side;
//  - residuals, orthonormality: at rounding level for every g;
//  - the well-separated vector: angle error at rounding level (< 8 eps) for every g;
//  - the pair's vectors: angle error < 8 eps / g (measured up to 3.7 eps / g over 20000
//    samples in BenchEigenSolvers), i.e. ~1e-9 rad at g = 1e-6 and a few 1e-6 rad at g = 1e-10;
//    below that they are an arbitrary basis of the (numerically) degenerate plane, which is what
//    the flag says.
TEST_P(EigenBothSolvers, NearDegenerateGaps)
{
  const EigenSolver solver = GetParam();
  const double gaps[] = { 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13, 1e-14, 1e-15 };
  for (int family = 0; family < 2; ++family)
  {
    const bool prolate = family == 0; // pair e2/e3 (prolate) or e1/e2 (oblate)
    for (double g : gaps)
    {
      std::mt19937_64 rng(1000 + static_cast<int>(-std::log10(g)));
      int pairDefined = 0;
      const int samples = 300;
      for (int n = 0; n < samples; ++n)
      {
        const Matrix3L r = RandomRotation(rng);
        const Eigen::Matrix<LD, 3, 1> l = prolate
          ? Eigen::Matrix<LD, 3, 1>(1.0L, 0.2L + g, 0.2L)
          : Eigen::Matrix<LD, 3, 1>(1.0L, 1.0L - g, 0.2L);
        const Tensor d = Build(r, l * 1e-3L);
        const EigenSystem es = dti::ComputeEigenSystem(d, solver);
        const std::string where = std::string(prolate ? "prolate" : "oblate") +
          " g = " + std::to_string(g) + " sample " + std::to_string(n);
        ASSERT_EQ(es.status, EigenStatus::Ok);
        ExpectFrameContract(es, 24 * kEps, where);
        EXPECT_LE(Residual(d, es), 8 * kEps) << where;
        const int sep = prolate ? 0 : 2;
        const int p0 = prolate ? 1 : 0, p1 = prolate ? 2 : 1;
        EXPECT_TRUE(prolate ? es.e1Defined : es.e3Defined) << where;
        const bool pairFlag = prolate ? es.e3Defined : es.e1Defined;
        pairDefined += pairFlag;
        if (g >= 1e-9)
        {
          EXPECT_TRUE(pairFlag) << where;
        }
        if (g <= 1e-11)
        {
          EXPECT_FALSE(pairFlag) << where;
        }
        EXPECT_LE(Angle(es.vectors.col(sep), Col(r, sep)), 8 * kEps) << where;
        if (g >= 1e-10)
        {
          EXPECT_LE(Angle(es.vectors.col(p0), Col(r, p0)), 8 * kEps / g) << where;
          EXPECT_LE(Angle(es.vectors.col(p1), Col(r, p1)), 8 * kEps / g) << where;
        }
        if (solver == EigenSolver::ClosedForm)
        {
          const EigenSystem it = dti::ComputeEigenSystem(d, EigenSolver::Iterative);
          EXPECT_EQ(es.vectors, it.vectors) << where << ": guard did not hand over";
          EXPECT_EQ(es.values, it.values) << where;
        }
        if (HasFailure())
        {
          return;
        }
      }
      if (g == 1e-10)
      {
        // On the threshold: document that both outcomes occur (about half each).
        EXPECT_GT(pairDefined, samples / 10) << (prolate ? "prolate" : "oblate");
        EXPECT_LT(pairDefined, samples - samples / 10) << (prolate ? "prolate" : "oblate");
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Scale invariance
TEST_P(EigenBothSolvers, ScaleExtremes)
{
  const EigenSolver solver = GetParam();
  std::mt19937_64 rng(31);
  const double scales[] = { 1e-300, 1e-200, 1e-100, 1e-30, 1e-3, 1e3, 1e30, 1e100, 1e200,
    1e300 };
  for (int n = 0; n < 200; ++n)
  {
    const Tensor d0 = Build(RandomRotation(rng), 1.7, 0.5, 0.3);
    const EigenSystem e0 = dti::ComputeEigenSystem(d0, solver);
    const dti::Measures m0 = dti::ComputeMeasures(e0.values);
    for (double s : scales)
    {
      const Tensor d = d0 * s; // each entry rounded: a relative perturbation of ~eps
      const EigenSystem es = dti::ComputeEigenSystem(d, solver);
      const std::string where = "s = " + std::to_string(std::log10(s));
      ASSERT_EQ(es.status, EigenStatus::Ok) << where;
      EXPECT_EQ(es.e1Defined, e0.e1Defined);
      EXPECT_EQ(es.e3Defined, e0.e3Defined);
      for (int i = 0; i < 3; ++i)
      {
        // Same direction and sign: the conditioning (gaps >= 0.2 relative) bounds the change.
        EXPECT_GT(es.vectors.col(i).dot(e0.vectors.col(i)), 0.0) << where;
        EXPECT_LE(Angle(es.vectors.col(i), e0.vectors.col(i)), 64 * kEps) << where;
        EXPECT_NEAR(es.values[i] / s, e0.values[i], 16 * kEps * e0.values[0]) << where;
      }
      const dti::Measures m = dti::ComputeMeasures(es.values);
      EXPECT_NEAR(m.fa, m0.fa, 32 * kEps) << where;
      EXPECT_NEAR(m.ra, m0.ra, 32 * kEps) << where;
      EXPECT_NEAR(m.cl, m0.cl, 32 * kEps) << where;
      EXPECT_NEAR(m.cp, m0.cp, 32 * kEps) << where;
      EXPECT_NEAR(m.cs, m0.cs, 32 * kEps) << where;
      EXPECT_NEAR(m.md / s, m0.md, 16 * kEps * m0.md) << where;
      ExpectFrameContract(es, 24 * kEps, where);
    }
  }
}

TEST_P(EigenBothSolvers, PowerOfTwoScalingIsBitExact)
{
  std::mt19937_64 rng(37);
  for (int n = 0; n < 200; ++n)
  {
    const Tensor d0 = Build(RandomRotation(rng), 1.7e-3, 0.5e-3, 0.3e-3);
    const EigenSystem e0 = dti::ComputeEigenSystem(d0, GetParam());
    for (int k : { -1000, -500, -60, -1, 1, 60, 500, 1000 })
    {
      const Tensor d = d0 * std::ldexp(1.0, k);
      const EigenSystem es = dti::ComputeEigenSystem(d, GetParam());
      EXPECT_EQ(es.vectors, e0.vectors) << "k = " << k;
      for (int i = 0; i < 3; ++i)
      {
        EXPECT_EQ(es.values[i], std::ldexp(e0.values[i], k)) << "k = " << k;
      }
      EXPECT_EQ(es.e1Defined, e0.e1Defined);
      EXPECT_EQ(es.e3Defined, e0.e3Defined);
    }
  }
}

TEST_P(EigenBothSolvers, HugeAndSubnormalEntries)
{
  const EigenSolver solver = GetParam();
  {
    // Eigenvalue 3e308 does not fit a double: it saturates at DBL_MAX, nothing overflows.
    const EigenSystem es = dti::ComputeEigenSystem(Tensor::Constant(1e308), solver);
    EXPECT_EQ(es.status, EigenStatus::Ok);
    EXPECT_EQ(es.values[0], DBL_MAX);
    EXPECT_LE(std::abs(es.values[1]), 1e293);
    EXPECT_LE(std::abs(es.values[2]), 1e293);
    EXPECT_LT(Angle(es.e1(), Vector3(1, 1, 1).normalized()), 8 * kEps);
    ExpectFrameContract(es, 24 * kEps, "1e308 ones");
  }
  {
    const Tensor d = Eigen::Vector3d(DBL_MAX, -DBL_MAX, 0.5 * DBL_MAX).asDiagonal();
    const EigenSystem es = dti::ComputeEigenSystem(d, solver);
    EXPECT_EQ(es.status, EigenStatus::Ok);
    EXPECT_NEAR(es.values[0], DBL_MAX, 4 * kEps * DBL_MAX);
    EXPECT_NEAR(es.values[1], 0.5 * DBL_MAX, 4 * kEps * DBL_MAX);
    EXPECT_NEAR(es.values[2], -DBL_MAX, 4 * kEps * DBL_MAX);
    ExpectFrameContract(es, 24 * kEps, "DBL_MAX diagonal");
  }
  {
    // Subnormal entries carry fewer digits (~1e-310 has ~13): directions to ~1e-12.
    std::mt19937_64 rng(41);
    const Tensor d0 = Build(RandomRotation(rng), 1.7, 0.5, 0.3);
    const EigenSystem e0 = dti::ComputeEigenSystem(d0, solver);
    const EigenSystem es = dti::ComputeEigenSystem(d0 * 1e-310, solver);
    EXPECT_EQ(es.status, EigenStatus::Ok);
    for (int i = 0; i < 3; ++i)
    {
      EXPECT_LT(Angle(es.vectors.col(i), e0.vectors.col(i)), 1e-11);
      EXPECT_NEAR(es.values[i] / 1e-310, e0.values[i], 1e-11);
    }
    ExpectFrameContract(es, 24 * kEps, "subnormal");
  }
  {
    const double tiny = std::numeric_limits<double>::denorm_min();
    const EigenSystem es =
      dti::ComputeEigenSystem(Eigen::Vector3d(0, tiny, 0).asDiagonal().toDenseMatrix(), solver);
    EXPECT_EQ(es.status, EigenStatus::Ok);
    EXPECT_EQ(es.values, Vector3(tiny, 0, 0));
    EXPECT_LT((es.e1() - Vector3(0, 1, 0)).norm(), 1e-15);
    EXPECT_TRUE(es.e1Defined);
    EXPECT_FALSE(es.e3Defined);
  }
}

// ---------------------------------------------------------------------------------------------
// Non-positive-definite and non-finite input
TEST_P(EigenBothSolvers, NonPositiveDefiniteTensors)
{
  const EigenSolver solver = GetParam();
  std::mt19937_64 rng(43);
  const double cases[][3] = { { 1, -0.5, -2 }, { 2e-3, 1e-3, -0.3e-3 }, { -1, -2, -3 },
    { 0, -1e-3, -2e-3 }, { 1, 0, -1 } };
  for (const auto& c : cases)
  {
    for (int n = 0; n < 200; ++n)
    {
      const Matrix3L r = RandomRotation(rng);
      const Tensor d = Build(r, c[0], c[1], c[2]);
      const EigenSystem es = dti::ComputeEigenSystem(d, solver);
      const std::string where = std::to_string(c[0]) + " " + std::to_string(c[1]) + " " +
        std::to_string(c[2]);
      ASSERT_EQ(es.status, EigenStatus::Ok);
      const double scale = std::max(std::abs(c[0]), std::abs(c[2]));
      for (int i = 0; i < 3; ++i)
      {
        EXPECT_NEAR(es.values[i], c[i], 8 * kEps * scale) << where; // signed, sorted
        EXPECT_LE(Angle(es.vectors.col(i), Col(r, i)), 64 * kEps) << where;
      }
      EXPECT_TRUE(es.e1Defined && es.e3Defined) << where;
      ExpectFrameContract(es, 24 * kEps, where);
      const dti::Measures m = dti::ComputeMeasures(es.values);
      EXPECT_TRUE(m.nonPositive) << where;
      for (double v : { m.cl, m.cp, m.cs, m.fa, m.ra, m.normalized[0], m.normalized[1],
             m.normalized[2] })
      {
        EXPECT_GE(v, 0.0) << where;
        EXPECT_LE(v, 1.0) << where;
      }
      EXPECT_NEAR(m.cl + m.cp + m.cs, 1.0, 4 * kEps) << where;
      if (HasFailure())
      {
        return;
      }
    }
  }
}

TEST_P(EigenBothSolvers, NonFiniteEntries)
{
  const double bad[] = { std::numeric_limits<double>::quiet_NaN(),
    std::numeric_limits<double>::signaling_NaN(), std::numeric_limits<double>::infinity(),
    -std::numeric_limits<double>::infinity() };
  std::mt19937_64 rng(47);
  const Tensor d0 = Build(RandomRotation(rng), 1.7e-3, 0.5e-3, 0.3e-3);
  for (double b : bad)
  {
    for (int i = 0; i < 9; ++i) // lower-triangle entries too: "any entry"
    {
      Tensor d = d0;
      d.data()[i] = b;
      const EigenSystem es = dti::ComputeEigenSystem(d, GetParam());
      EXPECT_EQ(es.status, EigenStatus::NonFinite) << "entry " << i << " = " << b;
      EXPECT_FALSE(es.Valid());
      EXPECT_EQ(es.values, Vector3::Zero());
      EXPECT_EQ(es.vectors, Eigen::Matrix3d::Identity());
      EXPECT_FALSE(es.e1Defined);
      EXPECT_FALSE(es.e3Defined);
      const dti::Measures m = dti::ComputeMeasures(es.values);
      EXPECT_TRUE(std::isfinite(m.fa) && std::isfinite(m.cl) && std::isfinite(m.md));
    }
  }
}

TEST_P(EigenBothSolvers, OnlyTheUpperTriangleIsUsed)
{
  std::mt19937_64 rng(53);
  std::uniform_real_distribution<double> garbage(-10, 10);
  for (int n = 0; n < 200; ++n)
  {
    const Tensor d = Build(RandomRotation(rng), 1.7e-3, 0.5e-3, 0.3e-3);
    Tensor skewed = d;
    skewed(1, 0) = garbage(rng);
    skewed(2, 0) = garbage(rng);
    skewed(2, 1) = garbage(rng);
    const EigenSystem a = dti::ComputeEigenSystem(d, GetParam());
    const EigenSystem b = dti::ComputeEigenSystem(skewed, GetParam());
    EXPECT_EQ(a.values, b.values);
    EXPECT_EQ(a.vectors, b.vectors);
  }
}

// ---------------------------------------------------------------------------------------------
// AlignFrame
TEST(AlignFrame, FlipsIntoThePreviousHalfSpacesAndStaysRightHanded)
{
  std::mt19937_64 rng(59);
  std::uniform_int_distribution<int> coin(0, 1);
  std::normal_distribution<double> small(0.0, 0.2);
  int flips1 = 0, flips2 = 0;
  for (int n = 0; n < 5000; ++n)
  {
    const Eigen::Matrix3d f0 = RandomRotation(rng).cast<double>();
    // previous: f0 slightly rotated, with random column signs.
    const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(small(rng), Vector3(small(rng), 1, small(rng)).normalized())
        .toRotationMatrix();
    Eigen::Matrix3d previous = tilt * f0;
    const double s1 = coin(rng) ? 1 : -1, s2 = coin(rng) ? 1 : -1;
    previous.col(0) *= s1;
    previous.col(1) *= s2;
    previous.col(2) = previous.col(0).cross(previous.col(1));
    Eigen::Matrix3d f = f0;
    dti::AlignFrame(f, previous);
    EXPECT_GE(f.col(0).dot(previous.col(0)), 0.0);
    EXPECT_GE(f.col(1).dot(previous.col(1)), 0.0);
    EXPECT_NEAR(f.determinant(), 1.0, 8 * kEps);
    EXPECT_EQ(f.col(2), Vector3(f.col(0).cross(f.col(1))));
    // Columns are +- the originals, nothing else.
    EXPECT_EQ(f.col(0), Vector3(s1 * f0.col(0)));
    EXPECT_EQ(f.col(1), Vector3(s2 * f0.col(1)));
    flips1 += s1 < 0;
    flips2 += s2 < 0;
  }
  EXPECT_GT(flips1, 1000); // both branches exercised
  EXPECT_GT(flips2, 1000);
}

TEST(AlignFrame, IdentityAndHandedness)
{
  std::mt19937_64 rng(61);
  const Eigen::Matrix3d f0 = RandomRotation(rng).cast<double>();
  Eigen::Matrix3d f = f0;
  f.col(2) = f.col(0).cross(f.col(1));
  const Eigen::Matrix3d same = f;
  dti::AlignFrame(f, same);
  EXPECT_EQ(f, same); // nothing to flip: unchanged

  // Both flipped: e3 = (-e1) x (-e2) is unchanged.
  Eigen::Matrix3d g = same;
  Eigen::Matrix3d prev = same;
  prev.col(0) *= -1;
  prev.col(1) *= -1;
  dti::AlignFrame(g, prev);
  EXPECT_EQ(g.col(0), Vector3(-same.col(0)));
  EXPECT_EQ(g.col(1), Vector3(-same.col(1)));
  EXPECT_EQ(g.col(2), Vector3(same.col(2)));

  // A left-handed frame comes out right-handed.
  Eigen::Matrix3d left = same;
  left.col(2) *= -1;
  dti::AlignFrame(left, same);
  EXPECT_NEAR(left.determinant(), 1.0, 8 * kEps);
}

TEST(AlignFrame, AlongAFiberRemovesSignFlips)
{
  // e1 turning by 180 degrees in the xy plane, e2 tilting: the sign convention flips the raw
  // frames at some steps; aligned frames never turn by more than the step.
  const int steps = 720;
  int rawFlips = 0;
  Eigen::Matrix3d previous;
  for (int k = 0; k <= steps; ++k)
  {
    const double a = kPi * k / steps;
    Matrix3L r;
    r << std::cos(a), -std::sin(a), 0, //
      std::sin(a), std::cos(a), 0,     //
      0, 0, 1;
    const Matrix3L tilt =
      Eigen::AngleAxis<LD>(0.5L * std::sin(3 * a), Eigen::Matrix<LD, 3, 1>::UnitX())
        .toRotationMatrix();
    const EigenSystem es = dti::ComputeEigenSystem(Build(r * tilt, 1.7e-3, 0.5e-3, 0.3e-3));
    Eigen::Matrix3d frame = es.vectors;
    if (k > 0)
    {
      rawFlips += frame.col(0).dot(previous.col(0)) < 0 || frame.col(1).dot(previous.col(1)) < 0;
      dti::AlignFrame(frame, previous);
      EXPECT_GT(frame.col(0).dot(previous.col(0)), 0.99) << k;
      EXPECT_GT(frame.col(1).dot(previous.col(1)), 0.99) << k;
      EXPECT_NEAR(frame.determinant(), 1.0, 16 * kEps);
    }
    previous = frame;
  }
  EXPECT_GT(rawFlips, 0) << "the path should exercise the sign convention's discontinuity";
}
