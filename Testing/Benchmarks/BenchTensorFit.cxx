// BenchTensorFit.cxx: voxels per second of the DWI tensor fit (DTITensorFit.h), per method, on
// synthetic voxels (white-matter-like prolate tensors of random orientation, Rician noise at
// SNR 20), 1 and 2 threads (std::thread, each a contiguous range and its own Workspace).
//
//   BenchTensorFit [voxels=100000] [directions=30] [b=1000] [repeats=3]
//   BenchTensorFit --fit <scheme.txt> <signals.f64> <voxels> <method> <threads> <out.f64>
//
// The second form is the driver of Testing/Benchmarks/tensor_fit.py: scheme.txt holds one
// "b gx gy gz" line per volume, signals.f64 voxels x volumes doubles (volume fastest); it writes
// per voxel Dxx Dxy Dxz Dyy Dyz Dzz S0 status (8 doubles) and prints the in-process fit rate
// (the fastest of 5 fits).
#include "DTITensorFit.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace
{
using dti::fit::Fitter;
using dti::fit::Method;

const char* kNames[] = { "OLS", "WLS", "IWLS", "NLLS" };

// Fits voxels [0, count) on `threads` threads, by FitBatch (256 voxels a call, as the filter
// does) or by Fit one voxel at a time; out (8 per voxel) may be null. Seconds taken.
double FitAll(const Fitter& fitter, const double* signals, std::size_t count, int threads,
  double* out, bool batched = true)
{
  const std::size_t volumes = fitter.VolumeCount();
  constexpr std::size_t kChunk = 256;
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      Fitter::Workspace* w = Fitter::NewWorkspace();
      const std::size_t begin = count * t / threads, end = count * (t + 1) / threads;
      std::vector<dti::fit::Result> results(kChunk);
      double sink = 0;
      for (std::size_t first = begin; first < end; first += kChunk)
      {
        const std::size_t size = std::min(kChunk, end - first);
        if (batched)
          fitter.FitBatch(signals + first * volumes, size, *w, results.data());
        else
          for (std::size_t v = 0; v < size; ++v)
            fitter.Fit(signals + (first + v) * volumes, *w, results[v]);
        for (std::size_t v = 0; v < size && out; ++v)
        {
          const dti::fit::Result& r = results[v];
          double* o = out + 8 * (first + v);
          o[0] = r.d(0, 0), o[1] = r.d(0, 1), o[2] = r.d(0, 2), o[3] = r.d(1, 1);
          o[4] = r.d(1, 2), o[5] = r.d(2, 2), o[6] = r.s0, o[7] = static_cast<int>(r.status);
        }
        sink += results[0].d(0, 0);
      }
      if (sink == 12345.678) // keeps the fits from being optimised away
        std::puts("");
      Fitter::DeleteWorkspace(w);
    });
  for (auto& th : pool)
    th.join();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int Driver(int argc, char** argv)
{
  if (argc != 8)
  {
    std::fprintf(stderr, "usage: %s --fit scheme.txt signals.f64 voxels method threads out.f64\n",
      argv[0]);
    return 2;
  }
  dti::fit::Scheme scheme;
  std::ifstream text(argv[2]);
  double b, x, y, z;
  while (text >> b >> x >> y >> z)
  {
    scheme.bValues.push_back(b);
    scheme.directions.emplace_back(x, y, z);
  }
  const std::size_t voxels = std::strtoull(argv[4], nullptr, 10);
  const int method = std::atoi(argv[5]), threads = std::max(1, std::atoi(argv[6]));
  dti::fit::Options options;
  options.method = static_cast<Method>(method);
  Fitter fitter;
  std::string error;
  if (!fitter.Prepare(scheme, options, error))
  {
    std::fprintf(stderr, "%s: %s\n", argv[2], error.c_str());
    return 1;
  }
  std::vector<double> signals(voxels * scheme.bValues.size());
  std::ifstream in(argv[3], std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(signals.data()), signals.size() * sizeof(double)))
  {
    std::fprintf(stderr, "%s: expected %zu doubles\n", argv[3], signals.size());
    return 1;
  }
  std::vector<double> out(8 * voxels);
  // The fastest of 5 fits (the same output each time): a shared machine's hiccups left out.
  double seconds = HUGE_VAL;
  for (int r = 0; r < 5; ++r)
    seconds = std::min(seconds, FitAll(fitter, signals.data(), voxels, threads, out.data()));
  std::ofstream(argv[7], std::ios::binary)
    .write(reinterpret_cast<const char*>(out.data()), out.size() * sizeof(double));
  std::printf("voxels_per_second %.6g\n", voxels / seconds);
  return 0;
}
} // namespace

int main(int argc, char** argv)
{
  if (argc > 1 && std::string(argv[1]) == "--fit")
    return Driver(argc, argv);
  const std::size_t voxels = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 100000;
  const int directions = argc > 2 ? std::atoi(argv[2]) : 30;
  const double bValue = argc > 3 ? std::atof(argv[3]) : 1000;
  const int repeats = argc > 4 ? std::max(1, std::atoi(argv[4])) : 3;
  dti::fit::Scheme scheme;
  scheme.bValues.push_back(0);
  scheme.directions.push_back(dti::Vector3::Zero());
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < directions; ++i)
  {
    const double zz = 1 - (i + 0.5) / directions, r = std::sqrt(1 - zz * zz);
    scheme.bValues.push_back(bValue);
    scheme.directions.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), zz);
  }
  const std::size_t volumes = scheme.bValues.size();
  std::vector<double> signals(voxels * volumes);
  std::mt19937_64 random(1);
  std::normal_distribution<double> normal(0.0, 1000.0 / 20);
  std::uniform_real_distribution<double> angle(0, M_PI);
  for (std::size_t v = 0; v < voxels; ++v)
  {
    const Eigen::Matrix3d rot =
      Eigen::AngleAxisd(angle(random), Eigen::Vector3d::Random().normalized()).toRotationMatrix();
    const Eigen::Matrix3d d =
      rot * Eigen::Vector3d(1.7e-3, 0.3e-3, 0.25e-3).asDiagonal() * rot.transpose();
    for (std::size_t i = 0; i < volumes; ++i)
    {
      const dti::Vector3& g = scheme.directions[i];
      const double s = 1000 * std::exp(-scheme.bValues[i] * g.dot(d * g));
      signals[v * volumes + i] = std::hypot(s + normal(random), normal(random));
    }
  }
  std::printf("%zu voxels, %d directions, b = %g, 1 b = 0 volume, SNR 20; best of %d runs; "
              "FitBatch kernel %s\n\n",
    voxels, directions, bValue, repeats, [&] {
      Fitter f;
      std::string e;
      f.Prepare(scheme, dti::fit::Options(), e);
      return f.BatchKernel();
    }().c_str());
  std::printf("| method | 1 thread (voxels/s) | 2 threads (voxels/s) | 1 thread, Fit one voxel a "
              "call |\n|---|---|---|---|\n");
  for (int m = 0; m < 4; ++m)
  {
    dti::fit::Options options;
    options.method = static_cast<Method>(m);
    Fitter fitter;
    std::string error;
    if (!fitter.Prepare(scheme, options, error))
    {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
    double rate[3] = { 0, 0, 0 };
    for (int r = 0; r < repeats; ++r)
      for (int t = 0; t < 3; ++t)
        rate[t] = std::max(rate[t],
          voxels / FitAll(fitter, signals.data(), voxels, t == 1 ? 2 : 1, nullptr, t < 2));
    std::printf("| %s | %.3g | %.3g | %.3g |\n", kNames[m], rate[0], rate[1], rate[2]);
  }
  return 0;
}
