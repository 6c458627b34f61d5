// TestTrackingStopping.cxx: every stopping reason, tested at every stage, and the stiff and
// extreme cases (each with a defined outcome: a termination reason, a bounded error,
// no NaN).
#include "DTIEigenSystem.h"
#include "TrackingTestFields.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

namespace
{
using dti::Integrator;
using dti::Termination;
using dti::Tensor;
using dti::Vector3;
using namespace dtitest;

const Integrator kAll[] = { Integrator::Euler, Integrator::RungeKutta2, Integrator::RungeKutta4,
  Integrator::RungeKutta45 };

dti::TrackingParameters Params(Integrator m, double h = 0.5)
{
  dti::TrackingParameters p;
  p.integrator = m;
  p.stepSize = h;
  p.maximumLength = 100.0;
  p.threshold = 0.2;
  p.recordTensors = true;
  p.recordFA = true;
  return p;
}

template <class Field>
dti::FiberResult TrackOne(const Field& f, const dti::TrackingParameters& p, const Vector3& seed,
  dti::FiberBuffer& b)
{
  b.Clear();
  return dti::Tracker<Field>(f, p).Track(seed, b);
}

void ExpectFinite(const dti::FiberBuffer& b)
{
  for (double v : b.points)
    ASSERT_TRUE(std::isfinite(v));
  for (double v : b.tensors)
    ASSERT_TRUE(std::isfinite(v));
  for (double v : b.fa)
    ASSERT_TRUE(std::isfinite(v));
}

// A small grid filled by a function of the voxel index.
template <class F>
dti::TensorGrid SmallGrid(std::array<int, 3> dims, F tensorOf, double spacing = 1.0)
{
  dti::TensorGrid g;
  std::string why;
  g.SetGeometry(dims, { { 0, 0, 0 } }, { { spacing, spacing, spacing } },
    { { 1, 0, 0, 0, 1, 0, 0, 0, 1 } }, why);
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i)
        g.SetTensor(g.VoxelId(i, j, k), tensorOf(i, j, k));
  g.ClassifyVoxels(0, g.VoxelCount());
  g.FinishValidity();
  return g;
}
} // namespace

TEST(TrackingStopping, AnisotropyIsTestedAtEveryStage)
{
  // A straight field along an oblique in-plane direction; isotropic where x > 5. Every point of
  // every fiber stays in the anisotropic half, and the fiber ends within one step of the
  // boundary (Teem's midpoint method, which skips the test at its half-step, runs along such a
  // boundary instead).
  const Vector3 e = Vector3(1.0, 0.4, 0.0).normalized();
  dti::AnalyticTensorField f;
  f.tensor = [&](const Vector3& x) {
    return x.x() > 5.0 ? Tensor(0.7e-3 * Tensor::Identity()) : Prolate(e);
  };
  f.lower = Vector3(-50, -50, -50);
  f.upper = Vector3(50, 50, 50);
  for (Integrator m : kAll)
  {
    for (double h : { 0.3, 1.0, 2.5 })
    {
      dti::FiberBuffer b;
      const dti::FiberResult r = TrackOne(f, Params(m, h), Vector3(0, 0, 0), b);
      ASSERT_TRUE(r.kept);
      EXPECT_EQ(r.endReason, Termination::LowAnisotropy) << int(m);
      ExpectFinite(b);
      for (std::size_t i = 0; i < b.PointCount(); ++i)
      {
        EXPECT_LE(PointOf(b, i).x(), 5.0);
        EXPECT_GE(b.fa[i], 0.2);
      }
      const Vector3 last = PointOf(b, b.PointCount() - 1);
      // Within one step of the boundary; the adaptive method gets within its minimum step.
      const double reach = m == Integrator::RungeKutta45 ? 0.01 : h;
      EXPECT_GT(last.x(), 5.0 - reach * e.x() - 1e-9) << int(m) << " h " << h;
      EXPECT_LT(std::abs(last.y() - last.x() * e.y() / e.x()), 1e-9);
    }
  }
}

TEST(TrackingStopping, LowAnisotropyWithClAndPlanarRegions)
{
  // Fig. 4(a): linear at the bottom, planar at the top (cl 1 -> 0 upwards), e1 = x
  // everywhere. With cl as the measure a seed in the planar top row is rejected; with FA (high
  // in planar regions) e1 is undefined there. A seed low in the image runs out along x.
  dti::phantom::Parameters p;
  p.pattern = dti::phantom::Pattern::LinearToPlanar;
  p.dimensions = { { 16, 16, 3 } };
  const dti::TensorGrid g = GridOf(p);
  const Vector3 top = g.IndexToWorld(Vector3(7.5, 15, 1));
  const Vector3 bottom = g.IndexToWorld(Vector3(7.5, 1, 1));
  for (Integrator m : kAll)
  {
    dti::TrackingParameters tp = Params(m);
    tp.measure = dti::AnisotropyMeasure::Cl;
    tp.threshold = 0.3;
    dti::FiberBuffer b;
    dti::FiberResult r = TrackOne(g, tp, top, b);
    EXPECT_FALSE(r.kept);
    EXPECT_EQ(r.rejection, Termination::LowAnisotropy);
    r = TrackOne(g, tp, bottom, b);
    ASSERT_TRUE(r.kept);
    EXPECT_EQ(r.startReason, Termination::LeftVolume);
    EXPECT_EQ(r.endReason, Termination::LeftVolume);
    tp.measure = dti::AnisotropyMeasure::FA;
    r = TrackOne(g, tp, g.IndexToWorld(Vector3(7.5, 15, 1)), b);
    EXPECT_FALSE(r.kept);
    EXPECT_EQ(r.rejection, Termination::UndefinedDirection);
  }
}

TEST(TrackingStopping, IsotropicRegionStopsFibers)
{
  // Fig. 4(b): linear at the bottom, isotropic at the top. A fiber along a tilted field
  // climbs into the isotropic part and stops there with LowAnisotropy.
  dti::phantom::Parameters p;
  p.pattern = dti::phantom::Pattern::LinearToSpherical;
  p.dimensions = { { 64, 32, 3 } };
  const Vector3 e = Vector3(1.0, 1.0, 0.0).normalized();
  dti::AnalyticTensorField f = AnalyticOf(p);
  f.tensor = [p, e](const Vector3& x) {
    // Same shape as Fig. 4(b), e1 tilted by 45 degrees in x-y.
    const Tensor d = dti::phantom::TensorAt(p, x);
    const dti::EigenSystem es = dti::ComputeEigenSystem(d);
    return Tensor(es.values[1] * Tensor::Identity() + (es.values[0] - es.values[1]) * e * e.transpose());
  };
  for (Integrator m : kAll)
  {
    dti::FiberBuffer b;
    const dti::FiberResult r = TrackOne(f, Params(m), Vector3(0, -20, 0), b);
    ASSERT_TRUE(r.kept);
    EXPECT_EQ(r.endReason, Termination::LowAnisotropy);
    for (double fa : b.fa)
      EXPECT_GE(fa, 0.2);
  }
}

TEST(TrackingStopping, CurvatureAngleAndFieldsTurningFasterThanTheStep)
{
  // Circles around the z axis; a seed at radius 0.3 mm, steps of 0.5 mm: the direction turns by
  // ~95 degrees per step. Fixed steps stop with HighCurvature before taking such a step; the
  // adaptive method shrinks its step and follows the circle.
  dti::phantom::Parameters p = CircleParameters({ { 9, 9, 3 } }, { { 0.1, 0.1, 0.1 } });
  dti::AnalyticTensorField f = AnalyticOf(p);
  f.lower = Vector3(-5, -5, -1);
  f.upper = Vector3(5, 5, 1);
  for (Integrator m : kAll)
  {
    dti::TrackingParameters tp = Params(m, 0.5);
    tp.maximumLength = 3.0;
    tp.minimumStepSize = 0.005;
    tp.tolerance = 1e-6;
    dti::FiberBuffer b;
    const dti::FiberResult r = TrackOne(f, tp, Vector3(0.3, 0, 0), b);
    if (m == Integrator::RungeKutta45)
    {
      ASSERT_TRUE(r.kept);
      EXPECT_EQ(r.endReason, Termination::MaximumLength);
      for (std::size_t i = 0; i < b.PointCount(); ++i)
        EXPECT_LT(CircleDistance(PointOf(b, i), 0.3, 0.0), 1e-3);
    }
    else
    {
      EXPECT_FALSE(r.kept);
      EXPECT_EQ(r.rejection, Termination::None);
      EXPECT_TRUE(r.tooShort);
      EXPECT_EQ(b.PointCount(), 0u);
    }
  }
  // The angle limit itself: on a circle of radius 2 mm with steps of 0.5 mm the direction turns
  // by ~14.3 degrees per step; a 10-degree limit stops there, a 20-degree one does not.
  for (Integrator m : { Integrator::Euler, Integrator::RungeKutta2, Integrator::RungeKutta4 })
  {
    dti::FiberBuffer b;
    dti::TrackingParameters tp = Params(m, 0.5);
    tp.maximumLength = 5.0;
    tp.maximumAngle = 10.0;
    dti::FiberResult r = TrackOne(f, tp, Vector3(2, 0, 0), b);
    EXPECT_EQ(r.rejection, Termination::None);
    EXPECT_FALSE(r.kept);
    tp.maximumAngle = 20.0;
    r = TrackOne(f, tp, Vector3(2, 0, 0), b);
    ASSERT_TRUE(r.kept);
    EXPECT_EQ(r.endReason, Termination::MaximumLength);
  }
}

TEST(TrackingStopping, CurvatureRadiusOfOneVoxel)
{
  // Grid of 1 mm voxels, circles of radius ~1 mm: a defined outcome with a bounded error.
  const dti::phantom::Parameters p = CircleParameters({ { 16, 16, 3 } });
  const dti::TensorGrid g = GridOf(p);
  for (Integrator m : kAll)
  {
    dti::FiberBuffer b;
    dti::TrackingParameters tp = Params(m, 0.25);
    tp.maximumLength = 20.0;
    const dti::FiberResult r = TrackOne(g, tp, Vector3(1.2, 0.0, 0.0), b);
    ExpectFinite(b);
    ASSERT_TRUE(r.kept) << int(m);
    double worst = 0.0;
    for (std::size_t i = 0; i < b.PointCount(); ++i)
      worst = std::max(worst, CircleDistance(PointOf(b, i), 1.2, 0.0));
    std::printf("radius 1.2 voxels, method %d: %s / %s, %.1f mm, max distance %.3f mm\n",
      int(m), dti::TerminationName(r.startReason), dti::TerminationName(r.endReason), r.length,
      worst);
    // Euler drifts outwards (first order, ~length h / (2 r) = 2 mm); the others stay close.
    EXPECT_LT(worst, m == Integrator::Euler ? 2.5 : 0.1);
  }
}

TEST(TrackingStopping, FlippingE1StopsWithoutZigZag)
{
  // Neighbouring voxels alternate between e1 = x and e1 = y (a near-degenerate field): every
  // fiber stops within one voxel of its seed, and the angle between successive directions never
  // exceeds MaximumAngle.
  const dti::TensorGrid g = SmallGrid({ { 12, 12, 2 } }, [](int i, int j, int) {
    return (i + j) % 2 == 0 ? Prolate(Vector3::UnitX()) : Prolate(Vector3::UnitY(), 1.6e-3);
  });
  for (Integrator m : kAll)
  {
    for (const Vector3& seed : { Vector3(4, 4, 0.5), Vector3(4.3, 6.2, 0), Vector3(5, 4, 1) })
    {
      dti::FiberBuffer b;
      const dti::FiberResult r = TrackOne(g, Params(m, 0.5), seed, b);
      ExpectFinite(b);
      if (!r.kept)
        continue;
      EXPECT_NE(r.startReason, Termination::MaximumLength);
      EXPECT_NE(r.endReason, Termination::MaximumLength);
      Vector3 previous = Vector3::Zero();
      for (std::size_t i = 0; i < b.PointCount(); ++i)
      {
        EXPECT_LE((PointOf(b, i) - seed).norm(), 1.0 + 1e-9);
        Tensor d;
        const double* t = &b.tensors[6 * i];
        d << t[0], t[3], t[5], t[3], t[1], t[4], t[5], t[4], t[2];
        const Vector3 e1 = dti::ComputeEigenSystem(d).e1();
        if (i > 0)
        {
          EXPECT_GE(std::abs(e1.dot(previous)), std::cos(45.0 * kPi / 180.0) - 1e-12);
        }
        previous = e1;
      }
    }
  }
}

TEST(TrackingStopping, LengthStepsVolumeAndMask)
{
  // Straight field along x on a 21 x 5 x 5 grid of 1 mm.
  dti::TensorGrid g = SmallGrid({ { 21, 5, 5 } }, [](int, int, int) { return Prolate(Vector3::UnitX()); });
  for (Integrator m : kAll)
  {
    dti::FiberBuffer b;
    dti::TrackingParameters tp = Params(m, 0.3);
    // Leaving the volume: the fiber ends within one step of each face.
    dti::FiberResult r = TrackOne(g, tp, Vector3(10, 2, 2), b);
    ASSERT_TRUE(r.kept);
    EXPECT_EQ(r.startReason, Termination::LeftVolume);
    EXPECT_EQ(r.endReason, Termination::LeftVolume);
    EXPECT_LT(PointOf(b, 0).x(), 0.3 + 1e-9);
    EXPECT_GT(PointOf(b, b.PointCount() - 1).x(), 20 - 0.3 - 1e-9);
    // Maximum length per half, hit exactly.
    tp.maximumLength = 3.7;
    r = TrackOne(g, tp, Vector3(10, 2, 2), b);
    EXPECT_EQ(r.startReason, Termination::MaximumLength);
    EXPECT_EQ(r.endReason, Termination::MaximumLength);
    EXPECT_NEAR(r.length, 7.4, 1e-12);
    EXPECT_NEAR(PointOf(b, 0).x(), 10 - 3.7, 1e-12);
    EXPECT_NEAR(PointOf(b, b.PointCount() - 1).x(), 10 + 3.7, 1e-12);
    // Maximum steps: 1e-4 voxel steps stop on the step limit, not in an endless loop.
    tp = Params(m, 1e-4);
    tp.minimumStepSize = 1e-4;
    tp.maximumStepSize = 1e-4;
    tp.maximumSteps = 1000;
    r = TrackOne(g, tp, Vector3(10, 2, 2), b);
    EXPECT_EQ(r.startReason, Termination::MaximumSteps);
    EXPECT_EQ(r.endReason, Termination::MaximumSteps);
    EXPECT_EQ(r.steps, 2000);
    EXPECT_NEAR(r.length, 0.2, 1e-9);
    // Minimum length discards.
    tp = Params(m, 0.3);
    tp.minimumLength = 25.0;
    r = TrackOne(g, tp, Vector3(10, 2, 2), b);
    EXPECT_FALSE(r.kept);
    EXPECT_TRUE(r.tooShort);
    EXPECT_EQ(b.PointCount(), 0u);
    // Steps of several voxels: fewer points, same ends.
    tp = Params(m, 4.0);
    tp.maximumStepSize = 4.0;
    r = TrackOne(g, tp, Vector3(10, 2, 2), b);
    ASSERT_TRUE(r.kept);
    EXPECT_EQ(r.endReason, Termination::LeftVolume);
    ExpectFinite(b);
  }
  // Mask: only x <= 12 is inside.
  g.Mask().assign(g.VoxelCount(), 0);
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i <= 12; ++i)
        g.Mask()[g.VoxelId(i, j, k)] = 1;
  for (Integrator m : kAll)
  {
    dti::FiberBuffer b;
    const dti::FiberResult r = TrackOne(g, Params(m, 0.3), Vector3(10, 2, 2), b);
    ASSERT_TRUE(r.kept);
    EXPECT_EQ(r.startReason, Termination::LeftVolume);
    EXPECT_EQ(r.endReason, Termination::LeftMask);
    EXPECT_LT(PointOf(b, b.PointCount() - 1).x(), 12.5);
    EXPECT_FALSE(TrackOne(g, Params(m), Vector3(15, 2, 2), b).kept);
    EXPECT_EQ(TrackOne(g, Params(m), Vector3(15, 2, 2), b).rejection, Termination::LeftMask);
  }
}

TEST(TrackingStopping, InvalidAndZeroTensors)
{
  // NaN at voxel 14, a negative-definite tensor at voxel 5, zero tensors for i >= 18 ... on a
  // straight field along x: the fiber stops before the cells touching the bad voxels.
  auto make = [](Tensor bad, int at) {
    return SmallGrid({ { 21, 3, 3 } }, [bad, at](int i, int, int) {
      return i == at ? bad : Prolate(Vector3::UnitX());
    });
  };
  Tensor nan = Prolate(Vector3::UnitX());
  nan(1, 1) = NAN;
  Tensor inf = Prolate(Vector3::UnitX());
  inf(0, 2) = inf(2, 0) = INFINITY;
  const Tensor negative = -Prolate(Vector3::UnitX());
  Tensor indefinite = Prolate(Vector3::UnitX());
  indefinite(2, 2) = -0.2e-3;
  // Non-finite voxels: the fiber stops before the cells they carry weight in.
  for (const Tensor& bad : { nan, inf })
  {
    const dti::TensorGrid g = make(bad, 14);
    for (Integrator m : kAll)
    {
      dti::FiberBuffer b;
      const dti::FiberResult r = TrackOne(g, Params(m, 0.3), Vector3(8, 1, 1), b);
      ASSERT_TRUE(r.kept);
      EXPECT_EQ(r.endReason, Termination::InvalidTensor);
      ExpectFinite(b);
      EXPECT_LE(PointOf(b, b.PointCount() - 1).x(), 13.0 + 1e-9);
      EXPECT_GT(PointOf(b, b.PointCount() - 1).x(), 12.0);
    }
  }
  // Non-positive-definite voxels are judged on the interpolated tensor: the fiber goes into
  // the cell and stops where the interpolation becomes non-positive beyond the tolerance
  // (indefinite: zz = 0.3e-3 - 0.5e-3 d < -0.01 x 1.7e-3 at d > 0.634; negative: the tensor
  // (1 - 2 d) P passes through zero at d = 0.5, where FA is 0).
  for (const Tensor& bad : { negative, indefinite })
  {
    const dti::TensorGrid g = make(bad, 14);
    for (Integrator m : kAll)
    {
      dti::FiberBuffer b;
      const dti::FiberResult r = TrackOne(g, Params(m, 0.3), Vector3(8, 1, 1), b);
      ASSERT_TRUE(r.kept);
      EXPECT_TRUE(r.endReason == Termination::InvalidTensor ||
        r.endReason == Termination::LowAnisotropy || r.endReason == Termination::UndefinedDirection)
        << dti::TerminationName(r.endReason);
      ExpectFinite(b);
      EXPECT_GT(PointOf(b, b.PointCount() - 1).x(), 13.0);
      EXPECT_LT(PointOf(b, b.PointCount() - 1).x(), 13.64);
    }
  }
  // A small negative eigenvalue within the tolerance is accepted.
  Tensor slightly = Prolate(Vector3::UnitX());
  slightly(2, 2) = -1e-6;
  const dti::TensorGrid ok = make(slightly, 14);
  dti::FiberBuffer b;
  EXPECT_EQ(TrackOne(ok, Params(Integrator::RungeKutta4, 0.3), Vector3(8, 1, 1), b).endReason,
    Termination::LeftVolume);
  // Zero background: the anisotropy test stops (threshold > 0), or e1 is undefined (threshold 0).
  const dti::TensorGrid zero = SmallGrid({ { 21, 3, 3 } }, [](int i, int, int) {
    return i >= 15 ? Tensor(Tensor::Zero()) : Prolate(Vector3::UnitX());
  });
  for (Integrator m : kAll)
  {
    dti::TrackingParameters tp = Params(m, 0.3);
    EXPECT_EQ(TrackOne(zero, tp, Vector3(8, 1, 1), b).endReason, Termination::LowAnisotropy);
    ExpectFinite(b);
    tp.threshold = 0.0;
    EXPECT_EQ(TrackOne(zero, tp, Vector3(8, 1, 1), b).endReason, Termination::UndefinedDirection);
    EXPECT_EQ(TrackOne(zero, tp, Vector3(18, 1, 1), b).rejection, Termination::UndefinedDirection);
  }
}

TEST(TrackingStopping, InvalidVoxelOfZeroWeightIsLeftOut)
{
  // A NaN voxel next to a seed on a voxel centre (or face) carries no weight there: the seed
  // is tracked whichever cell floor() locates it in, and a seed moved by 1e-9 voxel away from
  // the NaN gives the same fiber. (Before: the cell's eight corners were tested, so a seed at
  // x = 10 was rejected when located in cell 10 and kept when located in cell 9.)
  Tensor nan = Prolate(Vector3::UnitY());
  nan(0, 0) = NAN;
  const dti::TensorGrid g = SmallGrid({ { 21, 21, 3 } }, [&](int i, int j, int) {
    return i == 11 && j == 10 ? nan : Prolate(Vector3::UnitY());
  });
  for (Integrator m : kAll)
  {
    dti::FiberBuffer a, b;
    const dti::FiberResult ra = TrackOne(g, Params(m, 0.3), Vector3(10, 10, 1), a);
    const dti::FiberResult rb = TrackOne(g, Params(m, 0.3), Vector3(10 - 1e-9, 10, 1), b);
    ASSERT_TRUE(ra.kept) << dti::TerminationName(ra.rejection);
    ASSERT_TRUE(rb.kept);
    EXPECT_EQ(ra.pointCount, rb.pointCount);
    ExpectFinite(a);
    // Moving towards the NaN voxel gives it weight: the seed is then invalid.
    EXPECT_EQ(TrackOne(g, Params(m, 0.3), Vector3(10 + 1e-6, 10, 1), b).rejection,
      Termination::InvalidTensor);
  }
}

TEST(TrackingStopping, RoundingIsNotNegativityEvenAtToleranceZero)
{
  // NegativeEigenvalueTolerance 0 is floored at the measures' rounding bound (DTIMeasures.h):
  // l3 = -1e-19 next to l1 = 1.7e-3 (6e-17 relative, a solver's rounding of 0) is tracked
  // through; l3 = -1e-9 (6e-7 relative) is invalid.
  for (const double l3 : { -1e-19, -1e-9 })
  {
    const dti::TensorGrid g = SmallGrid({ { 21, 3, 3 } }, [l3](int, int, int) {
      Tensor d = Tensor::Zero();
      d.diagonal() << 1.7e-3, 0.3e-3, l3;
      return d;
    });
    dti::TrackingParameters tp = Params(Integrator::RungeKutta4, 0.3);
    tp.negativeTolerance = 0.0;
    dti::FiberBuffer b;
    const dti::FiberResult r = TrackOne(g, tp, Vector3(8, 1, 1), b);
    if (l3 > -1e-12)
    {
      ASSERT_TRUE(r.kept) << dti::TerminationName(r.rejection);
      EXPECT_EQ(r.endReason, Termination::LeftVolume);
    }
    else
    {
      EXPECT_EQ(r.rejection, Termination::InvalidTensor);
    }
  }
}

TEST(TrackingStopping, TensorScaleDoesNotMatter)
{
  const dti::phantom::Parameters p = CircleParameters({ { 32, 32, 3 } });
  std::vector<double> reference;
  for (double scale : { 1.0, 1e-3, 1e-9, 1e3 / 1.7 })
  {
    const dti::TensorGrid g = GridOf(p, scale / 1e-3);
    dti::FiberBuffer b;
    dti::TrackingParameters tp = Params(Integrator::RungeKutta4, 0.5);
    tp.maximumLength = 30.0;
    const dti::FiberResult r = TrackOne(g, tp, Vector3(7.3, 1.1, 0.2), b);
    ASSERT_TRUE(r.kept);
    if (reference.empty())
      reference = b.points;
    ASSERT_EQ(b.points.size(), reference.size()) << scale;
    for (std::size_t i = 0; i < reference.size(); ++i)
      EXPECT_NEAR(b.points[i], reference[i], 1e-9) << scale;
  }
}

TEST(TrackingStopping, SeedsOutsideOnTheBoundaryAndOnCorners)
{
  const dti::phantom::Parameters p = CircleParameters({ { 16, 16, 4 } });
  const dti::TensorGrid g = GridOf(p);
  const Vector3 lo = g.IndexToWorld(Vector3(0, 0, 0));
  const Vector3 hi = g.IndexToWorld(Vector3(15, 15, 3));
  dti::FiberBuffer b;
  const dti::TrackingParameters tp = Params(Integrator::RungeKutta4, 0.5);
  for (const Vector3& outside : { Vector3(lo.x() - 0.01, 0.0, 0.0), Vector3(0.0, hi.y() + 1, 0.0),
         Vector3(3, 3, hi.z() + 1e-3), Vector3(NAN, 0, 0), Vector3(INFINITY, 0, 0) })
  {
    const dti::FiberResult r = TrackOne(g, tp, outside, b);
    EXPECT_FALSE(r.kept);
    EXPECT_EQ(r.rejection, Termination::LeftVolume);
    EXPECT_EQ(b.PointCount(), 0u);
  }
  // On the boundary x = max, at y = 0: e1 = +y, tangent to the face; the circle curves back in.
  dti::FiberResult r = TrackOne(g, tp, Vector3(hi.x(), 0.0, 0.0), b);
  EXPECT_TRUE(r.kept);
  ExpectFinite(b);
  // On the face z = max (the circle stays in that face) and on voxel corners.
  r = TrackOne(g, tp, Vector3(4.5, 0.5, hi.z()), b);
  ASSERT_TRUE(r.kept);
  for (std::size_t i = 0; i < b.PointCount(); ++i)
    EXPECT_NEAR(PointOf(b, i).z(), hi.z(), 1e-9);
  for (int n = 0; n < 8; ++n)
  {
    const Vector3 corner = g.IndexToWorld(Vector3(3 + (n & 1), 4 + ((n >> 1) & 1), 1 + (n >> 2)));
    r = TrackOne(g, tp, corner, b);
    EXPECT_TRUE(r.kept);
    ExpectFinite(b);
  }
}

TEST(TrackingStopping, OneVoxelThickImage)
{
  const dti::phantom::Parameters p = CircleParameters({ { 32, 32, 1 } });
  const dti::TensorGrid g = GridOf(p);
  for (Integrator m : kAll)
  {
    dti::FiberBuffer b;
    dti::TrackingParameters tp = Params(m, 0.5);
    tp.maximumLength = 40.0;
    const dti::FiberResult r = TrackOne(g, tp, Vector3(8, 0, 0), b);
    ASSERT_TRUE(r.kept);
    EXPECT_EQ(r.endReason, Termination::MaximumLength);
    for (std::size_t i = 0; i < b.PointCount(); ++i)
    {
      EXPECT_EQ(PointOf(b, i).z(), 0.0);
      // Euler drifts outwards by about length * h / (2 r) = 1.25 mm here.
      EXPECT_LT(CircleDistance(PointOf(b, i), 8.0, 0.0), m == Integrator::Euler ? 1.5 : 0.05);
    }
    // Leaving the slab (half a voxel above or below) is leaving the volume.
    EXPECT_EQ(TrackOne(g, tp, Vector3(8, 0, 0.6), b).rejection, Termination::LeftVolume);
  }
}

TEST(TrackingStopping, ManySeedsReuseOneBuffer)
{
  // A million seeds, most in the isotropic core or outside: the buffer holds only the kept
  // fibers (memory linear in the output), the run is fast, every result is defined.
  const dti::phantom::Parameters p = CircleParameters({ { 16, 16, 2 } });
  const dti::TensorGrid g = GridOf(p);
  dti::TrackingParameters tp = Params(Integrator::Euler, 0.5);
  tp.maximumLength = 0.5;
  tp.recordTensors = tp.recordFA = false;
  const dti::Tracker<dti::TensorGrid> tracker(g, tp);
  dti::FiberBuffer b;
  std::size_t kept = 0, outside = 0, points = 0;
  for (int n = 0; n < 1000000; ++n)
  {
    // Seeds on a line through the whole box and beyond it.
    const Vector3 seed(-10.0 + 20.0 * n / 1e6, 0.3, 0.0);
    const dti::FiberResult r = tracker.Track(seed, b);
    kept += r.kept ? 1 : 0;
    outside += r.rejection == Termination::LeftVolume ? 1 : 0;
    if (r.kept)
    {
      ASSERT_GE(r.pointCount, 2u);
      ASSERT_LE(r.pointCount, 3u);
    }
    points += r.pointCount;
  }
  EXPECT_EQ(b.PointCount(), points);
  EXPECT_GT(kept, 500000u);
  EXPECT_GT(outside, 200000u);
}
