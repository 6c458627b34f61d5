// TestEigenWarmStart.cxx: the fast kernels of the spiral curls' first execution: the
// warm-started eigen-analysis along fibers (DTIEigenWarmStart.h) keeps the contract of
// dti::ComputeEigenSystem and its accuracy, and SinCos (DTISpiralCurl.h) is within an ulp.
// Errors are measured against a long-double solution of each tensor and printed, so that
// docs/spiral-curl.md can quote them; the bounds asserted are a few times the measured ones.
#include "DTIEigenSystem.h"
#include "DTIEigenWarmStart.h"
#include "DTISpiralCurl.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace
{
using dti::EigenSystem;
using dti::Tensor;
using dti::Vector3;
namespace curl = dti::curl; // SinCos
using namespace dti; // the warm start's WarmFrame, WarmEigenSystem, FiberEigenSystems

Tensor FromFrame(const Eigen::Matrix3d& frame, const Vector3& l)
{
  return frame * l.asDiagonal() * frame.transpose();
}

// Tensors as along a tracked fiber: e1 along a random-walk direction (0.05 noise per step),
// e2 carried along and twisting `twist` rad per step, smooth DTI-like eigenvalues.
std::vector<Tensor> TrackedFiber(int n, double noise, double twist, std::mt19937_64& rng)
{
  std::normal_distribution<double> normal(0.0, 1.0);
  Vector3 direction = Vector3(normal(rng), normal(rng), normal(rng)).normalized();
  Vector3 e2 = direction.unitOrthogonal();
  const double phase = 6.0 * std::abs(normal(rng));
  std::vector<Tensor> tensors;
  for (int k = 0; k < n; ++k)
  {
    e2 = (e2 - e2.dot(direction) * direction).normalized();
    e2 = Eigen::AngleAxisd(twist, direction) * e2;
    Eigen::Matrix3d frame;
    frame << direction, e2, direction.cross(e2);
    const double c = std::sin(0.05 * k + phase);
    tensors.push_back(
      FromFrame(frame, Vector3(1.7e-3 + 1e-4 * c, 0.5e-3 + 0.5e-4 * c, 0.3e-3 - 0.5e-4 * c)));
    direction = (direction + noise * Vector3(normal(rng), normal(rng), normal(rng))).normalized();
  }
  return tensors;
}

// The long-double eigen-analysis of d: descending values, vectors as columns.
struct Exact
{
  Eigen::Matrix<long double, 3, 1> values;
  Eigen::Matrix<long double, 3, 3> vectors;
};

Exact ExactEigen(const Tensor& d)
{
  Eigen::Matrix<long double, 3, 3> a = d.cast<long double>();
  a = (0.5L * (a + a.transpose())).eval();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<long double, 3, 3>> es(a);
  Exact x;
  for (int i = 0; i < 3; ++i)
  {
    x.values[i] = es.eigenvalues()[2 - i];
    x.vectors.col(i) = es.eigenvectors().col(2 - i);
  }
  return x;
}

// Angle between the axes of unit vector v and exact unit vector x (sign ignored).
double AxisAngle(const Vector3& v, const Eigen::Matrix<long double, 3, 1>& x)
{
  const Eigen::Matrix<long double, 3, 1> w = v.cast<long double>();
  return static_cast<double>(std::atan2(w.cross(x).norm(), std::abs(w.dot(x))));
}

// The contract of DTIEigenSystem.h on one result.
void ExpectContract(const EigenSystem& es, const char* what)
{
  ASSERT_EQ(es.status, dti::EigenStatus::Ok) << what;
  EXPECT_GE(es.values[0], es.values[1]) << what;
  EXPECT_GE(es.values[1], es.values[2]) << what;
  const Eigen::Matrix3d& v = es.vectors;
  // 16 eps: the full solver's own results reach 8 eps (its Iterative path, near degeneracy).
  EXPECT_LT(
    (v.transpose() * v - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 16 * DBL_EPSILON)
    << what;
  EXPECT_NEAR(v.determinant(), 1.0, 16 * DBL_EPSILON) << what;
  EXPECT_LT((v.col(2) - v.col(0).cross(v.col(1))).cwiseAbs().maxCoeff(), 4 * DBL_EPSILON) << what;
  for (int c = 0; c < 2; ++c)
  {
    int k = 0;
    for (int i = 1; i < 3; ++i)
      if (std::abs(v(i, c)) > std::abs(v(k, c)))
        k = i;
    EXPECT_GT(v(k, c), 0.0) << what << ": sign convention of column " << c;
  }
}

struct Errors
{
  double angle[3] = { 0, 0, 0 }; // worst axis angle of e1, e2, e3 (rad)
  double value = 0;              // worst |l - exact| / max|l|
  // Worst angle error times the relative gap of that vector, in units of eps.
  double scaledAngle = 0;

  void Add(const EigenSystem& es, const Exact& x)
  {
    const long double scale = std::max(std::abs(x.values[0]), std::abs(x.values[2]));
    for (int i = 0; i < 3; ++i)
    {
      const double a = AxisAngle(es.vectors.col(i), x.vectors.col(i));
      angle[i] = std::max(angle[i], a);
      long double gap = std::numeric_limits<long double>::infinity();
      if (i > 0)
        gap = std::min(gap, x.values[i - 1] - x.values[i]);
      if (i < 2)
        gap = std::min(gap, x.values[i] - x.values[i + 1]);
      scaledAngle = std::max(scaledAngle, static_cast<double>(a * gap / scale) / DBL_EPSILON);
      value = std::max(value,
        static_cast<double>(
          std::abs(static_cast<long double>(es.values[i]) - x.values[i]) / scale));
    }
  }
};

std::vector<EigenSystem> Warm(const std::vector<Tensor>& d, WarmFrame* statistics = nullptr)
{
  std::vector<EigenSystem> out(d.size());
  FiberEigenSystems(d.data(), static_cast<std::int64_t>(d.size()), out.data(), statistics);
  return out;
}

bool SameBits(const EigenSystem& a, const EigenSystem& b)
{
  return std::memcmp(a.values.data(), b.values.data(), sizeof(double) * 3) == 0 &&
    std::memcmp(a.vectors.data(), b.vectors.data(), sizeof(double) * 9) == 0 &&
    a.status == b.status && a.e1Defined == b.e1Defined && a.e3Defined == b.e3Defined;
}
} // namespace

// DTI-like tracked fibers: nearly every vertex is solved warm, as accurately as the full solver.
TEST(EigenWarmStart, TrackedFibersAsAccurateAsFullSolver)
{
  std::mt19937_64 rng(7);
  Errors warm, full;
  WarmFrame statistics;
  for (int f = 0; f < 200; ++f)
  {
    const auto d = TrackedFiber(500, 0.05, 0.01, rng);
    const auto out = Warm(d, &statistics);
    for (std::size_t k = 0; k < d.size(); ++k)
    {
      ExpectContract(out[k], "tracked");
      const Exact x = ExactEigen(d[k]);
      warm.Add(out[k], x);
      full.Add(dti::ComputeEigenSystem(d[k]), x);
    }
  }
  const double share = static_cast<double>(statistics.warmCount) /
    static_cast<double>(statistics.warmCount + statistics.fullCount);
  std::printf("tracked fibers: warm on %.2f%% of 100000 vertices, %.2f steps per vertex\n"
              "  worst angle e1 e2 e3 (rad): warm %.2e %.2e %.2e, full solver %.2e %.2e %.2e\n"
              "  worst eigenvalue error / max|l|: warm %.2e, full solver %.2e\n",
    100 * share,
    static_cast<double>(statistics.stepCount) / (statistics.warmCount + statistics.fullCount),
    warm.angle[0], warm.angle[1], warm.angle[2], full.angle[0], full.angle[1], full.angle[2],
    warm.value, full.value);
  EXPECT_GT(share, 0.95);
  for (int i = 0; i < 3; ++i)
    EXPECT_LT(warm.angle[i], std::max(4 * full.angle[i], 1e-14)) << "e" << i + 1;
  EXPECT_LT(warm.value, std::max(4 * full.value, 4 * DBL_EPSILON));
}

// Random frames turning slowly while one gap closes geometrically from 0.5 to 1e-13 (relative),
// scales from 1e-300 to 1e300: the angle error stays ~eps / gap like the full solver's, the
// degeneracy flags are the full solver's, and below kWarmMinimumGap the result is the full
// solver's bit for bit.
TEST(EigenWarmStart, ClosingGapsKeepTheContract)
{
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  Errors warm, full;
  int warmUsed = 0;
  for (int trial = 0; trial < 60; ++trial)
  {
    const int upper = trial % 2; // which gap closes: l1 - l2 or l2 - l3
    const double scale = std::pow(10.0, -300 + 600 * (trial / 59.0));
    Eigen::Matrix3d frame = Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng))
                              .normalized()
                              .toRotationMatrix();
    std::vector<Tensor> d;
    std::vector<double> gaps;
    for (int k = 0; k < 400; ++k)
    {
      const double g = 0.5 * std::pow(2e-13, k / 399.0);
      const Vector3 l = upper ? Vector3(1.0, 1.0 - g, 0.2) : Vector3(1.0, 0.4, 0.4 - g);
      d.push_back(FromFrame(frame, scale * l));
      gaps.push_back(g);
      const Vector3 axis = Vector3(normal(rng), normal(rng), normal(rng)).normalized();
      frame = Eigen::AngleAxisd(0.02, axis).toRotationMatrix() * frame;
    }
    const auto out = Warm(d);
    WarmFrame chain;
    for (std::size_t k = 0; k < d.size(); ++k)
    {
      ExpectContract(out[k], "closing gap");
      const EigenSystem reference = dti::ComputeEigenSystem(d[k]);
      EXPECT_EQ(out[k].e1Defined, reference.e1Defined) << trial << " " << k;
      EXPECT_EQ(out[k].e3Defined, reference.e3Defined) << trial << " " << k;
      if (gaps[k] < 0.9 * kWarmMinimumGap)
      {
        EXPECT_TRUE(SameBits(out[k], reference)) << trial << " " << k;
      }
      const std::int64_t before = chain.warmCount;
      WarmEigenSystem(d[k], chain);
      warmUsed += static_cast<int>(chain.warmCount - before);
      const Exact x = ExactEigen(d[k]);
      if (gaps[k] > 1e-10)
      {
        warm.Add(out[k], x);
        full.Add(reference, x);
      }
    }
  }
  std::printf("closing gaps: warm on %d of 24000 vertices; worst angle * relative gap / eps: "
              "warm %.2f, full solver %.2f; worst eigenvalue error / max|l|: warm %.2e, full "
              "solver %.2e\n",
    warmUsed, warm.scaledAngle, full.scaledAngle, warm.value, full.value);
  EXPECT_GT(warmUsed, 5000);
  EXPECT_LT(warm.scaledAngle, std::max(4 * full.scaledAngle, 8.0));
  EXPECT_LT(warm.value, std::max(4 * full.value, 8 * DBL_EPSILON));
}

// D and 2^j D give bit-identical frames and exactly scaled eigenvalues, warm or not.
TEST(EigenWarmStart, ScaleInvariant)
{
  std::mt19937_64 rng(3);
  const auto d = TrackedFiber(300, 0.05, 0.01, rng);
  const auto out = Warm(d);
  for (int j : { -900, -40, 7, 900 })
  {
    std::vector<Tensor> scaled;
    for (const Tensor& t : d)
      scaled.push_back(std::ldexp(1.0, j) * t);
    const auto s = Warm(scaled);
    for (std::size_t k = 0; k < d.size(); ++k)
    {
      ASSERT_EQ(std::memcmp(s[k].vectors.data(), out[k].vectors.data(), sizeof(double) * 9), 0)
        << j << " " << k;
      for (int i = 0; i < 3; ++i)
        ASSERT_EQ(s[k].values[i], std::ldexp(out[k].values[i], j)) << j << " " << k;
    }
  }
}

// A random frame at every vertex: (nearly) every warm step is refused and the results are the
// full solver's. Two minor eigenvalues that swap order along a smooth fiber: sorted, accurate.
TEST(EigenWarmStart, JumpsAndSwapsFallBackToTheFullSolver)
{
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Tensor> jumps;
  for (int k = 0; k < 300; ++k)
  {
    const Eigen::Matrix3d r = Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng))
                                .normalized()
                                .toRotationMatrix();
    jumps.push_back(FromFrame(r, Vector3(1.7, 0.5, 0.3)));
  }
  WarmFrame statistics;
  const auto out = Warm(jumps, &statistics);
  Errors jumped;
  for (std::size_t k = 0; k < jumps.size(); ++k)
  {
    ExpectContract(out[k], "jumps");
    jumped.Add(out[k], ExactEigen(jumps[k]));
  }
  // (A random frame can fall within reach of the previous one now and then.)
  EXPECT_LE(statistics.warmCount, 3);
  EXPECT_LT(jumped.scaledAngle, 8.0);
  EXPECT_LT(jumped.value, 8 * DBL_EPSILON);

  // l2 and l3 cross: (1, 0.5 + x, 0.5 - x) with x from 0.2 to -0.2 along a fixed frame.
  const Eigen::Matrix3d frame =
    Eigen::AngleAxisd(0.7, Vector3(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<Tensor> swap;
  for (int k = 0; k < 200; ++k)
  {
    const double x = 0.2 - 0.4 * k / 199.0;
    swap.push_back(FromFrame(frame, Vector3(1.0, 0.5 + x, 0.5 - x)));
  }
  const auto swapped = Warm(swap);
  Errors errors;
  for (std::size_t k = 0; k < swap.size(); ++k)
  {
    ExpectContract(swapped[k], "swap");
    errors.Add(swapped[k], ExactEigen(swap[k]));
  }
  EXPECT_LT(errors.value, 8 * DBL_EPSILON);
  EXPECT_LT(errors.scaledAngle, 8.0);
}

// NaN, Inf, zero and negative-definite tensors in the middle of a fiber: the full solver's
// statuses; the warm chain continues after them; identical tensors give identical results.
TEST(EigenWarmStart, BadTensorsDuplicatesAndDeterminism)
{
  std::mt19937_64 rng(9);
  auto d = TrackedFiber(200, 0.05, 0.01, rng);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  d[50](1, 2) = nan;
  d[51] = Tensor::Zero();
  d[52](0, 0) = std::numeric_limits<double>::infinity();
  d[53] = -d[53];
  d[54] = d[55];
  const auto out = Warm(d);
  EXPECT_EQ(out[50].status, dti::EigenStatus::NonFinite);
  EXPECT_EQ(out[51].status, dti::EigenStatus::Zero);
  EXPECT_EQ(out[52].status, dti::EigenStatus::NonFinite);
  EXPECT_TRUE(SameBits(out[53], dti::ComputeEigenSystem(d[53]))); // the order jumps: full
  EXPECT_TRUE(SameBits(out[54], out[55]));
  Errors errors;
  for (std::size_t k = 54; k < d.size(); ++k)
  {
    ExpectContract(out[k], "after bad tensors");
    errors.Add(out[k], ExactEigen(d[k]));
  }
  EXPECT_LT(errors.scaledAngle, 8.0);
  // Deterministic, and every run of FiberEigenSystems is WarmEigenSystem along that run.
  const auto again = Warm(d);
  const int lanes = WarmLanes(static_cast<std::int64_t>(d.size()));
  EXPECT_EQ(lanes, 4);
  for (int c = 0; c < lanes; ++c)
  {
    WarmFrame chain;
    for (std::size_t k = c * d.size() / lanes; k < (c + 1) * d.size() / lanes; ++k)
    {
      EXPECT_TRUE(SameBits(again[k], out[k])) << k;
      EXPECT_TRUE(SameBits(WarmEigenSystem(d[k], chain), out[k])) << k;
    }
  }
  EXPECT_EQ(WarmLanes(0), 1);
  EXPECT_EQ(WarmLanes(31), 1);
  EXPECT_EQ(WarmLanes(32), 2);
}

// Every build of the lockstep step this CPU can run (SSE2, AVX2, AVX2 with FMA; the fastest is
// what the filter uses, so the others would otherwise go untested here): each is as accurate as
// the full solver on tracked fibers, SSE2 and AVX2 agree bit for bit, FMA agrees with them to
// rounding, and WarmEigenSystem runs the same build as FiberEigenSystems.
TEST(EigenWarmStart, StepBuildsAgree)
{
  struct Restore
  {
    ~Restore() { UseWarmStep(WarmStep::Fastest); }
  } restore;
  std::mt19937_64 rng(11);
  std::vector<std::vector<Tensor>> fibers;
  for (int f = 0; f < 40; ++f)
    fibers.push_back(TrackedFiber(500, 0.05, 0.01, rng));
  const WarmStep builds[3] = { WarmStep::Sse2, WarmStep::Avx2,
    WarmStep::Fma };
  const char* names[3] = { "SSE2", "AVX2", "FMA" };
  std::vector<std::vector<EigenSystem>> results[3];
  bool ran[3] = {};
  for (int b = 0; b < 3; ++b)
  {
    ran[b] = UseWarmStep(builds[b]);
    if (!ran[b])
      continue;
    Errors errors;
    for (const auto& d : fibers)
    {
      results[b].push_back(Warm(d));
      WarmFrame chain; // one run (a fiber of 500 has four: compare the first)
      for (std::size_t k = 0; k < d.size() / 4; ++k)
        EXPECT_TRUE(SameBits(WarmEigenSystem(d[k], chain), results[b].back()[k]))
          << names[b] << " " << k;
      for (std::size_t k = 0; k < d.size(); ++k)
      {
        ExpectContract(results[b].back()[k], names[b]);
        errors.Add(results[b].back()[k], ExactEigen(d[k]));
      }
    }
    std::printf("%s step: worst angle e1 e2 e3 %.2e %.2e %.2e rad, eigenvalues %.2e\n",
      names[b], errors.angle[0], errors.angle[1], errors.angle[2], errors.value);
    EXPECT_LT(errors.angle[0], 1e-15) << names[b];
    EXPECT_LT(errors.angle[1], 1e-14) << names[b];
    EXPECT_LT(errors.angle[2], 1e-14) << names[b];
    EXPECT_LT(errors.value, 4 * DBL_EPSILON) << names[b];
  }
  ASSERT_TRUE(ran[0]) << "the SSE2 step is always there";
  for (int b = 1; b < 3; ++b)
  {
    if (!ran[b])
    {
      std::printf("%s step: not available on this CPU or build\n", names[b]);
      continue;
    }
    double angle = 0.0, value = 0.0;
    for (std::size_t f = 0; f < fibers.size(); ++f)
    {
      for (std::size_t k = 0; k < fibers[f].size(); ++k)
      {
        const EigenSystem& x = results[0][f][k];
        const EigenSystem& y = results[b][f][k];
        if (b == 1)
          EXPECT_TRUE(SameBits(x, y)) << "SSE2 and AVX2 differ at fiber " << f << " vertex " << k;
        for (int i = 0; i < 3; ++i)
        {
          // sin of the angle between the axes (acos of the dot is too coarse near 0)
          angle = std::max(angle, x.vectors.col(i).cross(y.vectors.col(i)).norm());
          value = std::max(value, std::abs(x.values[i] - y.values[i]) / std::abs(x.values[0]));
        }
      }
    }
    std::printf("%s step against SSE2: largest angle %.2e rad, eigenvalue %.2e\n", names[b],
      angle, value);
    EXPECT_LT(angle, 2e-14) << names[b];
    EXPECT_LT(value, 4 * DBL_EPSILON) << names[b];
  }
  // The default build (what the curl filter runs) gives the SSE2 bits, on any x86-64 CPU.
  ASSERT_TRUE(UseWarmStep(WarmStep::Fastest));
  for (std::size_t f = 0; f < fibers.size(); ++f)
  {
    const std::vector<EigenSystem> fastest = Warm(fibers[f]);
    for (std::size_t k = 0; k < fibers[f].size(); ++k)
      ASSERT_TRUE(SameBits(fastest[k], results[0][f][k])) << "default != SSE2 at " << f << " " << k;
  }
}

// The vectorizable sin / cos of SynthesizeFiber (DTISpiralCurl.h): within ~1 ulp of the exact
// values over [-kSinCosLimit, kSinCosLimit], near multiples of pi/2 too (absolute error there).
// The reduction carries pi/2 in three parts (about 118 bits), so that the reduced argument of an x
// next to a zero of sin or cos (x = k pi/2 + r, r as small as 1e-15 for |x| <= kSinCosLimit) keeps
// an absolute error near 1e-31 but not all its relative bits: there the value is held to an
// absolute bound (what the curl's offsets, amplitude x sin, feel), elsewhere to 3 ulp. (The
// reduced argument is rounded once before the kernels, whose own error is below 1 ulp: 2.3 ulp
// measured. fdlibm's tail argument would buy the last ulp at the cost of the curl's bits.)
TEST(EigenWarmStart, SinCosWithinThreeUlpAwayFromZeros)
{
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> uniform(-curl::kSinCosLimit, curl::kSinCosLimit);
  std::vector<double> x;
  for (int i = 0; i < 200000; ++i)
    x.push_back(uniform(rng));
  for (int k = -20; k <= 20; ++k)
    for (double e : { -1e-9, 0.0, 1e-9 })
      x.push_back(k * 1.5707963267948966 + e);
  for (double v : { 0.0, -0.0, 1e-300, 0.7853981633974483, 3.0, 6.283185307179586, 99999.9 })
    x.push_back(v);
  std::vector<double> s(x.size()), c(x.size());
  curl::SinCos(x.data(), static_cast<std::int64_t>(x.size()), s.data(), c.data());
  // Error in units in the last place of the exact value (its double's ulp).
  auto ulps = [](double computed, long double exact) {
    const double rounded = static_cast<double>(exact);
    const double ulp = std::nextafter(std::abs(rounded), HUGE_VAL) - std::abs(rounded);
    return static_cast<double>(std::abs(static_cast<long double>(computed) - exact) / ulp);
  };
  constexpr double kNearZero = 1.0 / 1024; // |value| below: absolute bound
  double worstUlps = 0.0, worstAbsolute = 0.0;
  std::size_t at = 0, nearZero = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    const long double exact[2] = { std::sin(static_cast<long double>(x[i])),
      std::cos(static_cast<long double>(x[i])) };
    const double computed[2] = { s[i], c[i] };
    for (int j = 0; j < 2; ++j)
    {
      if (std::abs(exact[j]) < kNearZero)
      {
        ++nearZero;
        worstAbsolute = std::max(worstAbsolute,
          static_cast<double>(std::abs(static_cast<long double>(computed[j]) - exact[j])));
      }
      else if (ulps(computed[j], exact[j]) > worstUlps)
        worstUlps = ulps(computed[j], exact[j]), at = i;
    }
  }
  std::printf("SinCos: worst %.3f ulp (at x = %.17g) over %zu arguments; worst absolute error "
              "%.2e over the %zu values below %g\n",
    worstUlps, x[at], x.size(), worstAbsolute, nearZero, kNearZero);
  EXPECT_LT(worstUlps, 3.0);
  EXPECT_GT(nearZero, 100u); // the arguments next to k pi/2 were there
  EXPECT_LT(worstAbsolute, 1e-18);
}
