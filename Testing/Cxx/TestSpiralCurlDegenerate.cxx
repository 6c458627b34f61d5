// TestSpiralCurlDegenerate.cxx: the documented results of DTISpiralCurl.h for degenerate
// tensors (NaN, zero, negative-definite, isotropic, l1 = l2, l2 = l3) and degenerate fibers
// (one point, two points, duplicate points, hairpins).
#include "DTISpiralCurl.h"
#include "SpiralCurlTestUtilities.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace
{
using namespace dti_test; // Tensor, Vector3, curl, kPi, kNaN, Diagonal, FromFrame, Curl, CurlOf,
                          // Line, Fixed, MaxJump

void ExpectFinite(const Curl& c)
{
  for (std::size_t k = 0; k < c.curl.size(); ++k)
  {
    ASSERT_TRUE(c.curl[k].allFinite()) << k;
    ASSERT_TRUE(c.displacement[k].allFinite()) << k;
  }
}
} // namespace

// NaN/Inf, zero and negative-definite tensors carry no diffusion: no displacement there, and
// the frame around them continues unchanged.
TEST(SpiralCurlDegenerate, NoDiffusionMeansNoDisplacement)
{
  const curl::Parameters p = Fixed();
  const auto points = Line(40, 0.1);
  std::vector<Tensor> tensors(points.size(), Diagonal(3, 2, 1));
  Tensor nan = Diagonal(3, 2, 1);
  nan(1, 1) = kNaN;
  Tensor inf = Diagonal(3, 2, 1);
  inf(0, 2) = inf(2, 0) = std::numeric_limits<double>::infinity();
  tensors[5] = nan;
  tensors[6] = inf;
  tensors[10] = Tensor::Zero();
  tensors[20] = -Diagonal(3, 2, 1);
  const Curl c = CurlOf(p, points, tensors);
  ExpectFinite(c);
  for (int i : { 5, 6, 10, 20 })
  {
    EXPECT_EQ(c.displacement[i].norm(), 0.0) << i;
    EXPECT_EQ(c.curl[i], points[i]) << i;
  }
  // The others are Eq. 11 exactly, with the same e2 and e3 on both sides of the gaps.
  for (int i : { 4, 7, 11, 19, 21, 39 })
  {
    const double t = points[i][0];
    EXPECT_NEAR(c.displacement[i][1], 2.0 / 3.0 * std::cos(t), 1e-12) << i;
    EXPECT_NEAR(c.displacement[i][2], 1.0 / 3.0 * std::sin(t), 1e-12) << i;
  }
  // A NaN next to a valid tensor: the inserted vertices interpolate to NaN too, and stay put.
  const std::vector<Vector3> sparse = { { 0, 0, 0 }, { 2, 0, 0 } };
  const Curl s = CurlOf(p, sparse, { Diagonal(3, 2, 1), nan });
  ASSERT_GT(s.curl.size(), 2u);
  ExpectFinite(s);
  EXPECT_GT(s.displacement[0].norm(), 0.1);
  for (std::size_t k = 1; k < s.curl.size(); ++k)
    EXPECT_EQ(s.displacement[k].norm(), 0.0);
}

// cs = 1 (isotropic): a helix of radius A/3 around the fiber, perpendicular to it, no jumps,
// also along a curved fiber.
TEST(SpiralCurlDegenerate, IsotropicGivesHelixAroundTangent)
{
  const curl::Parameters p = Fixed(3.0, 2.0);
  std::vector<Vector3> points;
  const int n = 300;
  for (int i = 0; i < n; ++i)
  {
    const double a = 1.5 * kPi * i / (n - 1); // a 3/4 circle of radius 5 mm
    points.emplace_back(5 * std::cos(a), 5 * std::sin(a), 0.3 * a);
  }
  const std::vector<Tensor> tensors(points.size(), 0.7e-3 * Tensor::Identity());
  const Curl c = CurlOf(p, points, tensors);
  ExpectFinite(c);
  ASSERT_EQ(c.curl.size(), static_cast<std::size_t>(n));
  for (int i = 1; i + 1 < n; ++i)
  {
    const Vector3 tangent = (points[i + 1] - points[i - 1]).normalized();
    EXPECT_NEAR(c.displacement[i].norm(), 1.0, 1e-12) << i;
    EXPECT_NEAR(c.displacement[i].dot(tangent), 0.0, 1e-3) << i;
  }
  // Step ~0.08 mm; the offset turns W ds = 0.16 rad per step: about 0.16 mm, never a jump.
  EXPECT_LT(MaxJump(c.displacement), 0.25);
}

// l2 = l3 (Fig. 4(b)): e2, e3 undetermined; equal amplitudes, helix perpendicular to e1,
// the transported frame does not twist (constant phase speed).
TEST(SpiralCurlDegenerate, EqualMinorEigenvaluesGiveHelix)
{
  const curl::Parameters p = Fixed(2.0, 1.0);
  const auto points = Line(200, 0.05);
  std::vector<Tensor> tensors;
  for (int i = 0; i < 200; ++i)
  {
    const double cs = i / 199.0; // linear to spherical
    const double l3 = cs * 2.1e-3 / 3, l1 = l3 + (1 - cs) * 2.1e-3;
    tensors.push_back(Diagonal(l1, l3, l3));
  }
  const Curl c = CurlOf(p, points, tensors);
  ExpectFinite(c);
  for (int i = 0; i < 200; ++i)
  {
    const double cs = i / 199.0;
    EXPECT_NEAR(c.displacement[i].norm(), 2.0 * cs / 3, 1e-12) << i;
    EXPECT_NEAR(c.displacement[i][0], 0.0, 1e-12) << i;
  }
  // Constant angular speed W around the fiber, i.e. no twist of the frame: the angle between
  // consecutive offsets is W ds = 0.05 rad.
  for (int i = 2; i < 200; ++i)
  {
    const double angle = std::acos(std::max(-1.0,
      std::min(1.0, c.displacement[i].normalized().dot(c.displacement[i - 1].normalized()))));
    EXPECT_NEAR(angle, 0.05, 1e-9) << i;
  }
}

// l1 = l2 (cp = 1 at the top of Fig. 4(a)): e2 is the in-plane direction across the fiber.
TEST(SpiralCurlDegenerate, PlanarUsesTangentInPlane)
{
  const curl::Parameters p = Fixed(2.0, 1.0);
  const auto points = Line(100, 0.1);
  // Plane x-y, fiber along x: e2 = +-y, e3 = +-z, a2 = A/2 (l = (1, 1, 0)).
  const Curl c = CurlOf(p, points, std::vector<Tensor>(100, Diagonal(1, 1, 0)));
  ExpectFinite(c);
  for (int i = 0; i < 100; ++i)
  {
    EXPECT_NEAR(c.displacement[i][0], 0.0, 1e-15) << i;
    EXPECT_NEAR(c.displacement[i][2], 0.0, 1e-15) << i; // a sine, not a helix
    EXPECT_NEAR(std::abs(c.displacement[i][1]), std::abs(std::cos(points[i][0])), 1e-12) << i;
  }
  EXPECT_LT(MaxJump(c.displacement), 0.11);
  // A fiber at 45 degrees in that plane: the solver's e2 (some in-plane basis vector) would
  // have a component along the fiber; the rule puts e2 across it, e2 = z x T.
  const Vector3 diagonal = Vector3(1, 1, 0).normalized();
  const Curl oblique = CurlOf(p, Line(100, 0.1, diagonal), std::vector<Tensor>(100, Diagonal(1, 1, 0)));
  const Vector3 across = Vector3(-1, 1, 0).normalized();
  for (int i = 0; i < 100; ++i)
  {
    EXPECT_NEAR(oblique.displacement[i].dot(diagonal), 0.0, 1e-12) << i;
    EXPECT_NEAR(oblique.displacement[i][2], 0.0, 1e-15) << i;
    EXPECT_NEAR(std::abs(oblique.displacement[i].dot(across)), std::abs(std::cos(0.1 * i)), 1e-12);
  }
  // A plane tilted about the fiber, l = (1, 1, 0.5): e2 = e3 x T in the plane, perpendicular to
  // the fiber, and the e3 part has amplitude A/5.
  const Vector3 normal = Vector3(0, -std::sin(0.4), std::cos(0.4));
  const Tensor tilted = Tensor::Identity() - 0.5 * normal * normal.transpose();
  const Curl d = CurlOf(p, points, std::vector<Tensor>(100, tilted));
  const Vector3 e2 = normal.cross(Vector3::UnitX());
  for (int i = 0; i < 100; ++i)
  {
    const double t = points[i][0];
    EXPECT_NEAR(d.displacement[i][0], 0.0, 1e-12);
    EXPECT_NEAR(std::abs(d.displacement[i].dot(e2)), 0.8 * std::abs(std::cos(t)), 1e-12);
    EXPECT_NEAR(std::abs(d.displacement[i].dot(normal)), 0.4 * std::abs(std::sin(t)), 1e-12);
  }
  // A fiber along the plane normal has no in-plane "across" direction: still finite.
  const Curl e = CurlOf(p, Line(30, 0.1, Vector3::UnitZ()), std::vector<Tensor>(30, Diagonal(1, 1, 0.5)));
  ExpectFinite(e);
  EXPECT_LT(MaxJump(e.displacement), 0.2);
}

TEST(SpiralCurlDegenerate, TinyFibers)
{
  const curl::Parameters p = Fixed(2.0, 1.0);
  const curl::Parameters h = p;
  // No points: nothing (and no crash).
  EXPECT_EQ(curl::ResampledCount(nullptr, 0, 1.0), 0);
  curl::Workspace workspace;
  curl::FiberCurl(p, 0, nullptr, nullptr, 0, workspace, {});
  // One point: one vertex, the t = 0 offset (cos = 1: A ln2 along e2).
  for (const Tensor& d : { Diagonal(3, 2, 1), Tensor(0.7e-3 * Tensor::Identity()), Diagonal(1, 1, 0) })
  {
    const Curl c = CurlOf(p, { Vector3(1, 2, 3) }, { d });
    ASSERT_EQ(c.curl.size(), 1u);
    ExpectFinite(c);
    EXPECT_GT(c.displacement[0].norm(), 0.5);
    EXPECT_LT((c.curl[0] - Vector3(1, 2, 3) - c.displacement[0]).norm(), 1e-15);
  }
  // Two points 0.1 mm apart: two vertices.
  const Curl two = CurlOf(h, { Vector3(0, 0, 0), Vector3(0.1, 0, 0) }, { Diagonal(3, 2, 1), Diagonal(3, 2, 1) });
  ASSERT_EQ(two.curl.size(), 2u);
  EXPECT_NEAR(two.displacement[1][1], 2.0 / 3.0 * std::cos(0.1), 1e-12);
  // Two points 10 mm apart: resampled to >= 16 vertices per 2 pi mm.
  const Curl far = CurlOf(h, { Vector3(0, 0, 0), Vector3(10, 0, 0) }, { Diagonal(3, 2, 1), Diagonal(3, 2, 1) });
  EXPECT_EQ(far.curl.size(), 1u + static_cast<std::size_t>(std::ceil(10.0 / (2 * kPi / 16))));
}

// Duplicate points: same t, same offset, no division by zero; a fiber of one repeated point.
TEST(SpiralCurlDegenerate, DuplicatePoints)
{
  const curl::Parameters p = Fixed(2.0, 1.0);
  std::vector<Vector3> points = { { 0, 0, 0 }, { 0, 0, 0 }, { 0.1, 0, 0 }, { 0.2, 0, 0 },
    { 0.2, 0, 0 }, { 0.2, 0, 0 }, { 0.3, 0, 0 } };
  for (const Tensor& d : { Diagonal(3, 2, 1), Tensor(Tensor::Identity()), Diagonal(1, 1, 0),
         Diagonal(2, 1, 1) })
  {
    const Curl c = CurlOf(p, points, std::vector<Tensor>(points.size(), d));
    ASSERT_EQ(c.curl.size(), points.size());
    ExpectFinite(c);
    EXPECT_EQ(c.curl[0], c.curl[1]);
    EXPECT_EQ(c.curl[3], c.curl[4]);
    EXPECT_EQ(c.curl[4], c.curl[5]);
    for (std::size_t i = 0; i < points.size(); ++i)
      EXPECT_NEAR(c.displacement[i][0], 0.0, 1e-12); // across the fiber (tangent known)
  }
  const Curl same = CurlOf(p, std::vector<Vector3>(5, Vector3(1, 1, 1)),
    std::vector<Tensor>(5, Tensor::Identity()));
  ASSERT_EQ(same.curl.size(), 5u);
  ExpectFinite(same);
  // A hairpin (the fiber turns back on itself): the tangent sum vanishes; still finite.
  const Curl hairpin = CurlOf(p, { Vector3(0, 0, 0), Vector3(0.1, 0, 0), Vector3(0, 0, 0) },
    std::vector<Tensor>(3, Tensor::Identity()));
  ExpectFinite(hairpin);
}

// The workspace is reused across fibers of any size without changing results.
TEST(SpiralCurlDegenerate, WorkspaceReuse)
{
  curl::Parameters p;
  p.randomSeed = 3;
  const auto small = Line(5, 0.3);
  const auto large = Line(500, 0.3);
  const std::vector<Tensor> ts(500, Diagonal(3, 2, 1.5));
  const Curl reference = CurlOf(p, small, std::vector<Tensor>(5, Diagonal(3, 2, 1.5)), 4);
  curl::Workspace workspace;
  const std::int64_t m = curl::ResampledCount(large.data(), 500, curl::MaximumSegmentLength(p));
  std::vector<Vector3> scratch(m);
  curl::FiberCurl(p, 9, large.data(), ts.data(), 500, workspace, { scratch[0].data(), nullptr, nullptr });
  const std::int64_t ms = curl::ResampledCount(small.data(), 5, curl::MaximumSegmentLength(p));
  std::vector<Vector3> again(ms);
  curl::FiberCurl(p, 4, small.data(), ts.data(), 5, workspace, { again[0].data(), nullptr, nullptr });
  for (std::int64_t k = 0; k < ms; ++k)
    EXPECT_EQ(again[k], reference.curl[k]);
}
