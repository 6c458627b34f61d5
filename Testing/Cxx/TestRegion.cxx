// TestRegion.cxx: the shapes of DTIRegion.h (box, sphere, plane, cylinder), each plain and
// transformed, against a brute-force reference on thousands of random segments; the thin
// regions a 2 mm step jumps over; NaN and infinite points; Problem().
#include "DTIRegion.h"
#include "RegionTestUtilities.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace
{
using dti::Region;
using dti::RegionSet;
using dti::RegionShape;
using dti::Vector3;
using namespace dtitest;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Region RandomShape(std::mt19937_64& rng, RegionShape shape)
{
  switch (shape)
  {
    case RegionShape::Box:
    {
      const Vector3 lo = UniformPoint(rng, -1.5, 0.0);
      return Region::Box(lo, lo + UniformPoint(rng, 0.05, 3.0));
    }
    case RegionShape::Sphere:
      return Region::Sphere(UniformPoint(rng, -1.0, 1.0), Uniform(rng, 0.05, 2.0));
    case RegionShape::Plane:
      return Region::Plane(UniformPoint(rng, -1.0, 1.0), UniformPoint(rng, -1.0, 1.0));
    default:
      return Region::Cylinder(
        UniformPoint(rng, -1.0, 1.0), UniformPoint(rng, -1.0, 1.0), Uniform(rng, 0.05, 1.0));
  }
}

// The plane itself, sampled: a sample on it, or samples on both sides of it.
bool SampledPlaneCrossing(const Region& plane, const Vector3& a, const Vector3& b, int n)
{
  Region flipped = plane;
  flipped.normal = -plane.normal;
  bool above = false, below = false;
  for (int i = 0; i <= n; ++i)
  {
    const Vector3 p = i == n ? b : Vector3(a + (double(i) / n) * (b - a));
    above = above || plane.Contains(p);
    below = below || flipped.Contains(p);
  }
  return above && below;
}

// Meets() of `shape` against BruteForce() on 20 regions x 300 segments; every decided verdict
// must agree, few may be undecided, and both answers must occur often.
void CheckAgainstBruteForce(RegionShape shape, bool transformed, std::uint64_t seed)
{
  std::mt19937_64 rng(seed);
  int met = 0, missed = 0, undecided = 0, total = 0;
  for (int s = 0; s < 20; ++s)
  {
    Region r = RandomShape(rng, shape);
    if (transformed)
      r.worldToLocal = RandomAffine(rng);
    ASSERT_EQ(r.Problem(), "");
    for (int i = 0; i < 300; ++i, ++total)
    {
      Vector3 a, b;
      RandomSegment(rng, a, b);
      const bool meets = r.Meets(a, b);
      ASSERT_EQ(meets, r.Meets(b, a)) << "not symmetric, segment " << i;
      Verdict verdict;
      if (shape == RegionShape::Plane)
        verdict = SampledPlaneCrossing(r, a, b, 200) ? Verdict::Definitely : Verdict::Never;
      else
        verdict = BruteForce(r, a, b, 2000);
      if (verdict == Verdict::Undecided)
      {
        ++undecided;
        continue;
      }
      ASSERT_EQ(meets, verdict == Verdict::Definitely)
        << "region " << s << " segment " << i << " a " << a.transpose() << " b "
        << b.transpose();
      (meets ? met : missed) += 1;
    }
  }
  EXPECT_LT(undecided, total / 50);
  EXPECT_GT(met, total / 20);
  EXPECT_GT(missed, total / 10);
}

TEST(Region, BoxAgainstBruteForce)
{
  CheckAgainstBruteForce(RegionShape::Box, false, 1);
  CheckAgainstBruteForce(RegionShape::Box, true, 2);
}

TEST(Region, SphereAgainstBruteForce)
{
  CheckAgainstBruteForce(RegionShape::Sphere, false, 3);
  CheckAgainstBruteForce(RegionShape::Sphere, true, 4);
}

TEST(Region, PlaneAgainstBruteForce)
{
  CheckAgainstBruteForce(RegionShape::Plane, false, 5);
  CheckAgainstBruteForce(RegionShape::Plane, true, 6);
}

TEST(Region, CylinderAgainstBruteForce)
{
  CheckAgainstBruteForce(RegionShape::Cylinder, false, 7);
  CheckAgainstBruteForce(RegionShape::Cylinder, true, 8);
}

TEST(Region, ContainsFollowsEachShapesFormula)
{
  const Region box = Region::Box(Vector3(0, 0, 0), Vector3(1, 2, 3));
  EXPECT_TRUE(box.Contains(Vector3(1, 2, 3))); // closed
  EXPECT_TRUE(box.Contains(Vector3(0.5, 1, 0)));
  EXPECT_FALSE(box.Contains(Vector3(0.5, 2.0000001, 1)));
  const Region sphere = Region::Sphere(Vector3(1, 1, 1), 2);
  EXPECT_TRUE(sphere.Contains(Vector3(3, 1, 1)));
  EXPECT_FALSE(sphere.Contains(Vector3(3, 1.01, 1)));
  const Region plane = Region::Plane(Vector3(0, 0, 5), Vector3(0, 0, -2));
  EXPECT_TRUE(plane.Contains(Vector3(9, 9, 5)));
  EXPECT_TRUE(plane.Contains(Vector3(9, 9, -5)));
  EXPECT_FALSE(plane.Contains(Vector3(0, 0, 5.001)));
  const Region cylinder = Region::Cylinder(Vector3(0, 0, 0), Vector3(1, 1, 0), 1);
  EXPECT_TRUE(cylinder.Contains(Vector3(1000, 1000, 1))); // unbounded along its axis
  EXPECT_FALSE(cylinder.Contains(Vector3(1, -1, 0)));     // sqrt(2) off the axis
}

TEST(Region, TransformIsAppliedBeforeTheShape)
{
  // A unit box seen through x -> 2 (x - (10, 0, 0)): world [10, 10.5] in x.
  Region box = Region::Box(Vector3(0, 0, 0), Vector3(1, 1, 1));
  box.worldToLocal.linear = 2 * Eigen::Matrix3d::Identity();
  box.worldToLocal.translation = Vector3(-20, 0, 0);
  EXPECT_TRUE(box.Contains(Vector3(10.4, 0.4, 0.4)));
  EXPECT_FALSE(box.Contains(Vector3(10.6, 0.4, 0.4)));
  EXPECT_FALSE(box.Contains(Vector3(0.4, 0.4, 0.4)));
  EXPECT_TRUE(box.Meets(Vector3(9, 0.2, 0.2), Vector3(11, 0.2, 0.2)));
}

// A fiber along x with 2 mm steps: vertices at -10, -8, ..., 10; nothing thin lies on them.
std::vector<double> SteppedFiber(double y = 0.25, double z = 0.25)
{
  std::vector<double> xyz;
  for (int i = -5; i <= 5; ++i)
    xyz.insert(xyz.end(), { 2.0 * i, y, z });
  return xyz;
}

TEST(Region, TwoMillimetreStepsMeetAThinBoxAndAPlane)
{
  const std::vector<double> fiber = SteppedFiber();
  const std::size_t n = fiber.size() / 3;
  RegionSet thinBox;
  thinBox.include.push_back(Region::Box(Vector3(0.95, -1, -1), Vector3(1.05, 1, 1)));
  for (std::size_t i = 0; i < n; ++i)
    ASSERT_FALSE(thinBox.include[0].Contains(Vector3(fiber[3 * i], 0.25, 0.25)));
  EXPECT_TRUE(dti::Select(thinBox, fiber.data(), n));
  RegionSet planes;
  planes.include.push_back(Region::Plane(Vector3(1, 0, 0), Vector3(1, 0, 0)));
  planes.include.push_back(Region::Plane(Vector3(0, 0, 0), Vector3(1, 1, 0.3))); // oblique
  EXPECT_TRUE(dti::Select(planes, fiber.data(), n));
  RegionSet excluded;
  excluded.exclude = planes.include;
  EXPECT_FALSE(dti::Select(excluded, fiber.data(), n));
  // Stopping one step short of the thin box: missed.
  EXPECT_FALSE(dti::Select(thinBox, fiber.data(), 5)); // vertices -10 .. -2
  RegionSet farPlane;
  farPlane.include.push_back(Region::Plane(Vector3(11, 0, 0), Vector3(1, 0, 0)));
  EXPECT_FALSE(dti::Select(farPlane, fiber.data(), n));
}

TEST(Region, PlaneRegionsForEndsAreHalfSpaces)
{
  const std::vector<double> fiber = SteppedFiber(); // ends at x = -10 and x = 10
  const std::size_t n = fiber.size() / 3;
  RegionSet ends;
  ends.end.push_back(Region::Plane(Vector3(9, 0, 0), Vector3(1, 0, 0)));
  EXPECT_TRUE(dti::Select(ends, fiber.data(), n));
  ends.end[0] = Region::Plane(Vector3(11, 0, 0), Vector3(1, 0, 0));
  EXPECT_FALSE(dti::Select(ends, fiber.data(), n));
  // An end box around an inner vertex only: not an end.
  ends.end[0] = Region::Box(Vector3(-0.5, -1, -1), Vector3(0.5, 1, 1));
  EXPECT_FALSE(dti::Select(ends, fiber.data(), n));
}

TEST(Region, NaNAndInfinitePointsMeetNothing)
{
  const Vector3 nan(kNaN, 0, 0), inf(0, kInf, 0), inside(0.5, 0.5, 0.5);
  for (const Region& r : { Region::Box(Vector3(0, 0, 0), Vector3(1, 1, 1)),
         Region::Sphere(Vector3(0.5, 0.5, 0.5), 10), Region::Plane(inside, Vector3(0, 1, 0)),
         Region::Cylinder(inside, Vector3(0, 1, 0), 10) })
  {
    EXPECT_FALSE(r.Contains(nan));
    EXPECT_FALSE(r.Contains(inf));
    EXPECT_FALSE(r.Meets(nan, inside));
    EXPECT_FALSE(r.Meets(inside, inf));
    EXPECT_FALSE(r.Meets(nan, nan));
    RegionSet set;
    set.include.push_back(r);
    const double fiber[] = { kNaN, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, kInf, 0.5 };
    EXPECT_FALSE(dti::Select(set, fiber, 3)); // each segment has a non-finite end
    EXPECT_FALSE(dti::Select(set, fiber, 1));
    EXPECT_TRUE(dti::Select(set, fiber + 3, 1)); // the finite point alone
    const float floats[] = { 0.5f, 0.5f, 0.5f, std::nanf(""), 0.5f, 0.5f };
    EXPECT_FALSE(dti::Select(set, floats, 2));
  }
  // A NaN first point does not hide an end region that holds the last point.
  RegionSet ends;
  ends.end.push_back(Region::Sphere(Vector3(0, 0, 0), 1));
  const double fiber[] = { kNaN, kNaN, kNaN, 5, 5, 5, 0, 0, 0.5 };
  EXPECT_TRUE(dti::Select(ends, fiber, 3));
  EXPECT_FALSE(dti::Select(ends, fiber, 2));
}

TEST(Region, DegenerateSegmentsAreTheirPoint)
{
  std::mt19937_64 rng(11);
  for (RegionShape shape : { RegionShape::Box, RegionShape::Sphere, RegionShape::Cylinder })
    for (int i = 0; i < 2000; ++i)
    {
      Region r = RandomShape(rng, shape);
      r.worldToLocal = RandomAffine(rng);
      const Vector3 p = UniformPoint(rng, -3, 3);
      ASSERT_EQ(r.Meets(p, p), r.Contains(p));
    }
  const Region plane = Region::Plane(Vector3(0, 0, 1), Vector3(0, 0, 1));
  EXPECT_TRUE(plane.Meets(Vector3(3, 4, 1), Vector3(3, 4, 1)));
  EXPECT_FALSE(plane.Meets(Vector3(3, 4, 2), Vector3(3, 4, 2)));
}

TEST(Region, EmptySetsAndEmptyFibers)
{
  const double point[] = { 1, 2, 3 };
  RegionSet none;
  EXPECT_TRUE(none.Empty());
  EXPECT_TRUE(dti::Select(none, point, 1));
  EXPECT_TRUE(dti::Select(none, point, 0));
  RegionSet exclude;
  exclude.exclude.push_back(Region::Sphere(Vector3(0, 0, 0), 1));
  EXPECT_TRUE(dti::Select(exclude, point, 0));
  RegionSet include;
  include.include.push_back(Region::Sphere(Vector3(0, 0, 0), 100));
  EXPECT_FALSE(dti::Select(include, point, 0));
  EXPECT_TRUE(dti::Select(include, point, 1));
}

TEST(Region, ProblemsNameWhatIsWrong)
{
  EXPECT_EQ(Region::Box(Vector3(0, 0, 0), Vector3(0, 0, 0)).Problem(), "");
  EXPECT_NE(Region::Box(Vector3(1, 0, 0), Vector3(0, 1, 1)).Problem().find("lower bound"),
    std::string::npos);
  EXPECT_NE(Region::Sphere(Vector3(0, 0, 0), -1).Problem().find("radius"), std::string::npos);
  EXPECT_NE(Region::Sphere(Vector3(0, 0, 0), kNaN).Problem(), "");
  EXPECT_NE(Region::Plane(Vector3(0, 0, 0), Vector3(0, 0, 0)).Problem().find("normal"),
    std::string::npos);
  EXPECT_NE(Region::Cylinder(Vector3(0, 0, 0), Vector3(0, 0, 0), 1).Problem().find("axis"),
    std::string::npos);
  Region singular = Region::Sphere(Vector3(0, 0, 0), 1);
  singular.worldToLocal.linear(2, 2) = 0;
  EXPECT_NE(singular.Problem().find("singular"), std::string::npos);
  Region nanMap = Region::Sphere(Vector3(0, 0, 0), 1);
  nanMap.worldToLocal.translation.x() = kNaN;
  EXPECT_NE(nanMap.Problem().find("non-finite"), std::string::npos);
  Region labels;
  labels.shape = RegionShape::Labels;
  EXPECT_NE(labels.Problem().find("no voxels"), std::string::npos);
  labels.dims[0] = labels.dims[1] = labels.dims[2] = 2;
  labels.wanted = std::make_shared<std::vector<std::uint8_t>>(7);
  EXPECT_NE(labels.Problem().find("expected one per voxel (8)"), std::string::npos);
  RegionSet set;
  set.exclude.push_back(Region::Sphere(Vector3(0, 0, 0), 1));
  set.exclude.push_back(Region::Sphere(Vector3(0, 0, 0), -2));
  EXPECT_EQ(set.Problem().rfind("exclude region 1: ", 0), 0u) << set.Problem();
  RegionSet many;
  many.include.assign(65, Region::Sphere(Vector3(0, 0, 0), 1));
  EXPECT_NE(many.Problem().find("64"), std::string::npos);
}
} // namespace
