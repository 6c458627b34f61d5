// TestTrackingIntegrators.cxx: convergence orders of the integrators on closed-form fields
// (integration error alone: no grid), the adaptive method's error control, the grid's
// interpolation error under refinement, and the layout of one fiber (order, arc length, both
// halves from the seed's own e1).
#include "TrackingTestFields.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

namespace
{
using dti::Integrator;
using dti::Termination;
using dti::Vector3;
using namespace dtitest;

dti::TrackingParameters ForwardOnly(Integrator m, double h, double length)
{
  dti::TrackingParameters p;
  p.integrator = m;
  p.stepSize = h;
  p.maximumLength = length;
  p.maximumSteps = 10000000;
  p.maximumAngle = 90.0;
  p.threshold = 0.1;
  p.backward = false;
  p.minimumStepSize = 1e-6;
  p.maximumStepSize = 4.0;
  return p;
}

// End point of a forward trace of arc length `length` from `seed`.
template <class Field>
Vector3 EndOf(const Field& f, const dti::TrackingParameters& p, const Vector3& seed,
  dti::FiberResult* result = nullptr)
{
  dti::FiberBuffer b;
  dti::Tracker<Field> tracker(f, p);
  const dti::FiberResult r = tracker.Track(seed, b);
  EXPECT_TRUE(r.kept);
  EXPECT_EQ(r.endReason, Termination::MaximumLength);
  EXPECT_NEAR(r.length, p.maximumLength, 1e-12);
  if (result)
    *result = r;
  return PointOf(b, b.PointCount() - 1);
}

struct Case
{
  const char* name;
  dti::phantom::Parameters p;
  double r0;
  Vector3 (*exact)(const dti::phantom::Parameters&, double r0, double s);
};

Vector3 CircleAt(const dti::phantom::Parameters&, double r0, double s)
{
  return Vector3(r0 * std::cos(s / r0), r0 * std::sin(s / r0), 0.0);
}

Vector3 HelixAt(const dti::phantom::Parameters& p, double r0, double s)
{
  const double c = p.helixPitch / (2.0 * kPi);
  const double t = s / std::hypot(r0, c);
  return Vector3(r0 * std::cos(t), r0 * std::sin(t), c * t);
}

std::vector<Case> Cases()
{
  dti::phantom::Parameters circles = CircleParameters({ { 64, 64, 8 } });
  dti::phantom::Parameters helix = circles;
  helix.pattern = dti::phantom::Pattern::Helix;
  helix.dimensions = { { 64, 64, 64 } };
  return { { "circle", circles, 8.0, CircleAt }, { "helix", helix, 8.0, HelixAt } };
}

double ObservedOrder(double coarse, double fine)
{
  return std::log2(coarse / fine);
}
} // namespace

TEST(TrackingIntegrators, ConvergenceOrdersOnExactFields)
{
  const double length = 16.0;
  struct Expect
  {
    Integrator m;
    double order;
    std::vector<double> steps;
  };
  const Expect expects[] = { { Integrator::Euler, 1.0, { 0.4, 0.2, 0.1, 0.05 } },
    { Integrator::RungeKutta2, 2.0, { 0.8, 0.4, 0.2, 0.1 } },
    { Integrator::RungeKutta4, 4.0, { 1.6, 0.8, 0.4, 0.2 } } };
  for (const Case& c : Cases())
  {
    const dti::AnalyticTensorField f = AnalyticOf(c.p);
    const Vector3 seed = c.exact(c.p, c.r0, 0.0);
    for (const Expect& e : expects)
    {
      std::vector<double> errors;
      for (double h : e.steps)
      {
        const Vector3 end = EndOf(f, ForwardOnly(e.m, h, length), seed);
        errors.push_back((end - c.exact(c.p, c.r0, length)).norm());
      }
      for (std::size_t i = 1; i < errors.size(); ++i)
      {
        const double order = ObservedOrder(errors[i - 1], errors[i]);
        std::printf("%s %d h=%g error %.3e order %.3f\n", c.name, static_cast<int>(e.m),
          e.steps[i], errors[i], order);
        EXPECT_NEAR(order, e.order, 0.15 * e.order) << c.name << " method " << int(e.m);
      }
    }
  }
}

TEST(TrackingIntegrators, StraightFieldIsExactForEveryMethod)
{
  dti::phantom::Parameters p = CircleParameters({ { 32, 32, 32 } });
  p.pattern = dti::phantom::Pattern::ObliqueBundle;
  const dti::AnalyticTensorField f = AnalyticOf(p);
  const Vector3 axis = Vector3(1, 2, 3).normalized();
  for (Integrator m : { Integrator::Euler, Integrator::RungeKutta2, Integrator::RungeKutta4,
         Integrator::RungeKutta45 })
  {
    const Vector3 end = EndOf(f, ForwardOnly(m, 0.7, 10.0), Vector3::Zero());
    EXPECT_LT((end - 10.0 * axis).norm(), 1e-12) << int(m);
  }
}

TEST(TrackingIntegrators, AdaptiveErrorFollowsTolerance)
{
  for (const Case& c : Cases())
  {
    const dti::AnalyticTensorField f = AnalyticOf(c.p);
    const Vector3 seed = c.exact(c.p, c.r0, 0.0);
    double previous = 1e300;
    long previousSteps = 0;
    for (double tol : { 1e-3, 1e-5, 1e-7, 1e-9 })
    {
      dti::TrackingParameters p = ForwardOnly(Integrator::RungeKutta45, 0.5, 16.0);
      p.tolerance = tol;
      dti::FiberResult r;
      const Vector3 end = EndOf(f, p, seed, &r);
      const double error = (end - c.exact(c.p, c.r0, 16.0)).norm();
      std::printf("%s tol %.0e error %.3e steps %ld rejected %ld max estimate %.2e\n", c.name,
        tol, error, r.steps, r.rejectedSteps, r.errorMax);
      // Global error within a modest multiple of the per-step tolerance times the steps.
      EXPECT_LT(error, 2.0 * tol * r.steps + 1e-12) << c.name << " tol " << tol;
      EXPECT_LE(r.errorMax, tol * (1 + 1e-12));
      EXPECT_LT(error, previous);
      EXPECT_GT(r.steps, previousSteps);
      previous = error;
      previousSteps = r.steps;
    }
  }
}

TEST(TrackingIntegrators, GridInterpolationErrorShrinksWithRefinement)
{
  // Same circle (radius 8 mm), grids of 2, 1, 0.5 mm: the interpolation error is second order.
  std::vector<double> errors;
  for (double s : { 2.0, 1.0, 0.5 })
  {
    const int n = static_cast<int>(std::lround(40.0 / s)) + 1;
    const dti::phantom::Parameters p = CircleParameters({ { n, n, 3 } }, { { s, s, s } });
    const dti::TensorGrid grid = GridOf(p);
    dti::FiberBuffer b;
    dti::Tracker<dti::TensorGrid> tracker(grid, ForwardOnly(Integrator::RungeKutta4, 0.1, 40.0));
    const dti::FiberResult r = tracker.Track(Vector3(8.0, 0.0, 0.0), b);
    ASSERT_TRUE(r.kept);
    double worst = 0.0;
    for (std::size_t i = 0; i < b.PointCount(); ++i)
      worst = std::max(worst, CircleDistance(PointOf(b, i), 8.0, 0.0));
    std::printf("grid %.1f mm: max distance to the circle %.3e mm\n", s, worst);
    errors.push_back(worst);
  }
  EXPECT_GT(ObservedOrder(errors[0], errors[1]), 1.5);
  EXPECT_GT(ObservedOrder(errors[1], errors[2]), 1.5);
  EXPECT_LT(errors[1], 0.05);
}

TEST(TrackingIntegrators, FiberRunsEndToEndThroughTheSeed)
{
  // Euler on the circle: the seed's neighbours are seed -+ h e1(seed) exactly (both halves
  // start from the seed's own e1, not from the other half's last direction), the polyline runs
  // from the backward end to the forward end, arc length increases by h per point.
  const dti::phantom::Parameters p = CircleParameters();
  const dti::AnalyticTensorField f = AnalyticOf(p);
  for (Integrator m : { Integrator::Euler, Integrator::RungeKutta2, Integrator::RungeKutta4,
         Integrator::RungeKutta45 })
  {
    dti::TrackingParameters tp = ForwardOnly(m, 0.5, 10.0);
    tp.backward = true;
    tp.recordTensors = tp.recordFA = true;
    dti::FiberBuffer b;
    const dti::FiberResult r = dti::Tracker<dti::AnalyticTensorField>(f, tp).Track(Vector3(5, 0, 0), b);
    ASSERT_TRUE(r.kept);
    EXPECT_EQ(r.startReason, Termination::MaximumLength);
    EXPECT_EQ(r.endReason, Termination::MaximumLength);
    EXPECT_NEAR(r.length, 20.0, 1e-12);
    EXPECT_EQ(b.tensors.size(), 6 * b.PointCount());
    EXPECT_EQ(b.fa.size(), b.PointCount());
    std::size_t seedIndex = b.PointCount();
    for (std::size_t i = 0; i < b.PointCount(); ++i)
    {
      if (PointOf(b, i) == Vector3(5, 0, 0))
        seedIndex = i;
      if (i > 0)
      {
        EXPECT_GT(b.arcLength[i], b.arcLength[i - 1]);
        // The polyline turns counter-clockwise around z from start to end.
        EXPECT_GT(PointOf(b, i - 1).cross(PointOf(b, i)).z(), 0.0);
      }
    }
    ASSERT_LT(seedIndex, b.PointCount());
    EXPECT_NEAR(b.arcLength[seedIndex], 10.0, 1e-12);
    EXPECT_EQ(b.arcLength.front(), 0.0);
    EXPECT_NEAR(b.arcLength.back(), 20.0, 1e-12);
    if (m == Integrator::Euler)
    {
      EXPECT_EQ(b.PointCount(), 41u);
      EXPECT_LT((PointOf(b, seedIndex + 1) - Vector3(5, 0.5, 0)).norm(), 1e-15);
      EXPECT_LT((PointOf(b, seedIndex - 1) - Vector3(5, -0.5, 0)).norm(), 1e-15);
    }
  }
}
