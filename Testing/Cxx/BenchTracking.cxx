// BenchTracking.cxx: error against run time of the tracker's integrators (issue 4).
//
// Workload (the target): Circles phantom, 64 x 64 x 8 voxels of 1 mm, eigenvalues
// (1.7, 0.3, 0.3) e-3 mm^2/s; 1000 seeds at radii 2-28 mm (z = 0, golden-angle azimuths);
// 60 mm each way; error = distance of every fiber point to the exact circle through its seed.
// Every fixed-step integrator at several steps, the adaptive one at several tolerances, on the
// 1 mm grid, on refined grids (0.5, 0.25 mm: the interpolation error shrinks) and on the
// closed-form field (no interpolation: the integration error alone). Timing: the tracking loop
// in the process (1 and 2 threads, each seed's points into a reused buffer), median of
// --repeat runs. Output: CSV on stdout, one row per configuration.
//
// Usage: BenchTracking [--repeat N] [--quick]
#include "DTITensorField.h"
#include "DTITracker.h"

#include "TrackingTestFields.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace
{
using dti::Integrator;
using dti::Vector3;

struct SeedSet
{
  std::vector<Vector3> seeds;
  std::vector<double> radii;
};

SeedSet Seeds(int n)
{
  SeedSet s;
  const double golden = dtitest::kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i)
  {
    const double r = 2.0 + 26.0 * i / (n - 1);
    const double a = golden * i;
    s.seeds.emplace_back(r * std::cos(a), r * std::sin(a), 0.0);
    s.radii.push_back(r);
  }
  return s;
}

struct Result
{
  double seconds = 0.0;
  double cpuSeconds = 0.0; ///< process CPU time (all threads): load-independent throughput
  std::size_t points = 0, fibers = 0;
  long steps = 0;
  double meanError = 0.0, maxError = 0.0;
};

template <class Field>
Result Run(const Field& field, const dti::TrackingParameters& p, const SeedSet& s, int threads,
  bool measure)
{
  const dti::Tracker<Field> tracker(field, p);
  // One cache-line-aligned slot per thread: the buffers' vector headers (written at every
  // point) and the counters of neighbouring threads must not share a cache line, or the
  // second thread buys nothing (measured: 2 threads were no faster than 1).
  struct alignas(64) Slot
  {
    dti::FiberBuffer buffer;
    Result result;
  };
  std::vector<Slot> slots(threads);
  auto work = [&](int t) {
    dti::FiberBuffer& b = slots[t].buffer;
    Result& r = slots[t].result;
    double sum = 0.0, worst = 0.0;
    for (std::size_t i = t; i < s.seeds.size(); i += threads)
    {
      b.Clear();
      const dti::FiberResult f = tracker.Track(s.seeds[i], b);
      r.points += b.PointCount();
      r.steps += f.steps;
      r.fibers += f.kept ? 1 : 0;
      if (measure)
      {
        for (std::size_t k = 0; k < b.PointCount(); ++k)
        {
          const double e = dtitest::CircleDistance(dtitest::PointOf(b, k), s.radii[i], 0.0);
          sum += e;
          worst = std::max(worst, e);
        }
      }
    }
    r.meanError = sum;
    r.maxError = worst;
  };
  const std::clock_t cpuStart = std::clock();
  const auto start = std::chrono::steady_clock::now();
  if (threads == 1)
  {
    work(0);
  }
  else
  {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back(work, t);
    for (auto& th : pool)
      th.join();
  }
  Result total;
  total.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  total.cpuSeconds = static_cast<double>(std::clock() - cpuStart) / CLOCKS_PER_SEC;
  for (const Slot& slot : slots)
  {
    const Result& r = slot.result;
    total.points += r.points;
    total.fibers += r.fibers;
    total.steps += r.steps;
    total.meanError += r.meanError;
    total.maxError = std::max(total.maxError, r.maxError);
  }
  total.meanError /= std::max<std::size_t>(1, total.points);
  return total;
}

const char* MethodName(Integrator m)
{
  switch (m)
  {
    case Integrator::Euler:
      return "euler";
    case Integrator::RungeKutta2:
      return "rk2";
    case Integrator::RungeKutta4:
      return "rk4";
    case Integrator::RungeKutta45:
      return "rk45";
  }
  return "?";
}
} // namespace

int main(int argc, char** argv)
{
  int repeat = 5;
  bool quick = false;
  for (int i = 1; i < argc; ++i)
  {
    if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--quick"))
      quick = true;
  }
  const SeedSet seeds = Seeds(1000);
  dti::TrackingParameters base;
  base.maximumLength = 60.0;
  base.maximumAngle = 90.0;
  base.threshold = 0.1;
  base.maximumSteps = 100000;
  base.minimumStepSize = 1e-3;
  base.maximumStepSize = 4.0;

  std::printf("field,method,step_mm,tolerance_mm,threads,seconds,points,fibers,steps,"
              "points_per_s,mm_per_s,mean_error_mm,max_error_mm,cpu_seconds,points_per_cpu_s\n");
  auto report = [&](const char* field, Integrator m, double step, double tol, int threads,
                  const Result& r) {
    std::printf("%s,%s,%g,%g,%d,%.6f,%zu,%zu,%ld,%.4g,%.4g,%.4e,%.4e,%.6f,%.4g\n", field,
      MethodName(m), step, tol, threads, r.seconds, r.points, r.fibers, r.steps,
      r.points / r.seconds, r.steps * (m == Integrator::RungeKutta45 ? 0.0 : step) / r.seconds,
      r.meanError, r.maxError, r.cpuSeconds, r.points / std::max(r.cpuSeconds, 1e-9));
    std::fflush(stdout);
  };
  struct Grid
  {
    const char* name;
    double spacing;
  };
  std::vector<Grid> grids = { { "grid1mm", 1.0 }, { "grid0.5mm", 0.5 }, { "grid0.25mm", 0.25 } };
  const std::vector<double> steps = quick ? std::vector<double>{ 0.5 }
                                          : std::vector<double>{ 2.0, 1.0, 0.5, 0.25, 0.125 };
  const std::vector<double> tolerances = quick ? std::vector<double>{ 1e-4 }
                                               : std::vector<double>{ 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7 };
  auto sweep = [&](const auto& field, const char* name, bool timeIt) {
    for (Integrator m : { Integrator::Euler, Integrator::RungeKutta2, Integrator::RungeKutta4,
           Integrator::RungeKutta45 })
    {
      const bool adaptive = m == Integrator::RungeKutta45;
      for (double x : adaptive ? tolerances : steps)
      {
        dti::TrackingParameters p = base;
        p.integrator = m;
        p.stepSize = adaptive ? 0.5 : x;
        p.tolerance = adaptive ? x : 0.0;
        const Result accuracy = Run(field, p, seeds, 1, true);
        for (int threads : { 1, 2 })
        {
          if (!timeIt)
          {
            if (threads == 1)
              report(name, m, p.stepSize, p.tolerance, 1, accuracy);
            continue;
          }
          std::vector<Result> runs;
          for (int k = 0; k < repeat; ++k)
            runs.push_back(Run(field, p, seeds, threads, false));
          std::sort(runs.begin(), runs.end(),
            [](const Result& a, const Result& b) { return a.seconds < b.seconds; });
          Result median = runs[runs.size() / 2];
          median.meanError = accuracy.meanError;
          median.maxError = accuracy.maxError;
          report(name, m, p.stepSize, p.tolerance, threads, median);
        }
      }
    }
  };
  for (const Grid& g : grids)
  {
    const int n = static_cast<int>(std::lround(63.0 / g.spacing)) + 1;
    const int nz = static_cast<int>(std::lround(7.0 / g.spacing)) + 1;
    const dti::TensorGrid grid =
      dtitest::GridOf(dtitest::CircleParameters({ { n, n, nz } }, { { g.spacing, g.spacing, g.spacing } }));
    sweep(grid, g.name, g.spacing == 1.0);
    if (quick)
      break;
  }
  if (!quick)
  {
    const dti::AnalyticTensorField exact =
      dtitest::AnalyticOf(dtitest::CircleParameters({ { 64, 64, 8 } }));
    sweep(exact, "analytic", false);
  }
  return 0;
}
