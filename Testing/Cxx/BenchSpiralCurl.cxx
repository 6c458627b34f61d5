// BenchSpiralCurl.cxx: output vertices per second of dti::curl::FiberCurl (DTISpiralCurl.h).
//
// A standalone program (no gtest), Release build. Usage:
//   BenchSpiralCurl [threads=2] [repetitions=7]
// Workload: 2000 fibers of 500 vertices (1M curl vertices), steps of 0.3 mm along a gently
// curved path, tensors with random frames and DTI-like eigenvalues (1.7, 0.5, 0.3)e-3 plus noise;
// W = 1 rad/mm, 16 samples per turn (h = 0.39 mm: no resampling), and the same fibers with
// 1 mm steps (every segment split in 3: about 1M output vertices from 333k input vertices).
// Fibers are split statically over std::threads (the core is VTK-free); prints the median of the
// repetitions, in million output vertices per second, for the full curl (FiberCurl: resampling,
// eigen-analysis, frames, synthesis) and for SynthesizeFiber alone on a cached analysis (what
// vtkDTISpiralCurl runs when only the amplitude or the phase changed).
#include "DTISpiralCurl.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <thread>
#include <vector>

namespace
{
using dti::Tensor;
using dti::Vector3;

struct Fibers
{
  std::vector<Vector3> points;
  std::vector<Tensor> tensors;
  std::vector<std::int64_t> start; // fiber f: [start[f], start[f + 1])
};

Fibers MakeFibers(int count, int length, double step, std::mt19937_64& rng)
{
  std::normal_distribution<double> normal(0.0, 1.0);
  Fibers f;
  f.start.push_back(0);
  for (int i = 0; i < count; ++i)
  {
    Vector3 p(normal(rng), normal(rng), normal(rng));
    Vector3 direction = Vector3(normal(rng), normal(rng), normal(rng)).normalized();
    for (int k = 0; k < length; ++k)
    {
      f.points.push_back(p);
      Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
      q.normalize();
      const Eigen::Matrix3d r = q.toRotationMatrix();
      const Vector3 l(1.7e-3 + 1e-4 * normal(rng), 0.5e-3 + 1e-4 * normal(rng),
        0.3e-3 + 1e-4 * normal(rng));
      f.tensors.push_back(r * l.asDiagonal() * r.transpose());
      direction = (direction + 0.05 * Vector3(normal(rng), normal(rng), normal(rng))).normalized();
      p += step * direction;
    }
    f.start.push_back(static_cast<std::int64_t>(f.points.size()));
  }
  return f;
}

// Seconds for one pass over all fibers with `threads` threads. With `analysis` given, only
// SynthesizeFiber runs on it (the filter's path when only A or the phase changed).
double Pass(const dti::curl::Parameters& p, const Fibers& f, int threads,
  std::vector<double>& curl, const std::vector<std::int64_t>& offsets,
  const std::vector<dti::curl::Analysis>* analysis = nullptr)
{
  const int fibers = static_cast<int>(f.start.size()) - 1;
  const auto begin = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
  {
    pool.emplace_back([&, t] {
      dti::curl::Workspace workspace;
      for (int i = t * fibers / threads; i < (t + 1) * fibers / threads; ++i)
      {
        if (analysis)
        {
          dti::curl::SynthesizeFiber(p, i, analysis->data() + offsets[i],
            offsets[i + 1] - offsets[i], curl.data() + 3 * offsets[i], nullptr);
          continue;
        }
        dti::curl::FiberOutput out;
        out.curl = curl.data() + 3 * offsets[i];
        dti::curl::FiberCurl(p, i, f.points.data() + f.start[i], f.tensors.data() + f.start[i],
          f.start[i + 1] - f.start[i], workspace, out);
      }
    });
  }
  for (std::thread& thread : pool)
    thread.join();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
}

void Run(const char* name, const Fibers& f, int threads, int repetitions, bool synthesisOnly)
{
  dti::curl::Parameters p; // A = 2 mm, W = 1 rad/mm, 16 samples per turn
  const double h = dti::curl::MaximumSegmentLength(p);
  std::vector<std::int64_t> offsets(1, 0);
  for (std::size_t i = 0; i + 1 < f.start.size(); ++i)
    offsets.push_back(offsets.back() +
      dti::curl::ResampledCount(f.points.data() + f.start[i], f.start[i + 1] - f.start[i], h));
  std::vector<double> curl(3 * offsets.back());
  std::vector<dti::curl::Analysis> analysis;
  if (synthesisOnly)
  {
    analysis.resize(offsets.back());
    dti::curl::Workspace workspace;
    for (std::size_t i = 0; i + 1 < f.start.size(); ++i)
      dti::curl::AnalyzeFiber(p, f.points.data() + f.start[i], f.tensors.data() + f.start[i],
        f.start[i + 1] - f.start[i], workspace, analysis.data() + offsets[i], nullptr);
  }
  const std::vector<dti::curl::Analysis>* cached = synthesisOnly ? &analysis : nullptr;
  std::vector<double> seconds;
  Pass(p, f, threads, curl, offsets, cached); // warm-up
  for (int r = 0; r < repetitions; ++r)
  {
    p.randomSeed = r; // as a user changing the phase
    seconds.push_back(Pass(p, f, threads, curl, offsets, cached));
  }
  std::sort(seconds.begin(), seconds.end());
  const double median = seconds[seconds.size() / 2];
  double checksum = 0.0;
  for (double c : curl)
    checksum += c;
  std::printf("| %s | %d | %lld | %lld | %.1f | %.1f | %.1f |\n", name, threads,
    static_cast<long long>(f.points.size()), static_cast<long long>(offsets.back()),
    1e3 * median, offsets.back() / median / 1e6, offsets.back() / seconds.front() / 1e6);
  if (!std::isfinite(checksum))
    std::printf("non-finite output!\n");
}
} // namespace

int main(int argc, char** argv)
{
  const int threads = argc > 1 ? std::max(1, std::atoi(argv[1])) : 2;
  const int repetitions = argc > 2 ? std::max(1, std::atoi(argv[2])) : 7;
  std::mt19937_64 rng(42);
  const Fibers dense = MakeFibers(2000, 500, 0.3, rng);
  const Fibers sparse = MakeFibers(2000, 167, 1.0, rng);
  std::printf("| workload | threads | input vertices | output vertices | median ms | "
              "median M vertices/s | best M vertices/s |\n|---|---|---|---|---|---|---|\n");
  Run("dense (0.3 mm steps, no resampling)", dense, threads, repetitions, false);
  Run("sparse (1 mm steps, resampled x3)", sparse, threads, repetitions, false);
  Run("dense, analysis cached (new A or phase)", dense, threads, repetitions, true);
  Run("sparse, analysis cached (new A or phase)", sparse, threads, repetitions, true);
  return 0;
}
