// TestTrackingRegions.cxx: regions of interest given to the tracker (TrackingParameters::regions)
// keep exactly the fibers that dti::Select keeps from the tracking without regions, with the
// same points to the bit, for every integrator, in double and in float (the VTK filter's
// single-precision output); a fiber that meets an exclude region stops being traced there
// (fewer steps); the rejected seeds say why (ExcludeRegion, MissedRegion).
#include "DTIRegion.h"
#include "TrackingTestFields.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

namespace
{
using dti::Integrator;
using dti::Region;
using dti::RegionSet;
using dti::Termination;
using dti::Vector3;
using namespace dtitest;

std::vector<Vector3> SliceSeeds(const dti::phantom::Parameters& p)
{
  std::vector<Vector3> seeds;
  const std::array<double, 3> o = dti::phantom::Origin(p);
  const int k = p.dimensions[2] / 2;
  for (int j = 0; j < p.dimensions[1]; j += 2)
    for (int i = 0; i < p.dimensions[0]; i += 2)
      seeds.emplace_back(o[0] + i * p.spacing[0] + 0.25, o[1] + j * p.spacing[1] + 0.25,
        o[2] + k * p.spacing[2]);
  return seeds;
}

std::vector<float> AsFloat(const double* x, std::size_t n)
{
  return std::vector<float>(x, x + n);
}

struct Tally
{
  long kept = 0, excluded = 0, missed = 0, steps = 0;
};

// Tracks every seed with `regions` and without; every fiber kept with regions must be the
// fiber kept without them, bit for bit, exactly when Select keeps that one.
void ExpectSameAsSelection(const dti::TensorGrid& grid, dti::TrackingParameters p,
  const RegionSet& regions, const std::vector<Vector3>& seeds, bool asFloat, Tally& t)
{
  dti::FiberBuffer with, without;
  dti::TrackingParameters q = p;
  q.regions = &regions;
  q.regionsOnFloatPoints = asFloat;
  const dti::Tracker<dti::TensorGrid> plain(grid, p), withRegions(grid, q);
  for (const Vector3& seed : seeds)
  {
    with.Clear();
    without.Clear();
    const dti::FiberResult a = withRegions.Track(seed, with);
    const dti::FiberResult b = plain.Track(seed, without);
    t.steps += a.steps;
    bool selected = false;
    if (b.kept)
    {
      const double* x = without.points.data() + 3 * b.firstPoint;
      selected = asFloat ? dti::Select(regions, AsFloat(x, 3 * b.pointCount).data(), b.pointCount)
                         : dti::Select(regions, x, b.pointCount);
    }
    ASSERT_EQ(a.kept, selected) << "seed " << seed.transpose();
    if (a.kept)
    {
      ++t.kept;
      ASSERT_EQ(a.pointCount, b.pointCount);
      ASSERT_EQ(0, std::memcmp(with.points.data(), without.points.data(),
                     3 * a.pointCount * sizeof(double)));
      EXPECT_EQ(a.startReason, b.startReason);
      EXPECT_EQ(a.endReason, b.endReason);
    }
    else if (a.rejection == Termination::ExcludeRegion)
    {
      ++t.excluded;
      EXPECT_LE(a.steps, b.steps); // stopped where it entered
    }
    else if (a.rejection == Termination::MissedRegion)
    {
      ++t.missed;
      EXPECT_EQ(a.steps, b.steps); // traced to its end, then dropped
    }
    if (b.kept && !selected)
      EXPECT_TRUE(a.rejection == Termination::ExcludeRegion ||
        a.rejection == Termination::MissedRegion);
    if (!b.kept && !b.tooShort)
      EXPECT_EQ(a.rejection, b.rejection); // the seed's own tests: regions play no part
  }
}

class TrackingRegions : public ::testing::TestWithParam<Integrator>
{
};

std::string IntegratorName(const ::testing::TestParamInfo<Integrator>& info)
{
  static const char* const names[] = { "Euler", "RK2", "RK4", "RK45" };
  return names[static_cast<int>(info.param)];
}

TEST_P(TrackingRegions, SameFibersAsTrackingThenSelecting)
{
  dti::phantom::Parameters phantom = CircleParameters({ { 40, 40, 6 } });
  const dti::TensorGrid grid = GridOf(phantom);
  dti::TrackingParameters p;
  p.integrator = GetParam();
  p.stepSize = 0.7;
  p.maximumLength = 60.0;
  const std::vector<Vector3> seeds = SliceSeeds(phantom);
  // A box on one side of the circles, a thin plane across them, a sphere to exclude.
  const std::array<double, 3> o = dti::phantom::Origin(phantom);
  const Vector3 c(o[0] + 19.5, o[1] + 19.5, o[2] + 2.5);
  RegionSet include, exclude, both, ends;
  include.include.push_back(Region::Box(c + Vector3(8, -3, -10), c + Vector3(14, 3, 10)));
  exclude.exclude.push_back(Region::Sphere(c + Vector3(0, 10, 0), 4.0));
  both.include.push_back(Region::Plane(c, Vector3(1, 0.2, 0)));
  both.exclude = exclude.exclude;
  ends.end.push_back(Region::Box(c + Vector3(-20, -20, -10), c + Vector3(0, 20, 10)));
  for (bool asFloat : { false, true })
  {
    Tally a, b, d, e;
    ExpectSameAsSelection(grid, p, include, seeds, asFloat, a);
    ExpectSameAsSelection(grid, p, exclude, seeds, asFloat, b);
    ExpectSameAsSelection(grid, p, both, seeds, asFloat, d);
    ExpectSameAsSelection(grid, p, ends, seeds, asFloat, e);
    // Each set of regions keeps some fibers and rejects some: the test is not vacuous.
    EXPECT_GT(a.kept, 10);
    EXPECT_GT(a.missed, 10);
    EXPECT_GT(b.kept, 10);
    EXPECT_GT(b.excluded, 10);
    EXPECT_GT(d.kept, 5);
    EXPECT_GT(d.excluded + d.missed, 10);
    EXPECT_GT(e.kept, 5);
    EXPECT_GT(e.missed, 5);
  }
}

INSTANTIATE_TEST_SUITE_P(AllIntegrators, TrackingRegions,
  ::testing::Values(Integrator::Euler, Integrator::RungeKutta2, Integrator::RungeKutta4,
    Integrator::RungeKutta45),
  IntegratorName);

TEST(TrackingRegions, ExcludeStopsTracingEarly)
{
  dti::phantom::Parameters phantom = CircleParameters({ { 40, 40, 6 } });
  const dti::TensorGrid grid = GridOf(phantom);
  dti::TrackingParameters p;
  p.maximumLength = 500.0;
  const std::vector<Vector3> seeds = SliceSeeds(phantom);
  // Everything: every fiber meets this box, at its first segment.
  RegionSet all;
  all.exclude.push_back(Region::Box(Vector3(-1e3, -1e3, -1e3), Vector3(1e3, 1e3, 1e3)));
  dti::TrackingParameters q = p;
  q.regions = &all;
  const dti::Tracker<dti::TensorGrid> plain(grid, p), withRegions(grid, q);
  long stepsWith = 0, stepsWithout = 0, kept = 0;
  dti::FiberBuffer buffer;
  for (const Vector3& seed : seeds)
  {
    buffer.Clear();
    const dti::FiberResult a = withRegions.Track(seed, buffer);
    kept += a.kept;
    stepsWith += a.steps;
    buffer.Clear();
    stepsWithout += plain.Track(seed, buffer).steps;
  }
  EXPECT_EQ(kept, 0);
  EXPECT_GT(stepsWithout, 100 * seeds.size() / 2);
  EXPECT_LE(stepsWith, 2 * static_cast<long>(seeds.size())); // one step per half at most
}

TEST(TrackingRegions, NoRegionsIsNoRegions)
{
  RegionSet none;
  dti::phantom::Parameters phantom = CircleParameters({ { 24, 24, 4 } });
  const dti::TensorGrid grid = GridOf(phantom);
  dti::TrackingParameters p;
  Tally t;
  ExpectSameAsSelection(grid, p, none, SliceSeeds(phantom), true, t);
  EXPECT_GT(t.kept, 10);
  EXPECT_EQ(t.excluded + t.missed, 0);
}
} // namespace
