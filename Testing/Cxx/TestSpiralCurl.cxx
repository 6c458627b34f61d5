// TestSpiralCurl.cxx: the spiral curls of DTISpiralCurl.h (paper section 5, Eqs. 8-11): the
// offset formula, phases, resampling, frame continuity, amplitude mappings, degenerate input.
#include "DTIEigenSystem.h"
#include "DTISpiralCurl.h"
#include "SpiralCurlTestUtilities.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <vector>

namespace
{
using namespace dti_test; // Tensor, Vector3, curl, kPi, kNaN, Diagonal, FromFrame, Curl, CurlOf,
                          // Line, Fixed, MaxJump
} // namespace

// Eq. 11 along a straight fiber with distinct eigenvalues: e2 = y, e3 = z (solver convention).
TEST(SpiralCurl, OffsetFormula)
{
  const curl::Parameters p = Fixed(2.0, 1.5);
  const auto points = Line(200, 0.05);
  const std::vector<Tensor> tensors(points.size(), Diagonal(3e-3, 2e-3, 1e-3));
  const Curl c = CurlOf(p, points, tensors);
  ASSERT_EQ(c.curl.size(), points.size()); // 0.05 mm < h = 2 pi / (1.5 * 16): untouched
  const double ln2 = 2.0 / 6.0, ln3 = 1.0 / 6.0;
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    const double t = points[i][0];
    const Vector3 expected(0.0, 2.0 * ln2 * std::cos(1.5 * t), 2.0 * ln3 * std::sin(1.5 * t));
    EXPECT_LT((c.displacement[i] - expected).norm(), 1e-12) << i;
    EXPECT_LT((c.curl[i] - points[i] - expected).norm(), 1e-12) << i;
    EXPECT_EQ(c.source[i].first, static_cast<std::int64_t>(i));
    EXPECT_EQ(c.source[i].weight, 0.0);
  }
}

// t is the arc length of F (not of C, not the vertex index): a bent fiber with uneven steps.
TEST(SpiralCurl, ArcLengthParameter)
{
  const curl::Parameters p = Fixed(1.0, 2.0);
  std::vector<Vector3> points;
  double x = 0.0;
  for (int i = 0; i < 60; ++i)
  {
    points.emplace_back(x, 0.0, 0.0);
    x += (i % 3 == 0) ? 0.01 : 0.1;
  }
  const std::vector<Tensor> tensors(points.size(), Diagonal(3, 2, 1));
  const Curl c = CurlOf(p, points, tensors);
  for (std::size_t i = 0; i < points.size(); ++i)
    EXPECT_NEAR(c.displacement[i][1], (2.0 / 6.0) * std::cos(2.0 * points[i][0]), 1e-12);
}

TEST(SpiralCurl, PhasePerFiber)
{
  curl::Parameters p;
  p.randomSeed = 7;
  std::set<double> phases;
  double mean = 0.0;
  const int fibers = 20000;
  for (int f = 0; f < fibers; ++f)
  {
    const double phi = curl::FiberPhaseAngle(p, f);
    ASSERT_GE(phi, 0.0);
    ASSERT_LT(phi, 2 * kPi);
    EXPECT_EQ(phi, curl::FiberPhaseAngle(p, f)); // reproducible
    phases.insert(phi);
    mean += phi / fibers;
  }
  EXPECT_EQ(phases.size(), static_cast<std::size_t>(fibers)); // every fiber differs
  EXPECT_NEAR(mean, kPi, 0.05);                              // uniform: sd of the mean ~0.013
  curl::Parameters q = p;
  q.randomSeed = 8;
  int same = 0;
  for (int f = 0; f < 100; ++f)
    same += curl::FiberPhaseAngle(q, f) == curl::FiberPhaseAngle(p, f);
  EXPECT_EQ(same, 0);
  q.randomPhase = false;
  EXPECT_EQ(curl::FiberPhaseAngle(q, 12345), 0.0);

  // The curl uses it: cos(W t + phi0) along e2.
  const auto points = Line(50, 0.1);
  const std::vector<Tensor> tensors(points.size(), Diagonal(3, 2, 1));
  for (std::uint64_t f : { 0u, 1u, 99u })
  {
    const Curl c = CurlOf(p, points, tensors, f);
    const double phi = curl::FiberPhaseAngle(p, f);
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      EXPECT_NEAR(c.displacement[i][1], 2.0 * (2.0 / 6.0) * std::cos(points[i][0] + phi), 1e-12);
      EXPECT_NEAR(c.displacement[i][2], 2.0 * (1.0 / 6.0) * std::sin(points[i][0] + phi), 1e-12);
    }
  }
}

TEST(SpiralCurl, ResamplesSparseSegmentsOnly)
{
  curl::Parameters p = Fixed(1.0, 2 * kPi); // one turn per mm
  p.samplesPerTurn = 8;                      // h = 0.125 mm
  EXPECT_DOUBLE_EQ(curl::MaximumSegmentLength(p), 0.125);
  EXPECT_EQ(curl::SegmentParts(0.125, 0.125), 1);
  EXPECT_EQ(curl::SegmentParts(0.1250001, 0.125), 2);
  EXPECT_EQ(curl::SegmentParts(1.0, 0.125), 8);
  EXPECT_EQ(curl::SegmentParts(kNaN, 0.125), 1);
  EXPECT_EQ(curl::SegmentParts(std::numeric_limits<double>::infinity(), 0.125), 1ll << 40);

  // Segments of 1, 0.1 and 0.3 mm: 8 + 1 + 3 parts.
  const std::vector<Vector3> points = { { 0, 0, 0 }, { 1, 0, 0 }, { 1.1, 0, 0 }, { 1.4, 0, 0 } };
  // e2 and e3 swap between the first two vertices: halfway the tensor is diag(3, 1.5, 1.5), a
  // circle of radius A/4. Interpolating eigenvectors instead would give an ellipse.
  const std::vector<Tensor> tensors = { Diagonal(3, 2, 1), Diagonal(3, 1, 2), Diagonal(3, 1, 2),
    Diagonal(3, 1, 2) };
  const Curl c = CurlOf(p, points, tensors);
  ASSERT_EQ(c.curl.size(), 1u + 8 + 1 + 3);
  for (std::size_t k = 0; k < c.curl.size(); ++k)
  {
    const curl::Source s = c.source[k];
    const Vector3 f = s.weight == 0.0
      ? points[s.first]
      : Vector3((1 - s.weight) * points[s.first] + s.weight * points[s.first + 1]);
    EXPECT_LT((c.curl[k] - c.displacement[k] - f).norm(), 1e-14);
    EXPECT_NEAR(c.displacement[k][0], 0.0, 1e-15);
  }
  EXPECT_EQ(c.source[4].first, 0);
  EXPECT_DOUBLE_EQ(c.source[4].weight, 0.5);
  EXPECT_NEAR(c.displacement[4].norm(), 0.25, 1e-12);
  EXPECT_NEAR(c.curl[4][0], 0.5, 1e-15);
  EXPECT_EQ(c.source[8].first, 1);
  EXPECT_EQ(c.source[8].weight, 0.0);
  EXPECT_EQ(c.source[9].first, 2);
  EXPECT_EQ(c.source[12].first, 3);
  EXPECT_LT((c.curl[12] - c.displacement[12] - points[3]).norm(), 1e-14);
  // Every segment of the curl's parameter is at most h.
  for (std::size_t k = 1; k < c.curl.size(); ++k)
    EXPECT_LE((c.curl[k] - c.displacement[k] - c.curl[k - 1] + c.displacement[k - 1]).norm(),
      0.125 + 1e-12);
}

// The solver's sign convention flips e2 and e3 as the frame turns; the curl must not jump.
TEST(SpiralCurl, NoJumpsAtSignFlips)
{
  const curl::Parameters p = Fixed(2.0, 1.0);
  const int n = 400;
  const auto points = Line(n, 0.05); // 20 mm
  std::vector<Tensor> tensors;
  std::vector<Vector3> trueE2;
  for (int i = 0; i < n; ++i)
  {
    const double theta = 1.5 * kPi * i / (n - 1); // e2 turns 270 degrees around the fiber
    const Vector3 e2(0.0, std::cos(theta), std::sin(theta));
    trueE2.push_back(e2);
    tensors.push_back(FromFrame(Vector3::UnitX(), e2, Vector3(1.7e-3, 0.6e-3, 0.2e-3)));
  }
  // The solver's e2 does flip along this fiber (otherwise the test would prove nothing).
  int flips = 0;
  for (int i = 1; i < n; ++i)
    flips += dti::ComputeEigenSystem(tensors[i]).e2().dot(dti::ComputeEigenSystem(tensors[i - 1]).e2()) < 0;
  ASSERT_GE(flips, 1);

  const Curl c = CurlOf(p, points, tensors);
  ASSERT_EQ(c.curl.size(), static_cast<std::size_t>(n));
  // A step moves the offset by at most A (W ds + d theta) ~ 2 (0.05 + 0.012); a flip would move
  // it by up to 2 a2 = 1.2 mm.
  EXPECT_LT(MaxJump(c.displacement), 0.15);
  // One sign of e2 along the whole fiber: disp . e2_true = s a2 cos(W t) with s fixed.
  const double a2 = 2.0 * 0.6 / 2.5;
  int positive = 0, negative = 0;
  for (int i = 0; i < n; ++i)
  {
    const double cosine = std::cos(points[i][0]);
    if (std::abs(cosine) < 0.2)
      continue;
    const double ratio = c.displacement[i].dot(trueE2[i]) / (a2 * cosine);
    EXPECT_NEAR(std::abs(ratio), 1.0, 1e-9);
    (ratio > 0 ? positive : negative)++;
  }
  EXPECT_TRUE(positive == 0 || negative == 0) << positive << " " << negative;
}

TEST(SpiralCurl, AmplitudeMappings)
{
  curl::Parameters p = Fixed(3.0);
  double a2, a3;
  ASSERT_TRUE(curl::Amplitudes(p, Vector3(3, 2, 1), a2, a3));
  EXPECT_DOUBLE_EQ(a2, 1.0);
  EXPECT_DOUBLE_EQ(a3, 0.5);
  // Scale invariant, no overflow or underflow.
  for (double scale : { 1e-300, 1e-3, 1e300 })
  {
    ASSERT_TRUE(curl::Amplitudes(p, scale * Vector3(3, 2, 1), a2, a3));
    EXPECT_NEAR(a2, 1.0, 1e-15);
    EXPECT_NEAR(a3, 0.5, 1e-15);
  }
  // Negative eigenvalues are clamped at 0 (DTIMeasures.h).
  ASSERT_TRUE(curl::Amplitudes(p, Vector3(2, 1, -1), a2, a3));
  EXPECT_DOUBLE_EQ(a2, 1.0);
  EXPECT_DOUBLE_EQ(a3, 0.0);
  // No diffusion: no amplitude.
  for (const Vector3& l : { Vector3(0, 0, 0), Vector3(-1, -2, -3), Vector3(kNaN, 1, 1) })
  {
    EXPECT_FALSE(curl::Amplitudes(p, l, a2, a3));
    EXPECT_EQ(a2, 0.0);
    EXPECT_EQ(a3, 0.0);
  }

  // CpRange over [0, 1] is Eq. 10.
  p.mapping = curl::AmplitudeMapping::CpRange;
  double b2, b3;
  for (const Vector3& l : { Vector3(3, 2, 1), Vector3(1, 1, 0), Vector3(1, 0.2, 0.2),
         Vector3(1, 1, 1), Vector3(5, 0, 0) })
  {
    curl::Parameters eq10 = p;
    eq10.mapping = curl::AmplitudeMapping::NormalizedEigenvalues;
    ASSERT_TRUE(curl::Amplitudes(p, l, a2, a3));
    ASSERT_TRUE(curl::Amplitudes(eq10, l, b2, b3));
    EXPECT_NEAR(a2, b2, 1e-15);
    EXPECT_NEAR(a3, b3, 1e-15);
  }
  // Stretched over [0.2, 0.4]: l = (1, 0.6, 0.2) has cp = 2 (0.4 / 1.8) = 0.444 (above: s = 1),
  // cs = 0.6 / 1.8 = 1/3, so a2 = A (1/9 + 1/2), a3 = A / 9.
  p.cpLow = 0.2;
  p.cpHigh = 0.4;
  ASSERT_TRUE(curl::Amplitudes(p, Vector3(1, 0.6, 0.2), a2, a3));
  EXPECT_NEAR(a2, 3.0 * (1.0 / 9 + 0.5), 1e-14);
  EXPECT_NEAR(a3, 3.0 / 9, 1e-14);
  // l = (2, 1.3, 1): trace 4.3, cp = 0.6 / 4.3 = 0.1395 (below: s = 0): a round curl.
  ASSERT_TRUE(curl::Amplitudes(p, Vector3(2, 1.3, 1), a2, a3));
  EXPECT_NEAR(a2, a3, 1e-15);
  // cp = 0.3 exactly halfway: l = (1.7, 0.3 * 1.5 + x, x) with trace 3: l3 = 0.4, l2 = 0.85.
  ASSERT_TRUE(curl::Amplitudes(p, Vector3(1.75, 0.85, 0.4), a2, a3));
  EXPECT_NEAR(a2, 3.0 * (0.4 / 3.0 + 0.25), 1e-14);
}

TEST(SpiralCurl, CheckParameters)
{
  EXPECT_EQ(curl::CheckParameters(curl::Parameters()), "");
  auto bad = [](auto change, const char* name) {
    curl::Parameters p;
    change(p);
    const std::string why = curl::CheckParameters(p);
    EXPECT_NE(why.find(name), std::string::npos) << why;
  };
  bad([](curl::Parameters& p) { p.amplitude = kNaN; }, "Amplitude");
  bad([](curl::Parameters& p) { p.amplitude = -1; }, "Amplitude");
  bad([](curl::Parameters& p) { p.amplitude = 1e7; }, "Amplitude");
  bad([](curl::Parameters& p) { p.frequency = 0; }, "Frequency");
  bad([](curl::Parameters& p) { p.frequency = -1; }, "Frequency");
  bad([](curl::Parameters& p) { p.frequency = std::numeric_limits<double>::infinity(); },
    "Frequency");
  bad([](curl::Parameters& p) { p.samplesPerTurn = 2; }, "SamplesPerTurn");
  bad([](curl::Parameters& p) { p.samplesPerTurn = 100000; }, "SamplesPerTurn");
  bad([](curl::Parameters& p) { p.mapping = static_cast<curl::AmplitudeMapping>(5); },
    "AmplitudeMapping");
  bad(
    [](curl::Parameters& p) {
      p.mapping = curl::AmplitudeMapping::CpRange;
      p.cpLow = 0.5;
      p.cpHigh = 0.5;
    },
    "CpRange");
  bad(
    [](curl::Parameters& p) {
      p.mapping = curl::AmplitudeMapping::CpRange;
      p.cpLow = kNaN;
    },
    "CpRange");
  curl::Parameters unused;
  unused.cpLow = 0.9; // the range is only checked when the mapping uses it
  unused.cpHigh = 0.1;
  EXPECT_EQ(curl::CheckParameters(unused), "");
}

// AnalyzeFiber once, SynthesizeFiber for other amplitudes and phases: the same bits as FiberCurl.
TEST(SpiralCurl, AnalysisThenSynthesis)
{
  curl::Parameters p;
  p.samplesPerTurn = 20; // h = 0.31 mm: the 0.7 mm steps are resampled
  std::vector<Vector3> points;
  std::vector<Tensor> tensors;
  for (int i = 0; i < 40; ++i)
  {
    points.emplace_back(0.7 * i, std::sin(0.3 * i), 0.1 * i * i / 40);
    tensors.push_back(FromFrame(Vector3(1, 0.1 * std::cos(i), 0).normalized(),
      Vector3(-0.1 * std::cos(i), 1, 0).normalized(), Vector3(3, 1 + 0.05 * i, 0.5)));
  }
  const std::int64_t m = curl::ResampledCount(points.data(), 40, curl::MaximumSegmentLength(p));
  ASSERT_GT(m, 40);
  std::vector<curl::Analysis> analysis(m);
  curl::Workspace workspace;
  curl::AnalyzeFiber(p, points.data(), tensors.data(), 40, workspace, analysis.data(), nullptr);
  for (double amplitude : { 0.0, 1.0, 3.5 })
  {
    for (std::uint64_t seed : { 1u, 2u })
    {
      curl::Parameters q = p;
      q.amplitude = amplitude;
      q.randomSeed = seed;
      const Curl direct = CurlOf(q, points, tensors, 17);
      std::vector<Vector3> c(m), d(m);
      curl::SynthesizeFiber(q, 17, analysis.data(), m, c[0].data(), d[0].data());
      for (std::int64_t k = 0; k < m; ++k)
      {
        EXPECT_EQ(c[k], direct.curl[k]) << k;
        EXPECT_EQ(d[k], direct.displacement[k]) << k;
      }
    }
  }
}
