// TestTensorFitBatch.cxx: Fitter::FitBatch (the batched, vectorised OLS / WLS / IWLS of
// DTITensorFitLanes.h) against the one-voxel Fit, on noisy and on awkward voxels.
#include "DTITensorFit.h"
#include "TensorFitSignals.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace
{
using dti::Tensor;
using dti::Vector3;
using dti::fit::Fitter;
using dti::fit::Method;
using dti::fit::Options;
using dti::fit::Result;
using dti::fit::Scheme;
using dti::fit::Status;

constexpr Method kMethods[] = { Method::OLS, Method::WLS, Method::IWLS, Method::NLLS };

// `count` voxels of Rician-noisy signals (SNR 20) from prolate tensors of random orientation;
// with `awkward`, every 7th voxel gets an unusable signal (0, -3, NaN or inf in turn), which
// FitBatch leaves to Fit.
std::vector<double> NoisyVoxels(const Scheme& s, int count, bool awkward)
{
  std::mt19937_64 random(7);
  std::normal_distribution<double> noise(0.0, 1000.0 / 20);
  std::uniform_real_distribution<double> angle(0, M_PI);
  std::vector<double> out;
  const double bad[] = { 0.0, -3.0, std::nan(""), HUGE_VAL };
  for (int v = 0; v < count; ++v)
  {
    const Tensor d = Rotated(Vector3(1.7e-3, 0.3e-3, 0.25e-3),
      Vector3(angle(random), angle(random), 1.0), angle(random));
    std::vector<double> signals = Signals(s, d, 1000);
    for (double& x : signals)
      x = std::hypot(x + noise(random), noise(random));
    if (awkward && v % 7 == 3)
      signals[1 + v % 5] = bad[(v / 7) % 4];
    out.insert(out.end(), signals.begin(), signals.end());
  }
  return out;
}

std::vector<Result> FitAll(const Fitter& fitter, const std::vector<double>& signals,
  bool batched, std::size_t chunk)
{
  const std::size_t volumes = fitter.VolumeCount(), count = signals.size() / volumes;
  std::vector<Result> out(count);
  Fitter::Workspace* w = Fitter::NewWorkspace();
  for (std::size_t first = 0; first < count; first += chunk)
  {
    const std::size_t size = std::min(chunk, count - first);
    if (batched)
      fitter.FitBatch(signals.data() + first * volumes, size, *w, out.data() + first);
    else
      for (std::size_t v = first; v < first + size; ++v)
        fitter.Fit(signals.data() + v * volumes, *w, out[v]);
  }
  Fitter::DeleteWorkspace(w);
  return out;
}

bool SameBits(const Result& a, const Result& b)
{
  return std::memcmp(a.d.data(), b.d.data(), sizeof(double) * 9) == 0 && a.s0 == b.s0 &&
    a.residual == b.residual && a.status == b.status;
}

Fitter Prepared(const Scheme& s, Method m, bool portable = false)
{
  Options o;
  o.method = m;
  o.portableKernel = portable;
  Fitter fitter;
  std::string error;
  EXPECT_TRUE(fitter.Prepare(s, o, error)) << error;
  return fitter;
}
} // namespace

TEST(TensorFitBatch, EqualsTheOneVoxelFitToRounding)
{
  const Scheme s = MakeScheme(2, 30, { 1000, 2000 });
  const std::vector<double> signals = NoisyVoxels(s, 403, true);
  for (Method m : kMethods)
  {
    const Fitter fitter = Prepared(s, m);
    const std::vector<Result> batch = FitAll(fitter, signals, true, 403);
    const std::vector<Result> one = FitAll(fitter, signals, false, 403);
    double worst = 0;
    for (std::size_t v = 0; v < one.size(); ++v)
    {
      ASSERT_EQ(batch[v].status, one[v].status) << "voxel " << v;
      if (v % 7 == 3 || m == Method::NLLS)
      {
        EXPECT_TRUE(SameBits(batch[v], one[v])) << "voxel " << v; // left to Fit
      }
      worst = std::max(worst, (batch[v].d - one[v].d).norm() / one[v].d.norm());
      EXPECT_NEAR(batch[v].s0, one[v].s0, 1e-11 * one[v].s0);
      EXPECT_NEAR(batch[v].residual, one[v].residual, 1e-9 * one[v].residual + 1e-15);
    }
    EXPECT_LT(worst, 1e-11) << static_cast<int>(m) << " on " << fitter.BatchKernel();
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    if (m != Method::NLLS && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))
    {
      EXPECT_EQ(fitter.BatchKernel(), "avx2-fma"); // the kernel ran, not only Fit
    }
#endif
  }
}

TEST(TensorFitBatch, AVoxelsResultDoesNotDependOnItsBatch)
{
  // The same voxels in one call, one a call, and calls of 3 and 5 (other lanes, other
  // padding): the same bits, so the filter's output does not depend on its thread count.
  const Scheme s = MakeScheme(1, 30, { 1000 });
  const std::vector<double> signals = NoisyVoxels(s, 101, true);
  for (Method m : { Method::OLS, Method::WLS, Method::IWLS })
  {
    const Fitter fitter = Prepared(s, m);
    const std::vector<Result> all = FitAll(fitter, signals, true, 101);
    for (std::size_t chunk : { 1, 3, 5 })
    {
      const std::vector<Result> split = FitAll(fitter, signals, true, chunk);
      for (std::size_t v = 0; v < all.size(); ++v)
        EXPECT_TRUE(SameBits(split[v], all[v])) << "voxel " << v << " chunk " << chunk;
    }
  }
}

TEST(TensorFitBatch, PortableKernelIsTheOneVoxelFit)
{
  const Scheme s = MakeScheme(1, 30, { 1000 });
  const std::vector<double> signals = NoisyVoxels(s, 37, false);
  const Fitter fitter = Prepared(s, Method::IWLS, true);
  EXPECT_EQ(fitter.BatchKernel(), "one voxel a call");
  const std::vector<Result> batch = FitAll(fitter, signals, true, 37);
  const std::vector<Result> one = FitAll(fitter, signals, false, 37);
  for (std::size_t v = 0; v < one.size(); ++v)
    EXPECT_TRUE(SameBits(batch[v], one[v])) << "voxel " << v;
}

TEST(TensorFitBatch, NoiseFreeTensorsAndExtremes)
{
  // Exact signals of free water, a very anisotropic tensor at b = 3000 and a tensor with a
  // negative eigenvalue, S > S0 and a tiny S0 (1e-200): recovered as by Fit.
  const Scheme s = MakeScheme(1, 64, { 1000, 3000 });
  const Tensor tensors[] = { Rotated(Vector3(3e-3, 3e-3, 3e-3), Vector3(1, 2, 3), 0.4),
    Rotated(Vector3(3e-3, 1e-5, 1e-5), Vector3(0, 1, 1), 1.1),
    Rotated(Vector3(1.5e-3, 0.5e-3, -0.2e-3), Vector3(3, 1, 0), 0.7) };
  const double s0s[] = { 1000, 2.5, 1e-200 };
  std::vector<double> signals;
  std::vector<Tensor> truth;
  for (const Tensor& d : tensors)
    for (double s0 : s0s)
    {
      const std::vector<double> one = Signals(s, d, s0);
      signals.insert(signals.end(), one.begin(), one.end());
      truth.push_back(d);
    }
  for (Method m : { Method::OLS, Method::WLS, Method::IWLS })
  {
    const Fitter fitter = Prepared(s, m);
    const std::vector<Result> batch = FitAll(fitter, signals, true, truth.size());
    for (std::size_t v = 0; v < truth.size(); ++v)
    {
      EXPECT_LT((batch[v].d - truth[v]).norm() / truth[v].norm(), 1e-10) << "voxel " << v;
      EXPECT_NEAR(batch[v].s0, s0s[v % 3], 1e-10 * s0s[v % 3]);
      EXPECT_LT(batch[v].residual, 1e-10);
      EXPECT_EQ(batch[v].status, v / 3 == 2 ? Status::NonPositiveDefinite : Status::Ok);
    }
  }
}
