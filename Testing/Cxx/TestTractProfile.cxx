// TestTractProfile.cxx: the tract profile core (DTITractProfile.h): arc-length resampling,
// orientation, DIPY's Gaussian weights with its upper-triangular covariance and the cases
// DIPY does not handle, the statistics per node, a linear field's linear profile.
#include "DTITractProfile.h"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace
{
using namespace dti::profile;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A fiber's storage: points and values, with a Fiber view of them.
struct OwnedFiber
{
  std::vector<double> xyz;
  std::vector<double> values;
  Fiber View() const
  {
    Fiber f;
    f.xyz = xyz.data();
    f.values = values.empty() ? nullptr : values.data();
    f.count = xyz.size() / 3;
    return f;
  }
  void Add(double x, double y, double z, double v)
  {
    xyz.insert(xyz.end(), { x, y, z });
    values.push_back(v);
  }
};

// Points along x at the given abscissae, value = 2 x + 1, offset by (0, y, z).
OwnedFiber AlongX(const std::vector<double>& xs, double y = 0.0, double z = 0.0)
{
  OwnedFiber f;
  for (double x : xs)
    f.Add(x, y, z, 2.0 * x + 1.0);
  return f;
}

OwnedFiber Reversed(const OwnedFiber& in)
{
  OwnedFiber out;
  for (std::size_t i = in.values.size(); i-- > 0;)
    out.Add(in.xyz[3 * i], in.xyz[3 * i + 1], in.xyz[3 * i + 2], in.values[i]);
  return out;
}

std::vector<Fiber> Views(const std::vector<OwnedFiber>& fibers)
{
  std::vector<Fiber> views;
  for (const OwnedFiber& f : fibers)
    views.push_back(f.View());
  return views;
}
} // namespace

// Unevenly spaced points on a line: equally spaced nodes, ends kept, values linear.
TEST(TractProfile, ResampleStraightFiber)
{
  const OwnedFiber f = AlongX({ 0.0, 0.3, 0.35, 2.0, 7.5, 10.0 });
  std::vector<Point> points(5);
  std::vector<double> values(5);
  ASSERT_TRUE(ResampleFiber(f.View(), 5, points.data(), values.data()));
  for (int k = 0; k < 5; ++k)
  {
    EXPECT_NEAR(points[k][0], 2.5 * k, 1e-12) << k;
    EXPECT_EQ(points[k][1], 0.0);
    EXPECT_NEAR(values[k], 2.0 * 2.5 * k + 1.0, 1e-12) << k;
  }
  EXPECT_EQ(points[0][0], 0.0);
  EXPECT_EQ(points[4][0], 10.0);
}

// An L-shaped fiber with a duplicate point: nodes at equal arc length around the corner.
TEST(TractProfile, ResampleAroundCornerWithDuplicates)
{
  OwnedFiber f;
  f.Add(0, 0, 0, 0.0);
  f.Add(2, 0, 0, 2.0);
  f.Add(2, 0, 0, 2.0); // zero-length segment
  f.Add(2, 2, 0, 4.0);
  std::vector<Point> points(5);
  std::vector<double> values(5);
  ASSERT_TRUE(ResampleFiber(f.View(), 5, points.data(), values.data()));
  const Point expected[5] = { { 0, 0, 0 }, { 1, 0, 0 }, { 2, 0, 0 }, { 2, 1, 0 }, { 2, 2, 0 } };
  for (int k = 0; k < 5; ++k)
  {
    EXPECT_LT((points[k] - expected[k]).norm(), 1e-12) << k;
    EXPECT_NEAR(values[k], k, 1e-12) << k;
  }
}

TEST(TractProfile, ResampleRefusesDegenerateFibers)
{
  std::vector<Point> points(4, Point::Constant(-7.0));
  const OwnedFiber single = AlongX({ 1.0 });
  const OwnedFiber still = AlongX({ 1.0, 1.0, 1.0 });
  OwnedFiber nanFiber = AlongX({ 0.0, 1.0, 2.0 });
  nanFiber.xyz[4] = kNaN;
  OwnedFiber infFiber = AlongX({ 0.0, 1.0 });
  infFiber.xyz[3] = std::numeric_limits<double>::infinity();
  const std::vector<const OwnedFiber*> unusable{ &single, &still, &nanFiber, &infFiber };
  for (const OwnedFiber* f : unusable)
    EXPECT_FALSE(ResampleFiber(f->View(), 4, points.data(), nullptr));
  EXPECT_FALSE(ResampleFiber(AlongX({ 0.0, 1.0 }).View(), 1, points.data(), nullptr));
  EXPECT_EQ(points[0], Point::Constant(-7.0)); // nothing written
}

// orient_by_streamline: a reversed copy flips, the fiber itself and its tie do not.
TEST(TractProfile, OrientationAgainstStandard)
{
  const OwnedFiber standardFiber = AlongX({ 0.0, 4.0, 10.0 });
  std::vector<Fiber> views{ standardFiber.View() };
  const std::vector<Point> standard = Standard(views);
  ASSERT_EQ(standard.size(), static_cast<std::size_t>(OrientationNodes));
  std::vector<Point> coarse(OrientationNodes);
  const OwnedFiber shifted = AlongX({ 1.0, 11.0 }, 1.0);
  ASSERT_TRUE(ResampleFiber(shifted.View(), OrientationNodes, coarse.data(), nullptr));
  EXPECT_FALSE(ShouldFlip(coarse, standard));
  ASSERT_TRUE(ResampleFiber(Reversed(shifted).View(), OrientationNodes, coarse.data(), nullptr));
  EXPECT_TRUE(ShouldFlip(coarse, standard));
  // Perpendicular through the middle: both orientations are equally far, kept as given.
  OwnedFiber across;
  across.Add(5, -5, 0, 0);
  across.Add(5, 5, 0, 0);
  ASSERT_TRUE(ResampleFiber(across.View(), OrientationNodes, coarse.data(), nullptr));
  EXPECT_FALSE(ShouldFlip(coarse, standard));
}

TEST(TractProfile, OrientationTowardsPoint)
{
  const OwnedFiber f = AlongX({ 0.0, 10.0 });
  EXPECT_FALSE(ShouldFlipTowards(f.View(), Point(-1, 0, 0)));
  EXPECT_TRUE(ShouldFlipTowards(f.View(), Point(9, 3, 0)));
  EXPECT_FALSE(ShouldFlipTowards(f.View(), Point(5, 3, 0))); // tie: kept
  Orientation towards;
  towards.mode = Orientation::Mode::TowardsPoint;
  towards.target = Point(12, 0, 0);
  std::vector<Point> points(3);
  std::vector<double> values(3);
  bool flipped = false;
  ASSERT_TRUE(PrepareFiber(f.View(), 3, towards, points.data(), values.data(), &flipped));
  EXPECT_TRUE(flipped);
  EXPECT_EQ(points[0], Point(10, 0, 0));
  EXPECT_DOUBLE_EQ(values[0], 21.0);
  EXPECT_DOUBLE_EQ(values[2], 1.0);
}

// Half the fibers reversed, one unusable: all come out oriented as the first, one skipped.
TEST(TractProfile, PrepareBundleOrientsAndSkips)
{
  std::vector<OwnedFiber> fibers;
  for (int i = 0; i < 6; ++i)
  {
    const OwnedFiber f = AlongX({ 0.0, 3.0 + 0.1 * i, 10.0 }, 0.2 * i, -0.1 * i);
    fibers.push_back(i % 2 ? Reversed(f) : f);
  }
  fibers.push_back(AlongX({ 4.0 }));
  std::size_t skipped = 0;
  const Bundle b = PrepareBundle(Views(fibers), 20, Orientation{}, &skipped);
  EXPECT_EQ(skipped, 1u);
  ASSERT_EQ(b.fibers, 6u);
  for (std::size_t f = 0; f < b.fibers; ++f)
  {
    EXPECT_NEAR(b.points[f * 20][0], 0.0, 1e-12) << f;
    EXPECT_NEAR(b.values[f * 20 + 19], 21.0, 1e-12) << f;
  }
}

// Weights of a correlated 3D cloud: DIPY's d^2 = delta^T inv(U) delta with U the covariance's
// upper triangle (not the covariance), checked against that formula written out here.
TEST(TractProfile, GaussianWeightsUseTheUpperTriangle)
{
  Bundle b;
  b.nodes = 1;
  b.points = { { 0, 0, 0 }, { 1, 0.5, 0.2 }, { 2, 1.5, -0.3 }, { -1, 0.2, 0.9 }, { 0.5, -1, 0.1 } };
  b.fibers = b.points.size();
  b.values.assign(b.fibers, 1.0);
  std::vector<double> w(b.fibers);
  GaussianWeightsAtNode(b, 0, w.data());
  Point mean = Point::Zero();
  for (const Point& p : b.points)
    mean += p / 5.0;
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (const Point& p : b.points)
    c += (p - mean) * (p - mean).transpose() / 5.0;
  Eigen::Matrix3d upper = c;
  upper(1, 0) = upper(2, 0) = upper(2, 1) = 0.0;
  const Eigen::Matrix3d vi = upper.inverse();
  std::vector<double> expected(5);
  for (int f = 0; f < 5; ++f)
  {
    const Point d = b.points[f] - mean;
    expected[f] = 1.0 / std::sqrt(d.dot(vi * d));
  }
  const double sum = std::accumulate(expected.begin(), expected.end(), 0.0);
  double symmetricDifference = 0.0; // the true Mahalanobis distance gives other weights
  for (int f = 0; f < 5; ++f)
  {
    EXPECT_NEAR(w[f], expected[f] / sum, 1e-14) << f;
    const Point d = b.points[f] - mean;
    symmetricDifference += std::abs(w[f] - 1.0 / std::sqrt(d.dot(c.inverse() * d)));
  }
  EXPECT_GT(symmetricDifference, 1e-3);
}

// DIPY's special cases and ours: one fiber, coincident fibers, a flat bundle, a fiber on the
// mean, an outlier.
TEST(TractProfile, GaussianWeightsSpecialCases)
{
  Bundle b;
  b.nodes = 1;
  std::vector<double> w(5, -1.0);
  b.values.assign(5, 1.0); // the layout's values (the weights do not read them)
  b.points = { { 1, 2, 3 } };
  b.fibers = 1;
  GaussianWeightsAtNode(b, 0, w.data());
  EXPECT_EQ(w[0], 1.0);

  b.points.assign(4, Point(1, 2, 3));
  b.points[1] += Point(1e-5, 0, 0); // covariance ~2e-11: numpy.allclose(c, 0)
  b.fibers = 4;
  GaussianWeightsAtNode(b, 0, w.data());
  for (int f = 0; f < 4; ++f)
    EXPECT_EQ(w[f], 0.25);

  // Flat in z (DIPY's inv raises): the 2D distances in x, y.
  b.points = { { 0, 0, 5 }, { 2, 0, 5 }, { 0, 1, 5 }, { 2, 1, 5 } };
  GaussianWeightsAtNode(b, 0, w.data());
  for (int f = 0; f < 4; ++f)
    EXPECT_NEAR(w[f], 0.25, 1e-15) << f; // symmetric square: equal distances

  // One fiber exactly on the mean takes the whole weight (DIPY: 1 / 0, NaN).
  b.points = { { -1, 0, 0 }, { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 1 }, { 0, -1, -1 } };
  b.fibers = 5;
  GaussianWeightsAtNode(b, 0, w.data());
  EXPECT_EQ(w[1], 1.0);
  EXPECT_EQ(w[0] + w[2] + w[3] + w[4], 0.0);

  // An outlier weighs less than the fibers near the core, the weights sum to 1.
  b.points = { { 0.1, 0, 0 }, { -0.1, 0.1, 0 }, { 0, -0.1, 0.1 }, { 0, 0.05, -0.1 }, { 3, 2, 1 } };
  GaussianWeightsAtNode(b, 0, w.data());
  EXPECT_NEAR(w[0] + w[1] + w[2] + w[3] + w[4], 1.0, 1e-15);
  for (int f = 0; f < 4; ++f)
    EXPECT_GT(w[f], w[4]) << f;
}

// numpy.percentile's linear interpolation: percentile([1, 2, 3, 4], q) = 1 + 3 q / 100.
TEST(TractProfile, PercentileAsNumpy)
{
  const std::vector<double> sorted{ 1, 2, 3, 4 };
  EXPECT_NEAR(Percentile(sorted, 5), 1.15, 1e-15);
  EXPECT_NEAR(Percentile(sorted, 50), 2.5, 1e-15);
  EXPECT_NEAR(Percentile(sorted, 95), 3.85, 1e-15);
  EXPECT_EQ(Percentile(sorted, 100), 4.0);
  EXPECT_EQ(Percentile({ 7.0 }, 95), 7.0);
}

// NaN values are left out of a node's statistics; a node without values gives NaN, count 0.
TEST(TractProfile, NodeStatisticsLeaveOutNaN)
{
  Bundle b;
  b.nodes = 2;
  b.fibers = 3;
  b.points = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 1, 1, 0 }, { 0, 2, 0 }, { 1, 2, 0 } };
  b.values = { 1.0, kNaN, kNaN, kNaN, 3.0, kNaN };
  const double weights[3] = { 0.25, 0.5, 0.25 };
  std::vector<double> scratch;
  const NodeStatistics s = ProfileAtNode(b, 0, weights, scratch);
  EXPECT_EQ(s.fiberCount, 2u);
  EXPECT_DOUBLE_EQ(s.mean, 2.0); // (0.25 * 1 + 0.25 * 3) / 0.5
  EXPECT_DOUBLE_EQ(s.standardDeviation, 1.0);
  EXPECT_DOUBLE_EQ(s.median, 2.0);
  EXPECT_DOUBLE_EQ(s.percentile5, 1.1);
  EXPECT_LT((s.core - Point(0, 1, 0)).norm(), 1e-15); // all three fibers' points
  const NodeStatistics empty = ProfileAtNode(b, 1, weights, scratch);
  EXPECT_EQ(empty.fiberCount, 0u);
  EXPECT_EQ(empty.mean, 0.0); // never NaN: FiberCount 0 tells
  EXPECT_EQ(empty.standardDeviation, 0.0);
  EXPECT_EQ(empty.percentile95, 0.0);
}

// Coordinates and values of 1e200 (their squares overflow): finite weights and statistics, the
// same as for the bundle scaled down by 2^-600 (an exact scaling), scaled back.
TEST(TractProfile, HugeCoordinatesAndValuesStayFinite)
{
  const double big = std::ldexp(1.0, 660); // ~4.8e198
  Bundle small, huge;
  small.nodes = huge.nodes = 1;
  small.points = { { 0.1, 0, 0 }, { -0.1, 0.1, 0 }, { 0, -0.1, 0.1 }, { 0, 0.05, -0.1 },
    { 3, 2, 1 } };
  small.values = { 1.0, 2.0, -3.0, 4.0, 0.5 };
  small.fibers = huge.fibers = 5;
  for (std::size_t f = 0; f < 5; ++f)
  {
    huge.points.push_back(small.points[f] * big);
    huge.values.push_back(small.values[f] * big);
  }
  NodeSamples a, b;
  const NodeStatistics s = ProfileNode(small, 0, a);
  const NodeStatistics h = ProfileNode(huge, 0, b);
  for (std::size_t f = 0; f < 5; ++f)
    EXPECT_EQ(a.weights[f], b.weights[f]) << f;
  EXPECT_EQ(h.mean, s.mean * big);
  EXPECT_EQ(h.standardDeviation, s.standardDeviation * big);
  EXPECT_EQ(h.percentile5, s.percentile5 * big);
  EXPECT_TRUE(h.core.allFinite());
  // Values at the top of the double range: still finite.
  huge.values = { 1.7e308, -1.7e308, 1.7e308, -1.7e308, 1.0 };
  const NodeStatistics top = ProfileNode(huge, 0, b);
  EXPECT_TRUE(std::isfinite(top.mean) && std::isfinite(top.standardDeviation));
  EXPECT_TRUE(std::isfinite(top.median) && std::isfinite(top.percentile5));
}

// A bundle through a linear field v = 2 x + 1, some fibers reversed: the profile is linear in
// the position along the core, with zero spread; positions run from 0 to the bundle's length.
TEST(TractProfile, LinearFieldGivesLinearProfile)
{
  std::vector<OwnedFiber> fibers;
  for (int i = 0; i < 9; ++i)
  {
    const double dy = 0.3 * (i % 3) - 0.3, dz = 0.3 * (i / 3) - 0.3;
    const OwnedFiber f = AlongX({ 0.0, 1.3 + 0.2 * i, 6.0, 20.0 }, dy, dz);
    fibers.push_back(i % 4 == 1 ? Reversed(f) : f);
  }
  std::size_t skipped = 0;
  const Bundle b = PrepareBundle(Views(fibers), 50, Orientation{}, &skipped);
  const Profile p = ComputeProfile(b);
  ASSERT_EQ(p.nodes.size(), 50u);
  EXPECT_NEAR(p.position.back(), 20.0, 1e-12);
  for (int k = 0; k < 50; ++k)
  {
    const NodeStatistics& s = p.nodes[k];
    EXPECT_NEAR(s.mean, 2.0 * p.position[k] + 1.0, 1e-11) << k;
    EXPECT_NEAR(s.median, s.mean, 1e-11) << k;
    EXPECT_LT(s.standardDeviation, 1e-10) << k;
    EXPECT_EQ(s.fiberCount, 9u);
    EXPECT_LT(s.core.tail<2>().norm(), 1e-12) << k;
  }
}

// A NaN value at a point reaches only the nodes inside its two segments (and the node on it);
// an Inf at the end leaves the node on the segment's other end finite (no 0 * Inf).
TEST(TractProfile, NonFiniteValueReachesItsSegmentsOnly)
{
  OwnedFiber f = AlongX({ 0.0, 1.0, 2.0, 3.0, 4.0 });
  f.values[2] = kNaN;
  f.values[4] = std::numeric_limits<double>::infinity();
  std::vector<Point> points(9);
  std::vector<double> values(9);
  ASSERT_TRUE(ResampleFiber(f.View(), 9, points.data(), values.data()));
  const bool finite[9] = { true, true, true, false, false, false, true, false, false };
  for (int k = 0; k < 9; ++k)
    EXPECT_EQ(std::isfinite(values[k]), finite[k]) << k;
  EXPECT_EQ(values[6], 7.0); // on the point x = 3, beside the Inf segment
}

// Fibers 1e200 (and 1e-200) long resample and orient as the same fibers scaled by exact powers
// of two.
TEST(TractProfile, HugeFibersResampleAndOrient)
{
  const double big = std::ldexp(1.0, 665);
  OwnedFiber f = AlongX({ 0.0, 0.3, 2.0, 10.0 }, 1.0);
  OwnedFiber h = f;
  for (double& x : h.xyz)
    x *= big;
  std::vector<Point> a(5), b(5);
  ASSERT_TRUE(ResampleFiber(f.View(), 5, a.data(), nullptr));
  ASSERT_TRUE(ResampleFiber(h.View(), 5, b.data(), nullptr));
  for (int k = 0; k < 5; ++k)
    EXPECT_LT((b[k] / big - a[k]).norm(), 1e-14) << k;
  EXPECT_NEAR(Distance(b[0], b[4]) / big, 10.0, 1e-14);
  EXPECT_TRUE(ShouldFlipTowards(h.View(), Point(11.0, 1.0, 0.0) * big));
  // And 1e-200 long: the squares of its steps underflow, its length does not.
  OwnedFiber tiny = f;
  for (double& x : tiny.xyz)
    x /= big;
  ASSERT_TRUE(ResampleFiber(tiny.View(), 5, b.data(), nullptr));
  for (int k = 0; k < 5; ++k)
    EXPECT_LT((b[k] * big - a[k]).norm(), 1e-14) << k;
}
