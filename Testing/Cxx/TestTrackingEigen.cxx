// TestTrackingEigen.cxx: the tracker's fast e1 path (DTIPrincipalDirection.h) against the
// core's reference eigen-solver, and the trilinear interpolation of TensorGrid.
#include "DTIEigenSystem.h"
#include "DTIMeasures.h"
#include "DTIPrincipalDirection.h"
#include "TrackingTestFields.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

namespace
{
using dti::Tensor;
using dti::Vector3;

void ToSix(const Tensor& d, double t[6])
{
  t[0] = d(0, 0);
  t[1] = d(1, 1);
  t[2] = d(2, 2);
  t[3] = d(0, 1);
  t[4] = d(1, 2);
  t[5] = d(0, 2);
}

// Angle between two lines (acos loses half the digits near 0; atan2 does not).
double AngleBetween(const Vector3& a, const Vector3& b)
{
  return std::atan2(a.cross(b).norm(), std::abs(a.dot(b)));
}

Eigen::Matrix3d RandomRotation(std::mt19937_64& rng)
{
  std::normal_distribution<double> n;
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}
} // namespace

TEST(TrackingEigen, FastPathMatchesReferenceSolver)
{
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worstAngle = 0.0, worstTrue = 0.0;
  int fallbacks = 0;
  for (int n = 0; n < 200000; ++n)
  {
    // Eigenvalue gaps from 1e-12 to 1 (log-uniform), scales from 1e-9 to 1, some negative l3.
    const double scale = std::pow(10.0, -9.0 * u(rng));
    const double gap = std::pow(10.0, -12.0 * u(rng));
    const double l1 = 1.0;
    const double l2 = l1 - gap;
    const double l3 = (n % 10 == 0) ? -0.005 : l2 * u(rng);
    const Eigen::Matrix3d r = RandomRotation(rng);
    const Tensor d = scale * r * Eigen::Vector3d(l1, l2, l3).asDiagonal() * r.transpose();
    const Tensor sym = 0.5 * (d + d.transpose());
    double t[6];
    ToSix(sym, t);
    dti::PrincipalDirection pd;
    dti::ComputePrincipalDirection(t, pd);
    const dti::EigenSystem es = dti::ComputeEigenSystem(sym, dti::EigenSolver::Iterative);
    const dti::Measures m = dti::ComputeMeasures(es.values);
    ASSERT_TRUE(pd.finite);
    EXPECT_NEAR(pd.fa, m.fa, 1e-10) << "gap " << gap;
    EXPECT_NEAR(pd.cl, m.cl, 1e-7) << "gap " << gap;
    EXPECT_NEAR(pd.l1 / scale, es.values[0] / scale, 1e-12);
    fallbacks += gap < dti::kFastPathGuardGap ? 1 : 0;
    if (gap > 1e-9)
    {
      ASSERT_TRUE(pd.e1Defined) << "gap " << gap;
      const double angle = AngleBetween(pd.e1, es.e1());
      // Both solvers err by ~eps / gap; compare against the true e1 too.
      const double trueAngle = AngleBetween(pd.e1, r.col(0));
      // Fast path (gap >= the guard): ~eps / gap^2; reference solver below: ~eps / gap.
      const bool fast = gap >= dti::kFastPathGuardGap;
      EXPECT_LT(trueAngle, fast ? 1e-11 : 3e-15 / gap + 1e-13) << "gap " << gap;
      if (fast)
      {
        worstAngle = std::max(worstAngle, angle);
        worstTrue = std::max(worstTrue, trueAngle);
      }
    }
    EXPECT_NEAR(pd.e1.norm(), 1.0, 1e-14);
  }
  std::printf("fast path: max angle to the reference solver %.2e rad, to the exact e1 %.2e rad\n",
    worstAngle, worstTrue);
  EXPECT_LT(worstAngle, 1e-11);
  EXPECT_GT(fallbacks, 0);
}

TEST(TrackingEigen, DegenerateAndNonFiniteInput)
{
  dti::PrincipalDirection pd;
  const double zero[6] = { 0, 0, 0, 0, 0, 0 };
  dti::ComputePrincipalDirection(zero, pd);
  EXPECT_TRUE(pd.finite);
  EXPECT_FALSE(pd.e1Defined);
  EXPECT_EQ(pd.fa, 0.0);
  const double iso[6] = { 1e-3, 1e-3, 1e-3, 0, 0, 0 };
  dti::ComputePrincipalDirection(iso, pd);
  EXPECT_FALSE(pd.e1Defined);
  EXPECT_NEAR(pd.fa, 0.0, 1e-12);
  const double planar[6] = { 1e-3, 1e-3, 0.1e-3, 0, 0, 0 };
  dti::ComputePrincipalDirection(planar, pd);
  EXPECT_FALSE(pd.e1Defined);
  EXPECT_GT(pd.fa, 0.5);
  EXPECT_NEAR(pd.cl, 0.0, 1e-12);
  const double nan[6] = { 1e-3, NAN, 0, 0, 0, 0 };
  dti::ComputePrincipalDirection(nan, pd);
  EXPECT_FALSE(pd.finite);
  const double inf[6] = { 1e-3, 0, 0, INFINITY, 0, 0 };
  dti::ComputePrincipalDirection(inf, pd);
  EXPECT_FALSE(pd.finite);
  const double negative[6] = { -1.7e-3, -0.3e-3, -0.3e-3, 0, 0, 0 };
  dti::ComputePrincipalDirection(negative, pd);
  EXPECT_TRUE(pd.finite);
  EXPECT_LT(pd.l3, -1e-4);
  EXPECT_EQ(pd.fa, 0.0);
}

TEST(TrackingGrid, TrilinearInterpolationIsExactForLinearFields)
{
  // A tensor field linear in x reproduces exactly under trilinear interpolation, also through
  // a rotated, anisotropic, offset grid.
  dti::TensorGrid grid;
  std::string why;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.4, Vector3(1, 2, 3).normalized()).toRotationMatrix();
  std::array<double, 9> dir;
  for (int i = 0; i < 9; ++i)
    dir[i] = r(i / 3, i % 3);
  ASSERT_TRUE(grid.SetGeometry({ { 5, 4, 3 } }, { { 1, -2, 3 } }, { { 0.5, 1.0, 2.0 } }, dir, why));
  auto field = [](const Vector3& x) {
    Tensor d = Tensor::Zero();
    d(0, 0) = 1 + 0.1 * x.x();
    d(1, 1) = 2 - 0.2 * x.y() + 0.05 * x.z();
    d(2, 2) = 3 + 0.3 * x.z();
    d(0, 1) = d(1, 0) = 0.01 * x.x() - 0.02 * x.y();
    d(1, 2) = d(2, 1) = 0.03 * x.z();
    d(0, 2) = d(2, 0) = 0.5;
    return d;
  };
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 5; ++i)
        grid.SetTensor(grid.VoxelId(i, j, k), field(grid.IndexToWorld(Vector3(i, j, k))));
  grid.ClassifyVoxels(0, grid.VoxelCount());
  EXPECT_EQ(grid.FinishValidity(), 0u);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n = 0; n < 1000; ++n)
  {
    const Vector3 ijk(4 * u(rng), 3 * u(rng), 2 * u(rng));
    const Vector3 x = grid.IndexToWorld(ijk);
    EXPECT_LT((grid.WorldToIndex(x) - ijk).norm(), 1e-12);
    double t[6];
    ASSERT_EQ(grid.Sample(x, t), dti::SampleStatus::Ok);
    const Tensor e = field(x);
    EXPECT_NEAR(t[0], e(0, 0), 1e-12);
    EXPECT_NEAR(t[1], e(1, 1), 1e-12);
    EXPECT_NEAR(t[2], e(2, 2), 1e-12);
    EXPECT_NEAR(t[3], e(0, 1), 1e-12);
    EXPECT_NEAR(t[4], e(1, 2), 1e-12);
    EXPECT_NEAR(t[5], e(0, 2), 1e-12);
  }
  double t[6];
  // Corners and faces are inside; just beyond them is outside; NaN is outside.
  EXPECT_EQ(grid.Sample(grid.IndexToWorld(Vector3(4, 3, 2)), t), dti::SampleStatus::Ok);
  EXPECT_EQ(grid.Sample(grid.IndexToWorld(Vector3(0, 0, 0)), t), dti::SampleStatus::Ok);
  EXPECT_EQ(grid.Sample(grid.IndexToWorld(Vector3(4.001, 1, 1)), t), dti::SampleStatus::Outside);
  EXPECT_EQ(grid.Sample(grid.IndexToWorld(Vector3(1, -0.001, 1)), t), dti::SampleStatus::Outside);
  EXPECT_EQ(grid.Sample(Vector3(NAN, 0, 0), t), dti::SampleStatus::Outside);
}

TEST(TrackingGrid, RejectsBadGeometry)
{
  dti::TensorGrid grid;
  std::string why;
  const std::array<double, 9> id{ { 1, 0, 0, 0, 1, 0, 0, 0, 1 } };
  EXPECT_FALSE(grid.SetGeometry({ { 0, 4, 3 } }, { { 0, 0, 0 } }, { { 1, 1, 1 } }, id, why));
  EXPECT_NE(why.find("dimension"), std::string::npos);
  EXPECT_FALSE(grid.SetGeometry({ { 2, 4, 3 } }, { { 0, 0, 0 } }, { { 1, 0, 1 } }, id, why));
  EXPECT_NE(why.find("spacing"), std::string::npos);
  EXPECT_FALSE(grid.SetGeometry({ { 2, 4, 3 } }, { { 0, 0, 0 } }, { { 1, NAN, 1 } }, id, why));
  EXPECT_FALSE(grid.SetGeometry(
    { { 2, 4, 3 } }, { { 0, 0, 0 } }, { { 1, 1, 1 } }, { { 1, 0, 0, 1, 0, 0, 0, 0, 1 } }, why));
  EXPECT_NE(why.find("singular"), std::string::npos);
  // Negative spacing (a mirrored axis) is fine.
  EXPECT_TRUE(grid.SetGeometry({ { 2, 4, 3 } }, { { 0, 0, 0 } }, { { 1, -1, 1 } }, id, why));
}
