// BenchTracking.cxx: error against run time of the tracker's integrators.
//
// Workload (the target): Circles phantom, 64 x 64 x 8 voxels of 1 mm, eigenvalues
// (1.7, 0.3, 0.3) e-3 mm^2/s; 1000 seeds at radii 2-28 mm (z = 0, golden-angle azimuths);
// 60 mm each way; error = distance of every fiber point to the exact circle through its seed.
// Every fixed-step integrator at several steps, the adaptive one at several tolerances, on the
// 1 mm grid, on refined grids (0.5, 0.25 mm: the interpolation error shrinks) and on the
// closed-form field (no interpolation: the integration error alone). Timing: the tracking loop
// in the process (1 and 2 threads, each seed's points into a reused buffer), median of
// --repeat runs. Then the ellipse field (see EllipseTensor: curvature varying 64x along each
// fiber), closed form and on grids of 0.25 and 1 mm, every method timed on one thread: where
// the adaptive method can beat a fixed step; with, per row, the mean error per mm of fiber and
// the fraction of fibers whose error is within their summed error estimates and within steps x
// tolerance (the adaptive method's stated bound). Output: CSV on stdout, one row per
// configuration.
//
// Usage: BenchTracking [--repeat N] [--quick] [--ellipse] [--only METHOD STEP_OR_TOLERANCE THREADS]
// --ellipse: only the ellipse fields (curvature varying 64x along each fiber, see EllipseTensor).
// --only: that one configuration on the 1 mm grid (for profiling: callgrind, perf, taskset),
// and an FNV-1a hash of every output coordinate's bits on stderr (bit-identity checks).
#include "DTITensorField.h"
#include "DTITracker.h"

#include "TrackingTestFields.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdint>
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
  std::vector<double> radii; ///< circle radius, or the ellipse's semi-major axis A
  bool ellipse = false;
};

// The ellipse field (benchmark only): fibers are the ellipses x^2 + (kAspect y)^2 = A^2 in
// planes z = const, e1 = (-kAspect^2 y, x, 0) / norm (the tangent of the level set), eigenvalues
// (1.7, 0.3, 0.3) e-3 mm^2/s. The curvature along one ellipse varies by kAspect^3 = 64: radius
// of curvature A / kAspect^2 at the ends of the major axis (1 - 1.75 mm for A = 16 - 28), and
// kAspect A on the flat sides (64 - 112 mm): straight runs joined by tight bends.
constexpr double kAspect = 4.0;

dti::Tensor EllipseTensor(const Vector3& x)
{
  const Vector3 e(-kAspect * kAspect * x.y(), x.x(), 0.0);
  const double n = e.norm();
  if (!(n > 1e-12))
    return 0.7e-3 * dti::Tensor::Identity();
  return dtitest::Prolate(e / n);
}

// Distance from x to the ellipse of semi-axes (A, A / kAspect) in the plane z = 0: Newton's
// method on the foot point's parameter (the fiber points lie well within the radius of
// curvature of their ellipse, so the foot point is unique and Newton converges from the
// point's own eccentric anomaly).
double EllipseDistance(const Vector3& x, double a)
{
  const double b = a / kAspect;
  double t = std::atan2(a * x.y(), b * x.x());
  for (int it = 0; it < 50; ++it)
  {
    const double c = std::cos(t), s = std::sin(t);
    // g(t) = (d/dt) |P(t) - x|^2 / 2 with P(t) = (a cos t, b sin t).
    const double g = (b * b - a * a) * s * c + a * x.x() * s - b * x.y() * c;
    const double gp = (b * b - a * a) * (c * c - s * s) + a * x.x() * c + b * x.y() * s;
    if (!(gp > 0.0))
      break;
    const double dt = g / gp;
    t -= dt;
    if (std::abs(dt) < 1e-15)
      break;
  }
  return std::hypot(std::hypot(x.x() - a * std::cos(t), x.y() - b * std::sin(t)), x.z());
}

SeedSet EllipseSeeds(int n)
{
  SeedSet s;
  s.ellipse = true;
  const double golden = dtitest::kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i)
  {
    const double a = 16.0 + 12.0 * i / (n - 1);
    const double t = golden * i;
    s.seeds.emplace_back(a * std::cos(t), a / kAspect * std::sin(t), 0.0);
    s.radii.push_back(a);
  }
  return s;
}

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
  /// Mean distance per mm of fiber: each point weighted by half its two neighbouring chords'
  /// arc length. Unlike the mean over points it does not weight the fine steps of an adaptive
  /// method (in tight bends, where the interpolation error is largest) more than long ones.
  double arcMeanError = 0.0, arcLength = 0.0;
  std::uint64_t hash = 1469598103934665603ull; ///< FNV-1a of the points' bits, seed order
  // Adaptive method: fibers whose largest distance to the exact curve is within the sum of
  // their accepted steps' error estimates, and within steps x tolerance.
  std::size_t withinEstimate = 0, withinStepsTolerance = 0;
  long rejected = 0;
  double length = 0.0; ///< mm of fiber traced (all fibers)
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
    double sum = 0.0, worst = 0.0, arcSum = 0.0, arcTotal = 0.0;
    for (std::size_t i = t; i < s.seeds.size(); i += threads)
    {
      b.Clear();
      const dti::FiberResult f = tracker.Track(s.seeds[i], b);
      r.points += b.PointCount();
      r.steps += f.steps;
      r.fibers += f.kept ? 1 : 0;
      r.rejected += f.rejectedSteps;
      r.length += f.kept ? f.length : 0.0;
      if (measure)
      {
        double fiberWorst = 0.0;
        for (double v : b.points)
        {
          std::uint64_t bits;
          std::memcpy(&bits, &v, sizeof bits);
          r.hash = (r.hash ^ bits) * 1099511628211ull;
        }
        for (std::size_t k = 0; k < b.PointCount(); ++k)
        {
          const Vector3 x = dtitest::PointOf(b, k);
          const double e = s.ellipse ? EllipseDistance(x, s.radii[i])
                                     : dtitest::CircleDistance(x, s.radii[i], 0.0);
          sum += e;
          worst = std::max(worst, e);
          fiberWorst = std::max(fiberWorst, e);
          const double before = k > 0 ? b.arcLength[k] - b.arcLength[k - 1] : 0.0;
          const double after = k + 1 < b.PointCount() ? b.arcLength[k + 1] - b.arcLength[k] : 0.0;
          arcSum += 0.5 * (before + after) * e;
          arcTotal += 0.5 * (before + after);
        }
        r.withinEstimate += fiberWorst <= f.errorSum ? 1 : 0;
        r.withinStepsTolerance += fiberWorst <= f.steps * p.tolerance ? 1 : 0;
      }
    }
    r.meanError = sum;
    r.maxError = worst;
    r.arcMeanError = arcSum;
    r.arcLength = arcTotal;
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
    total.rejected += r.rejected;
    total.length += r.length;
    total.withinEstimate += r.withinEstimate;
    total.withinStepsTolerance += r.withinStepsTolerance;
    total.meanError += r.meanError;
    total.arcMeanError += r.arcMeanError;
    total.arcLength += r.arcLength;
    total.hash = threads == 1 ? r.hash : total.hash;
    total.maxError = std::max(total.maxError, r.maxError);
  }
  total.meanError /= std::max<std::size_t>(1, total.points);
  total.arcMeanError /= std::max(total.arcLength, 1e-300);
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
  bool ellipseOnly = false; // only the ellipse fields
  const char* onlyMethod = nullptr;
  double onlyValue = 0.0;
  int onlyThreads = 1;
  for (int i = 1; i < argc; ++i)
  {
    if (!std::strcmp(argv[i], "--only") && i + 3 < argc)
    {
      onlyMethod = argv[++i];
      onlyValue = std::atof(argv[++i]);
      onlyThreads = std::max(1, std::atoi(argv[++i]));
      continue;
    }
    if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--quick"))
      quick = true;
    else if (!std::strcmp(argv[i], "--ellipse"))
      ellipseOnly = true;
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
              "points_per_s,mm_per_s,mean_error_mm,max_error_mm,cpu_seconds,points_per_cpu_s,"
              "rejected_steps,within_estimate,within_steps_tolerance,arc_mean_error_mm,"
              "length_mm\n");
  auto report = [&](const char* field, Integrator m, double step, double tol, int threads,
                  const Result& r) {
    const double fibers = static_cast<double>(std::max<std::size_t>(1, r.fibers));
    std::printf("%s,%s,%g,%g,%d,%.6f,%zu,%zu,%ld,%.4g,%.4g,%.4e,%.4e,%.6f,%.4g,%ld,%.4f,%.4f,%.4e,%.6g\n",
      field, MethodName(m), step, tol, threads, r.seconds, r.points, r.fibers, r.steps,
      r.points / r.seconds, r.steps * (m == Integrator::RungeKutta45 ? 0.0 : step) / r.seconds,
      r.meanError, r.maxError, r.cpuSeconds, r.points / std::max(r.cpuSeconds, 1e-9), r.rejected,
      r.withinEstimate / fibers, r.withinStepsTolerance / fibers, r.arcMeanError,
      r.length);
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
  if (onlyMethod)
  {
    for (Integrator m : { Integrator::Euler, Integrator::RungeKutta2, Integrator::RungeKutta4,
           Integrator::RungeKutta45 })
    {
      if (std::strcmp(MethodName(m), onlyMethod))
        continue;
      const bool adaptive = m == Integrator::RungeKutta45;
      dti::TrackingParameters p = base;
      p.integrator = m;
      p.stepSize = adaptive ? 0.5 : onlyValue;
      p.tolerance = adaptive ? onlyValue : 0.0;
      const dti::TensorGrid grid = dtitest::GridOf(dtitest::CircleParameters());
      const Result accuracy = Run(grid, p, seeds, 1, true);
      std::fprintf(stderr, "hash %016llx\n", static_cast<unsigned long long>(accuracy.hash));
      std::vector<Result> runs;
      for (int k = 0; k < repeat; ++k)
        runs.push_back(Run(grid, p, seeds, onlyThreads, false));
      std::sort(runs.begin(), runs.end(),
        [](const Result& a, const Result& b) { return a.cpuSeconds < b.cpuSeconds; });
      Result median = runs[runs.size() / 2];
      median.meanError = accuracy.meanError;
      median.maxError = accuracy.maxError;
      median.arcMeanError = accuracy.arcMeanError;
      median.withinEstimate = accuracy.withinEstimate;
      median.withinStepsTolerance = accuracy.withinStepsTolerance;
      report("grid1mm", m, p.stepSize, p.tolerance, onlyThreads, median);
      std::fprintf(stderr, "ns per point (CPU, median of %d): %.1f; min %.1f\n", repeat,
        1e9 * median.cpuSeconds / median.points, 1e9 * runs[0].cpuSeconds / runs[0].points);
    }
    return 0;
  }
  // timeIt: 0 = accuracy only, 1 = timed on 1 thread, 2 = timed on 1 and 2 threads.
  auto sweep = [&](const auto& field, const char* name, int timeIt, const SeedSet& seeds,
                 const std::vector<double>& steps, const std::vector<double>& tolerances) {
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
          if (threads > timeIt && threads > 1)
            continue;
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
          median.arcMeanError = accuracy.arcMeanError;
      median.arcMeanError = accuracy.arcMeanError;
          median.withinEstimate = accuracy.withinEstimate;
          median.withinStepsTolerance = accuracy.withinStepsTolerance;
          report(name, m, p.stepSize, p.tolerance, threads, median);
        }
      }
    }
  };
  for (const Grid& g : ellipseOnly ? std::vector<Grid>() : grids)
  {
    const int n = static_cast<int>(std::lround(63.0 / g.spacing)) + 1;
    const int nz = static_cast<int>(std::lround(7.0 / g.spacing)) + 1;
    const dti::TensorGrid grid =
      dtitest::GridOf(dtitest::CircleParameters({ { n, n, nz } }, { { g.spacing, g.spacing, g.spacing } }));
    sweep(grid, g.name, g.spacing == 1.0 ? 2 : 0, seeds, steps, tolerances);
    if (quick)
      break;
  }
  if (!quick)
  {
    const dti::AnalyticTensorField exact =
      dtitest::AnalyticOf(dtitest::CircleParameters({ { 64, 64, 8 } }));
    if (!ellipseOnly)
      sweep(exact, "analytic", 0, seeds, steps, tolerances);
    // The ellipses (curvature varying 64x along each fiber): the adaptive method against every
    // fixed step, timed on one thread, on the closed-form field (integration error alone) and
    // sampled on grids of 0.25 and 1 mm. Box: x in [-31.5, 31.5], y in [-9.5, 9.5], z in
    // [-3.5, 3.5] mm; 1000 seeds with A = 16 - 28 mm at golden-angle eccentric anomalies.
    const SeedSet ellipseSeeds = EllipseSeeds(1000);
    const std::vector<double> fineSteps = { 2.0, 1.0, 0.5, 0.25, 0.125, 0.0625 };
    const std::vector<double> fineTolerances = { 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8 };
    dti::AnalyticTensorField ellipse;
    ellipse.tensor = EllipseTensor;
    ellipse.lower = Vector3(-31.5, -9.5, -3.5);
    ellipse.upper = Vector3(31.5, 9.5, 3.5);
    sweep(ellipse, "ellipse-analytic", 1, ellipseSeeds, fineSteps, fineTolerances);
    for (double spacing : { 0.25, 1.0 })
    {
      dti::TensorGrid grid;
      std::string why;
      const std::array<int, 3> dims = { { static_cast<int>(std::lround(63.0 / spacing)) + 1,
        static_cast<int>(std::lround(19.0 / spacing)) + 1,
        static_cast<int>(std::lround(7.0 / spacing)) + 1 } };
      grid.SetGeometry(dims, { { -31.5, -9.5, -3.5 } }, { { spacing, spacing, spacing } },
        { { 1, 0, 0, 0, 1, 0, 0, 0, 1 } }, why);
      for (int k = 0; k < dims[2]; ++k)
        for (int j = 0; j < dims[1]; ++j)
          for (int i = 0; i < dims[0]; ++i)
            grid.SetTensor(grid.VoxelId(i, j, k),
              EllipseTensor(grid.IndexToWorld(Vector3(i, j, k))));
      grid.ClassifyVoxels(0, grid.VoxelCount());
      grid.FinishValidity();
      sweep(grid, spacing == 1.0 ? "ellipse-grid1mm" : "ellipse-grid0.25mm", 1, ellipseSeeds,
        fineSteps, fineTolerances);
    }
  }
  return 0;
}
