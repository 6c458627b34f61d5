// TestRegionSelect.cxx: the label region's voxel walk against brute force (every wanted voxel's
// cube, and dense sampling), segments that start, end or stay outside the grid, faces and
// corners touched; Select() on float and double points; RegionWalk against Select().
#include "DTIRegion.h"
#include "RegionTestUtilities.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

namespace
{
using dti::Affine3;
using dti::Region;
using dti::RegionSet;
using dti::Vector3;
using namespace dtitest;

// World mm -> voxel indices of a grid of spacing (1.2, 0.8, 1.5) mm, rotated, its centre near
// the origin.
Affine3 GridMap(std::mt19937_64& rng, const int dims[3])
{
  const Eigen::Matrix3d rotation = RandomRotation(rng).cast<double>();
  const Vector3 spacing(1.2, 0.8, 1.5);
  Affine3 map;
  map.linear = spacing.cwiseInverse().asDiagonal() * rotation.transpose();
  map.translation = 0.5 * Vector3(dims[0] - 1, dims[1] - 1, dims[2] - 1);
  return map;
}

// Segments from inside, outside, across the whole grid, short and of zero length.
void GridSegment(std::mt19937_64& rng, Vector3& a, Vector3& b)
{
  a = UniformPoint(rng, -6.0, 6.0);
  const double kind = Uniform(rng, 0.0, 1.0);
  b = kind < 0.4 ? UniformPoint(rng, -6.0, 6.0)
                 : kind < 0.95 ? Vector3(a + UniformPoint(rng, -1.0, 1.0)) : a;
}

TEST(RegionLabels, WalkEqualsTheUnionOfWantedCubes)
{
  std::mt19937_64 rng(21);
  const int dims[3] = { 7, 6, 5 };
  int met = 0, total = 0;
  for (int g = 0; g < 10; ++g)
  {
    const Region labels = RandomLabels(rng, dims, 0.12, GridMap(rng, dims));
    ASSERT_EQ(labels.Problem(), "");
    for (int i = 0; i < 600; ++i, ++total)
    {
      Vector3 a, b;
      GridSegment(rng, a, b);
      const bool meets = labels.Meets(a, b);
      ASSERT_EQ(meets, LabelsByCubes(labels, a, b))
        << "grid " << g << " segment " << i << " a " << a.transpose() << " b " << b.transpose();
      ASSERT_EQ(meets, labels.Meets(b, a));
      met += meets;
    }
  }
  EXPECT_GT(met, total / 10);
  EXPECT_LT(met, total * 9 / 10);
}

TEST(RegionLabels, WalkAgainstDenseSampling)
{
  std::mt19937_64 rng(22);
  const int dims[3] = { 9, 4, 6 };
  int decided = 0, total = 0;
  for (int g = 0; g < 10; ++g)
  {
    const Region labels = RandomLabels(rng, dims, 0.1, GridMap(rng, dims));
    for (int i = 0; i < 300; ++i, ++total)
    {
      Vector3 a, b;
      GridSegment(rng, a, b);
      const bool sampled = SampledMeets(labels, a, b, 4000);
      if (sampled) // a sample in a wanted voxel: the segment meets it
      {
        ASSERT_TRUE(labels.Meets(a, b)) << "a " << a.transpose() << " b " << b.transpose();
        ++decided;
      }
      else if (!labels.Meets(a, b))
        ++decided;
    }
  }
  EXPECT_GT(decided, total * 98 / 100); // the rest graze a wanted voxel between samples
}

TEST(RegionLabels, FacesEdgesAndCornersAreTouched)
{
  Region labels; // 3 x 3 x 3, identity map; only the centre voxel, [0.5, 1.5]^3, is wanted
  labels.shape = dti::RegionShape::Labels;
  labels.dims[0] = labels.dims[1] = labels.dims[2] = 3;
  auto wanted = std::make_shared<std::vector<std::uint8_t>>(27, 0);
  (*wanted)[13] = 1;
  labels.wanted = wanted;
  EXPECT_TRUE(labels.Meets(Vector3(-2, 0.5, 1), Vector3(4, 0.5, 1)));    // along a face
  EXPECT_FALSE(labels.Meets(Vector3(-2, 0.49, 1), Vector3(4, 0.49, 1)));
  EXPECT_TRUE(labels.Meets(Vector3(0, 0.5, 0.5), Vector3(4, 0.5, 0.5))); // along an edge
  EXPECT_TRUE(labels.Meets(Vector3(0, 1, 0.5), Vector3(1, 0, 0.5)));    // through a corner
  EXPECT_FALSE(labels.Meets(Vector3(0, 0.99, 0.5), Vector3(0.99, 0, 0.5)));
  EXPECT_TRUE(labels.Meets(Vector3(-1, -1, -1), Vector3(0.5, 0.5, 0.5))); // ends on the corner
  EXPECT_TRUE(labels.Meets(Vector3(1, 1, 1), Vector3(1, 1, 1)));          // zero length
  EXPECT_FALSE(labels.Meets(Vector3(0, 0, 0), Vector3(0, 0, 0)));
  EXPECT_TRUE(labels.Meets(Vector3(-50, 1, 1), Vector3(50, 1, 1))); // both ends outside
  EXPECT_FALSE(labels.Meets(Vector3(-50, 3, 1), Vector3(50, 3, 1))); // passes beside the grid
  EXPECT_TRUE(labels.Contains(Vector3(1.5, 1.5, 1.5)));
  EXPECT_FALSE(labels.Contains(Vector3(1.51, 1, 1)));
  (*wanted)[13] = 0;
  (*wanted)[26] = 1; // the corner voxel (2, 2, 2): [1.5, 2.5]^3, the grid ends at 2.5
  EXPECT_TRUE(labels.Contains(Vector3(2.5, 2.5, 2.5)));
  EXPECT_FALSE(labels.Contains(Vector3(2.5001, 2.5, 2.5)));
  EXPECT_TRUE(labels.Meets(Vector3(2.5, 2.5, 9), Vector3(2.5, 2.5, -9))); // the grid's edge
  EXPECT_FALSE(labels.Meets(Vector3(2.6, 2.5, 9), Vector3(2.6, 2.5, -9)));
}

RegionSet RandomRegionSet(std::mt19937_64& rng)
{
  RegionSet set;
  Region box = Region::Box(Vector3(-2, -2, -2), Vector3(1, 2, 0.5));
  box.worldToLocal = RandomAffine(rng);
  set.include.push_back(box);
  const int dims[3] = { 8, 8, 8 };
  set.include.push_back(RandomLabels(rng, dims, 0.08, GridMap(rng, dims)));
  Region cylinder = Region::Cylinder(UniformPoint(rng, -2, 2), UniformPoint(rng, -1, 1), 0.4);
  cylinder.worldToLocal = RandomAffine(rng);
  set.exclude.push_back(cylinder);
  set.exclude.push_back(Region::Plane(Vector3(0, 0, 6), Vector3(0, 0.1, 1)));
  set.end.push_back(Region::Sphere(UniformPoint(rng, -1, 1), 4.5));
  return set;
}

TEST(RegionSelect, FloatAndDoublePointsDecideAlike)
{
  std::mt19937_64 rng(31);
  const RegionSet regions = RandomRegionSet(rng);
  ASSERT_EQ(regions.Problem(), "");
  for (int f = 0; f < 3000; ++f)
  {
    const std::vector<double> fiber = RandomFiber(rng, 1 + f % 40);
    std::vector<float> floats(fiber.begin(), fiber.end());
    std::vector<double> widened(floats.begin(), floats.end());
    ASSERT_EQ(dti::Select(regions, floats.data(), floats.size() / 3),
      dti::Select(regions, widened.data(), widened.size() / 3));
  }
}

// The walk sees the segments of the fiber in any order, starting from any vertex as the seed.
bool Walk(const RegionSet& regions, const std::vector<double>& xyz, std::mt19937_64& rng)
{
  const std::size_t n = xyz.size() / 3;
  auto point = [&](std::size_t i) { return Vector3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]); };
  dti::RegionWalk walk(regions);
  walk.Start(point(std::uniform_int_distribution<std::size_t>(0, n - 1)(rng)));
  std::vector<std::size_t> order(n > 1 ? n - 1 : 0);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  bool goingOn = !walk.Excluded();
  for (std::size_t i : order)
  {
    const bool added = walk.Add(point(i), point(i + 1));
    EXPECT_EQ(added, !walk.Excluded());
    EXPECT_TRUE(goingOn || !added); // once excluded, always excluded
    goingOn = added;
  }
  return walk.Accepts(point(0), point(n - 1));
}

TEST(RegionSelect, RegionWalkEqualsSelect)
{
  std::mt19937_64 rng(32);
  int selected = 0, total = 0;
  for (int s = 0; s < 20; ++s)
  {
    const RegionSet regions = RandomRegionSet(rng);
    for (int f = 0; f < 400; ++f, ++total)
    {
      const std::vector<double> fiber = RandomFiber(rng, 1 + f % 30);
      const bool chosen = dti::Select(regions, fiber.data(), fiber.size() / 3);
      ASSERT_EQ(Walk(regions, fiber, rng), chosen) << "set " << s << " fiber " << f;
      selected += chosen;
    }
  }
  EXPECT_GT(selected, total / 100);
  EXPECT_LT(selected, total / 2);
}

TEST(RegionSelect, EveryRuleOfTheSelection)
{
  // A fiber along x from 0 to 10 mm, 1 mm steps.
  std::vector<double> fiber;
  for (int i = 0; i <= 10; ++i)
    fiber.insert(fiber.end(), { double(i), 0.0, 0.0 });
  const std::size_t n = fiber.size() / 3;
  const Region nearStart = Region::Sphere(Vector3(0.5, 0, 0), 0.2);
  const Region middle = Region::Sphere(Vector3(5.5, 0, 0), 0.2);
  const Region away = Region::Sphere(Vector3(5, 5, 0), 1);
  RegionSet set;
  set.include = { nearStart, middle };
  EXPECT_TRUE(dti::Select(set, fiber.data(), n)); // meets both
  set.include.push_back(away);
  EXPECT_FALSE(dti::Select(set, fiber.data(), n)); // misses one include region
  set.include = { middle };
  set.exclude = { away };
  EXPECT_TRUE(dti::Select(set, fiber.data(), n));
  set.exclude.push_back(nearStart);
  EXPECT_FALSE(dti::Select(set, fiber.data(), n)); // meets an exclude region
  set.exclude.clear();
  set.end = { Region::Sphere(Vector3(10, 0, 0), 0.1) }; // holds the last point
  EXPECT_TRUE(dti::Select(set, fiber.data(), n));
  set.end.push_back(Region::Sphere(Vector3(0, 0, 0), 0.1)); // and the first
  EXPECT_TRUE(dti::Select(set, fiber.data(), n));
  set.end.push_back(middle); // an inner point only
  EXPECT_FALSE(dti::Select(set, fiber.data(), n));
}
} // namespace
