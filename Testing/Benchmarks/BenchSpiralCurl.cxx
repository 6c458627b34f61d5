// BenchSpiralCurl.cxx: output vertices per second of dti::curl::FiberCurl (DTISpiralCurl.h).
//
// A standalone program (no gtest), Release build. Usage:
//   BenchSpiralCurl [threads=2] [repetitions=7] [only workloads whose name contains this]
//   [fibers file]
// The fibers file adds the workload "fibers from file": fibers that
// `pvpython Testing/Benchmarks/spiral_curl_filter.py --fibers helix --dump FILE` wrote (those DTI Fiber
// Tracking makes through SlicerDMRI's helix: int64 fiber count, int64 point count, int64
// offsets[fibers + 1], double points[3 n], double tensors[9 n]).
// Workload: 2000 fibers of 500 vertices (1M curl vertices), steps of 0.3 mm along a random-walk
// path, tensors as along a tracked fiber (see MakeFibers) with DTI-like eigenvalues
// (1.7, 0.5, 0.3)e-3; W = 1 rad/mm, 16 samples per turn (h = 0.39 mm: no resampling), the same
// with 1 mm steps (every segment split in 3: about 1M output vertices from 333k input
// vertices), and dense fibers whose tensors have random frames at every vertex (worst case).
// Fibers are split statically over std::threads (the core is VTK-free); prints the median of the
// repetitions, in million output vertices per second, for the full curl (FiberCurl: resampling,
// eigen-analysis, frames, synthesis) and for SynthesizeFiber alone on a cached analysis (what
// vtkDTISpiralCurl runs when only the amplitude or the phase changed).
#include "DTIEigenSystem.h"
#include "DTISpiralCurl.h"
#include "DTIEigenWarmStart.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace
{
using dti::Tensor;

// CPU seconds of the whole process (all threads) or of the calling thread: on a shared machine
// they are steadier than wall time.
double CpuSeconds(clockid_t clock = CLOCK_PROCESS_CPUTIME_ID)
{
  timespec t;
  clock_gettime(clock, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

using dti::Vector3;

struct Fibers
{
  std::vector<Vector3> points;
  std::vector<Tensor> tensors;
  std::vector<std::int64_t> start; // fiber f: [start[f], start[f + 1])
};

// Random-walk fibers (direction noise 0.05 per step). Tensors either with random frames at
// every vertex (the worst case for the warm-started frame: every vertex goes to the full
// solver), or as along a tracked fiber: e1 along the step, e2 carried along and twisting
// 0.01 rad per step about e1, eigenvalues varying smoothly around (1.7, 0.5, 0.3)e-3.
Fibers MakeFibers(int count, int length, double step, bool tracked, std::mt19937_64& rng)
{
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 6.283185307179586);
  Fibers f;
  f.start.push_back(0);
  for (int i = 0; i < count; ++i)
  {
    Vector3 p(normal(rng), normal(rng), normal(rng));
    Vector3 direction = Vector3(normal(rng), normal(rng), normal(rng)).normalized();
    Vector3 e2 = direction.unitOrthogonal();
    const double phase = uniform(rng);
    for (int k = 0; k < length; ++k)
    {
      f.points.push_back(p);
      if (tracked)
      {
        e2 = (e2 - e2.dot(direction) * direction).normalized();
        e2 = Eigen::AngleAxisd(0.01, direction) * e2;
        const Vector3 e3 = direction.cross(e2);
        const double c = std::sin(0.05 * k + phase);
        const Vector3 l(1.7e-3 + 1e-4 * c, 0.5e-3 + 0.5e-4 * c, 0.3e-3 - 0.5e-4 * c);
        f.tensors.push_back(l[0] * direction * direction.transpose() +
          l[1] * e2 * e2.transpose() + l[2] * e3 * e3.transpose());
      }
      else
      {
        Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
        q.normalize();
        const Eigen::Matrix3d r = q.toRotationMatrix();
        const Vector3 l(1.7e-3 + 1e-4 * normal(rng), 0.5e-3 + 1e-4 * normal(rng),
          0.3e-3 + 1e-4 * normal(rng));
        f.tensors.push_back(r * l.asDiagonal() * r.transpose());
      }
      p += step * direction;
      direction = (direction + 0.05 * Vector3(normal(rng), normal(rng), normal(rng))).normalized();
    }
    f.start.push_back(static_cast<std::int64_t>(f.points.size()));
  }
  return f;
}

// Fibers from a file of Testing/Benchmarks/spiral_curl_filter.py --dump (see the file comment); empty if unreadable.
Fibers ReadFibers(const std::string& path)
{
  Fibers f;
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file)
    return f;
  std::int64_t counts[2] = { 0, 0 };
  bool ok = std::fread(counts, sizeof counts, 1, file) == 1 && counts[0] > 0 && counts[1] > 0;
  std::vector<double> points, tensors;
  if (ok)
  {
    f.start.resize(static_cast<std::size_t>(counts[0] + 1));
    points.resize(static_cast<std::size_t>(3 * counts[1]));
    tensors.resize(static_cast<std::size_t>(9 * counts[1]));
    ok = std::fread(f.start.data(), sizeof(std::int64_t), f.start.size(), file) == f.start.size() &&
      std::fread(points.data(), sizeof(double), points.size(), file) == points.size() &&
      std::fread(tensors.data(), sizeof(double), tensors.size(), file) == tensors.size() &&
      f.start.back() == counts[1];
  }
  std::fclose(file);
  if (!ok)
    return Fibers();
  for (std::int64_t i = 0; i < counts[1]; ++i)
  {
    f.points.emplace_back(points[3 * i], points[3 * i + 1], points[3 * i + 2]);
    f.tensors.push_back(Eigen::Map<const Eigen::Matrix3d>(&tensors[9 * i]).transpose());
  }
  return f;
}

// The tensors at the curl vertices of f (resampled as FiberCurl does), as fibers, for the
// statistics of the warm-started frame on what the filter actually solves.
Fibers Resampled(const Fibers& f)
{
  const double h = dti::curl::MaximumSegmentLength(dti::curl::Parameters());
  Fibers r;
  r.start.push_back(0);
  for (std::size_t i = 0; i + 1 < f.start.size(); ++i)
  {
    for (std::int64_t j = f.start[i]; j < f.start[i + 1]; ++j)
    {
      r.points.push_back(f.points[j]);
      r.tensors.push_back(f.tensors[j]);
      if (j + 1 == f.start[i + 1])
        break;
      const std::int64_t parts = dti::curl::SegmentParts((f.points[j + 1] - f.points[j]).norm(), h);
      for (std::int64_t q = 1; q < parts; ++q)
      {
        const double s = static_cast<double>(q) / static_cast<double>(parts);
        r.points.push_back((1.0 - s) * f.points[j] + s * f.points[j + 1]);
        r.tensors.push_back((1.0 - s) * f.tensors[j] + s * f.tensors[j + 1]);
      }
    }
    r.start.push_back(static_cast<std::int64_t>(r.points.size()));
  }
  return r;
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
  std::vector<double> seconds, cpu;
  Pass(p, f, threads, curl, offsets, cached); // warm-up
  for (int r = 0; r < repetitions; ++r)
  {
    p.randomSeed = r; // as a user changing the phase
    const double cpu0 = CpuSeconds();
    seconds.push_back(Pass(p, f, threads, curl, offsets, cached));
    cpu.push_back(CpuSeconds() - cpu0);
  }
  std::sort(seconds.begin(), seconds.end());
  std::sort(cpu.begin(), cpu.end());
  const double median = seconds[seconds.size() / 2];
  double checksum = 0.0;
  for (double c : curl)
    checksum += c;
  std::printf("| %s | %d | %lld | %lld | %.1f | %.1f | %.1f | %.0f |\n", name, threads,
    static_cast<long long>(f.points.size()), static_cast<long long>(offsets.back()),
    1e3 * median, offsets.back() / median / 1e6, offsets.back() / seconds.front() / 1e6,
    1e9 * cpu[cpu.size() / 2] / offsets.back());
  if (!std::isfinite(checksum))
    std::printf("non-finite output!\n");
}

// How the warm-started frame fares on the fibers' own tensors (no resampling): the share of
// vertices it solves, its mean number of steps per vertex, and one thread's ns per tensor of
// the eigen-analysis alone (median of `repetitions`) for the full solver at every vertex, one
// warm chain per fiber (WarmEigenSystem), and the fiber cut into lockstep runs
// (FiberEigenSystems, what AnalyzeFiber runs); thread CPU time.
void EigenTimings(const char* name, const Fibers& f, int repetitions)
{
  const std::size_t n = f.tensors.size();
  std::vector<dti::EigenSystem> out(n);
  std::vector<double> full, chain, lanes;
  dti::WarmFrame statistics;
  auto seconds = [](auto&& work) {
    const double begin = CpuSeconds(CLOCK_THREAD_CPUTIME_ID);
    work();
    return CpuSeconds(CLOCK_THREAD_CPUTIME_ID) - begin;
  };
  for (int r = 0; r < repetitions; ++r)
  {
    full.push_back(seconds([&] {
      for (std::size_t k = 0; k < n; ++k)
        out[k] = dti::ComputeEigenSystem(f.tensors[k]);
    }));
    chain.push_back(seconds([&] {
      for (std::size_t i = 0; i + 1 < f.start.size(); ++i)
      {
        dti::WarmFrame frame;
        for (std::int64_t k = f.start[i]; k < f.start[i + 1]; ++k)
          out[k] = dti::WarmEigenSystem(f.tensors[k], frame);
      }
    }));
    statistics = dti::WarmFrame();
    lanes.push_back(seconds([&] {
      for (std::size_t i = 0; i + 1 < f.start.size(); ++i)
        dti::FiberEigenSystems(f.tensors.data() + f.start[i], f.start[i + 1] - f.start[i],
          out.data() + f.start[i], &statistics);
    }));
  }
  auto median = [n](std::vector<double>& t) {
    std::sort(t.begin(), t.end());
    return 1e9 * t[t.size() / 2] / n;
  };
  const double vertices = static_cast<double>(statistics.warmCount + statistics.fullCount);
  std::printf("%s: warm-started on %.1f%% of the vertices, %.2f steps per vertex; ns per "
              "tensor: full solver %.1f, one warm chain %.1f, lockstep runs %.1f\n",
    name, 100.0 * statistics.warmCount / vertices, statistics.stepCount / vertices,
    median(full), median(chain), median(lanes));
}
} // namespace

int main(int argc, char** argv)
{
  const int threads = argc > 1 ? std::max(1, std::atoi(argv[1])) : 2;
  // DTI_WARM_STEP=sse2|avx2|fma times one build of the warm eigen step (default: the one the
  // plugin uses, dti::WarmStep::Fastest).
  if (const char* step = std::getenv("DTI_WARM_STEP"))
  {
    const std::string s = step;
    const auto which = s == "sse2" ? dti::WarmStep::Sse2
      : s == "avx2"                ? dti::WarmStep::Avx2
      : s == "fma"                 ? dti::WarmStep::Fma
                                   : dti::WarmStep::Fastest;
    if (!dti::UseWarmStep(which))
    {
      std::fprintf(stderr, "DTI_WARM_STEP=%s: not on this CPU or build\n", step);
      return 1;
    }
    std::printf("warm step: %s\n", step);
  }
  const int repetitions = argc > 2 ? std::max(1, std::atoi(argv[2])) : 7;
  // Optional: only the workloads whose name contains this (for profiling one of them).
  const std::string only = argc > 3 ? argv[3] : "";
  auto chosen = [&](const char* name) { return std::string(name).find(only) != std::string::npos; };
  std::mt19937_64 rng(42);
  const Fibers dense = MakeFibers(2000, 500, 0.3, true, rng);
  const Fibers sparse = MakeFibers(2000, 167, 1.0, true, rng);
  const Fibers random = MakeFibers(2000, 500, 0.3, false, rng);
  const Fibers file = argc > 4 ? ReadFibers(argv[4]) : Fibers();
  if (argc > 4 && file.points.empty())
  {
    std::fprintf(stderr, "Cannot read fibers from %s\n", argv[4]);
    return 1;
  }
  if (only.empty())
  {
    EigenTimings("tracked-like dense", dense, repetitions);
    EigenTimings("tracked-like sparse (input vertices)", sparse, repetitions);
    EigenTimings("random frames", random, repetitions);
  }
  if (!file.points.empty())
    EigenTimings("fibers from file (at the curl vertices)", Resampled(file), repetitions);
  std::printf("| workload | threads | input vertices | output vertices | median ms | "
              "median M vertices/s | best M vertices/s | median CPU ns / vertex (all threads) |\n"
              "|---|---|---|---|---|---|---|---|\n");
  if (chosen("tracked-like, dense (0.3 mm steps, no resampling)"))
    Run("tracked-like, dense (0.3 mm steps, no resampling)", dense, threads, repetitions, false);
  if (chosen("tracked-like, sparse (1 mm steps, resampled x3)"))
    Run("tracked-like, sparse (1 mm steps, resampled x3)", sparse, threads, repetitions, false);
  if (chosen("random frames, dense (full solver at every vertex)"))
    Run("random frames, dense (full solver at every vertex)", random, threads, repetitions, false);
  if (chosen("dense, analysis cached (new A or phase)"))
    Run("dense, analysis cached (new A or phase)", dense, threads, repetitions, true);
  if (chosen("sparse, analysis cached (new A or phase)"))
    Run("sparse, analysis cached (new A or phase)", sparse, threads, repetitions, true);
  if (!file.points.empty() && chosen("fibers from file"))
    Run("fibers from file", file, threads, repetitions, false);
  return 0;
}
