// TestTrackingTogether.cxx: the tracker traces the two halves of a fiber together (one step of
// each at once, so that the processor overlaps their dependency chains, DTITracker.h). That must
// not change a bit: a fiber tracked both ways is the backward-only fiber reversed, then the
// forward-only fiber, with the same points to the bit, the same end reasons and step counts, for
// every integrator, on seeds whose halves end at different times and for different reasons.
// Also: ComputePrincipalDirections2 and TensorGrid::Sample2 equal two single calls.
#include "DTIPrincipalDirection.h"
#include "TrackingTestFields.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

namespace
{
using dti::Integrator;
using dti::Termination;
using dti::Vector3;
using namespace dtitest;

bool SameBits(double a, double b)
{
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// What the seeds exercised: end reasons seen, rejected adaptive steps.
struct Seen
{
  bool reason[256] = {};
  long rejected = 0;
  long kept = 0; ///< seeds whose fiber was kept (and so compared point by point)
  long points = 0; ///< points of the kept fibers
};

template <class Field>
void ExpectHalvesIndependent(const Field& field, dti::TrackingParameters p, const Vector3& seed,
  const char* what, Seen* seen = nullptr)
{
  p.recordTensors = p.recordFA = true;
  dti::FiberBuffer both, back, front;
  p.forward = p.backward = true;
  const dti::FiberResult rb = dti::Tracker<Field>(field, p).Track(seed, both);
  p.forward = false;
  const dti::FiberResult r1 = dti::Tracker<Field>(field, p).Track(seed, back);
  p.forward = true;
  p.backward = false;
  const dti::FiberResult r2 = dti::Tracker<Field>(field, p).Track(seed, front);
  if (seen)
  {
    seen->reason[static_cast<int>(rb.startReason)] = true;
    seen->reason[static_cast<int>(rb.endReason)] = true;
    seen->rejected += rb.rejectedSteps;
    seen->kept += rb.kept ? 1 : 0;
    seen->points += rb.kept ? static_cast<long>(both.PointCount()) : 0;
  }
  // A half alone may be only the seed (then it gives no fiber): it stands for 1 point.
  const std::size_t nb = r1.kept ? back.PointCount() : 1, nf = r2.kept ? front.PointCount() : 1;
  ASSERT_EQ(rb.kept, nb + nf - 1 >= 2) << what;
  if (!rb.kept)
    return;
  // both = back (which ends at the seed), then front after its first point (the seed).
  ASSERT_EQ(both.PointCount(), nb + nf - 1) << what;
  for (int k = 0; k < 3; ++k)
    ASSERT_TRUE(SameBits(both.points[3 * (nb - 1) + k], seed[k])) << what;
  for (std::size_t i = 0; i + 1 < nb; ++i)
  {
    for (int k = 0; k < 3; ++k)
      ASSERT_TRUE(SameBits(back.points[3 * i + k], both.points[3 * i + k])) << what << " " << i;
    for (int k = 0; k < 6; ++k)
      ASSERT_TRUE(SameBits(back.tensors[6 * i + k], both.tensors[6 * i + k])) << what;
    ASSERT_TRUE(SameBits(back.fa[i], both.fa[i])) << what;
    ASSERT_NEAR(back.arcLength[i], both.arcLength[i], 1e-12) << what;
  }
  for (std::size_t i = 1; i < nf; ++i)
  {
    const std::size_t j = nb - 1 + i;
    for (int k = 0; k < 3; ++k)
      ASSERT_TRUE(SameBits(front.points[3 * i + k], both.points[3 * j + k])) << what << " " << i;
    for (int k = 0; k < 6; ++k)
      ASSERT_TRUE(SameBits(front.tensors[6 * i + k], both.tensors[6 * j + k])) << what;
    ASSERT_TRUE(SameBits(front.fa[i], both.fa[i + nb - 1])) << what;
    ASSERT_NEAR(both.arcLength[j], r1.length + front.arcLength[i], 1e-12) << what;
  }
  EXPECT_EQ(rb.startReason, r1.startReason) << what;
  EXPECT_EQ(rb.endReason, r2.endReason) << what;
  EXPECT_EQ(rb.steps, r1.steps + r2.steps) << what;
  EXPECT_EQ(rb.rejectedSteps, r1.rejectedSteps + r2.rejectedSteps) << what;
  EXPECT_TRUE(SameBits(rb.errorMax, std::max(r1.errorMax, r2.errorMax))) << what;
}
} // namespace

TEST(TrackingTogether, BothHalvesEqualEachHalfAlone)
{
  // Circles on a 1 mm grid with an isotropic axis: seeds near the axis end on LowAnisotropy
  // after a few steps on one side, seeds near the edge leave the volume, others reach
  // MaximumLength or MaximumSteps; off-plane seeds and an oblique grid direction too.
  dti::TensorGrid grid = GridOf(CircleParameters({ { 24, 24, 5 } }));
  // An isotropic block (x > 7 mm, y > 0): fibers entering it end on LowAnisotropy.
  for (int k = 0; k < 5; ++k)
    for (int j = 12; j < 24; ++j)
      for (int i = 19; i < 24; ++i)
        grid.SetTensor(grid.VoxelId(i, j, k), 0.7e-3 * dti::Tensor::Identity());
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-11.5, 11.5), w(-2.0, 2.0);
  for (Integrator m : { Integrator::Euler, Integrator::RungeKutta2, Integrator::RungeKutta4,
         Integrator::RungeKutta45 })
  {
    Seen seen;
    for (int n = 0; n < 60; ++n)
    {
      dti::TrackingParameters p;
      p.integrator = m;
      p.stepSize = n % 3 == 0 ? 0.3 : 0.7;
      p.tolerance = n % 2 == 0 ? 1e-4 : 1e-7;
      p.maximumLength = n % 5 == 0 ? 7.3 : 40.0;
      p.maximumSteps = n % 7 == 0 ? 13 : 10000;
      p.maximumAngle = n % 4 == 0 ? 10.0 : 60.0;
      p.threshold = n % 6 == 1 ? 0.75 : 0.2; // FA of the interpolated tensors drops near the axis
      // Every fourth seed near the axis (tight circles: high curvature, low FA).
      const double r = 1.2 + 0.15 * (n % 12), a = 0.37 * n;
      const Vector3 seed = n % 4 == 0 ? Vector3(r * std::cos(a), r * std::sin(a), w(rng))
                                      : Vector3(u(rng), u(rng), w(rng));
      const std::string what = "method " + std::to_string(int(m)) + " seed " + std::to_string(n);
      ExpectHalvesIndependent(grid, p, seed, what.c_str(), &seen);
    }
    // (The adaptive method shrinks its step until the angle test passes: no HighCurvature.)
    for (Termination t : { Termination::LowAnisotropy, Termination::HighCurvature,
           Termination::MaximumLength, Termination::MaximumSteps, Termination::LeftVolume })
      EXPECT_TRUE(seen.reason[static_cast<int>(t)] ||
        (m == Integrator::RungeKutta45 && t == Termination::HighCurvature))
        << "method " << int(m) << " never ended on " << dti::TerminationName(t);
    if (m == Integrator::RungeKutta45)
      EXPECT_GT(seen.rejected, 0);
    // Half the seeds or more give fibers, so that the checks compared points (not only "not kept").
    EXPECT_GE(seen.kept, 30) << "method " << int(m);
  }
}

TEST(TrackingTogether, AnalyticFieldToo)
{
  const dti::AnalyticTensorField field = AnalyticOf(CircleParameters({ { 24, 24, 5 } }));
  for (Integrator m : { Integrator::RungeKutta4, Integrator::RungeKutta45 })
  {
    dti::TrackingParameters p;
    p.integrator = m;
    p.maximumLength = 30.0;
    p.tolerance = 1e-6;
    Seen seen;
    ExpectHalvesIndependent(field, p, Vector3(6.0, 1.0, 0.0), "analytic", &seen);
    // The seed lies on a circle of the bundle: its fiber is kept and long (30 mm), so the
    // halves were compared point by point, not skipped.
    EXPECT_EQ(seen.kept, 1) << "method " << int(m);
    EXPECT_GT(seen.points, 20) << "method " << int(m);
  }
}

TEST(TrackingTogether, TwoLaneKernelsEqualSingleCalls)
{
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const dti::TensorGrid grid = GridOf(CircleParameters({ { 24, 24, 5 } }));
  for (int n = 0; n < 20000; ++n)
  {
    // Tensors of every kind the fast path meets or hands on: random, prolate, isotropic, zero,
    // NaN, negative, tiny and huge scales.
    double t[2][6];
    for (auto& row : t)
    {
      const int kind = static_cast<int>(rng() % 8);
      const double scale = kind == 6 ? 1e-60 : kind == 7 ? 1e60 : 1e-3;
      for (double& v : row)
        v = scale * u(rng);
      if (kind == 1)
        row[0] = row[1] = row[2] = scale, row[3] = row[4] = row[5] = 0.0;
      if (kind == 2)
        std::fill(row, row + 6, 0.0);
      if (kind == 3)
        row[n % 6] = std::nan("");
      if (kind == 4)
        row[0] = row[1] = row[2] = -scale;
      if (kind == 5)
        row[0] += 5 * scale, row[1] += scale, row[2] += scale;
    }
    dti::PrincipalDirection a, b, sa, sb;
    dti::ComputePrincipalDirections2(t[0], t[1], a, b);
    dti::ComputePrincipalDirection(t[0], sa);
    dti::ComputePrincipalDirection(t[1], sb);
    for (const auto& pair : { std::make_pair(&a, &sa), std::make_pair(&b, &sb) })
    {
      const dti::PrincipalDirection &x = *pair.first, &y = *pair.second;
      ASSERT_EQ(x.finite, y.finite);
      ASSERT_EQ(x.e1Defined, y.e1Defined);
      for (int k = 0; k < 3; ++k)
        ASSERT_TRUE(SameBits(x.e1[k], y.e1[k]));
      ASSERT_TRUE(SameBits(x.l1, y.l1) && SameBits(x.l2, y.l2) && SameBits(x.l3, y.l3));
      ASSERT_TRUE(SameBits(x.fa, y.fa) && SameBits(x.cl, y.cl));
    }
    // Sample2 against Sample, inside and outside the grid.
    const Vector3 xa(14 * u(rng), 14 * u(rng), 3 * u(rng)), xb(14 * u(rng), 14 * u(rng), 3 * u(rng));
    double ta[6], tb[6], qa[6], qb[6];
    dti::SampleStatus sa2, sb2;
    grid.Sample2(xa, ta, sa2, xb, tb, sb2);
    ASSERT_EQ(sa2, grid.Sample(xa, qa));
    ASSERT_EQ(sb2, grid.Sample(xb, qb));
    for (int k = 0; k < 6; ++k)
    {
      if (sa2 == dti::SampleStatus::Ok)
        ASSERT_TRUE(SameBits(ta[k], qa[k]));
      if (sb2 == dti::SampleStatus::Ok)
        ASSERT_TRUE(SameBits(tb[k], qb[k]));
    }
  }
}
