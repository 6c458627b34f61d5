// BenchTrackingWorkload.cxx: the core tracker alone on the work of a DTI Fiber Tracking filter
// at its defaults, so that Testing/Benchmarks/filter_rates.py can set the filter's points per
// second (through UpdatePipeline) beside the core's on the same seeds and threads.
//
// Work: a DTI Phantom pattern (its defaults but the dimensions), seeds at the voxel centres of
// the middle z slice (Seeding Mode Slice) or of every voxel (volume); the filter's default
// parameters (RK4, 0.5 voxel steps, FA >= 0.2, 45 degrees, 200 mm per half, 10000 steps).
// Timing: the tracking loop only, each thread's points into a reused buffer (positions and
// arc length, no tensors, no FA: the core's cheapest output), seeds split in contiguous
// chunks; median of --repeat runs.
//
// Usage: BenchTrackingWorkload PATTERN NX NY NZ slice|volume THREADS [--repeat N]
// PATTERN is the index of dti::phantom::Pattern (3 Circles, 4 Helix, 7 BrainLike).
// Prints one CSV row: pattern,seeds,threads,seconds,points,fibers,points_per_s
#include "DTIPhantom.h"
#include "DTITensorField.h"
#include "DTITracker.h"

#include "TrackingTestFields.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

int main(int argc, char** argv)
{
  if (argc < 7)
  {
    std::fprintf(stderr, "usage: %s PATTERN NX NY NZ slice|volume THREADS [--repeat N]\n", argv[0]);
    return 2;
  }
  dti::phantom::Parameters p;
  p.pattern = static_cast<dti::phantom::Pattern>(std::atoi(argv[1]));
  p.dimensions = { { std::atoi(argv[2]), std::atoi(argv[3]), std::atoi(argv[4]) } };
  const bool slice = !std::strcmp(argv[5], "slice");
  const int threads = std::max(1, std::atoi(argv[6]));
  int repeat = 5;
  for (int i = 7; i + 1 < argc; ++i)
    if (!std::strcmp(argv[i], "--repeat"))
      repeat = std::max(1, std::atoi(argv[i + 1]));

  const dti::TensorGrid grid = dtitest::GridOf(p); // as the filter's phantom, every voxel
  const auto& n = p.dimensions;

  std::vector<dti::Vector3> seeds;
  const int k0 = (n[2] - 1) / 2;
  for (int k = slice ? k0 : 0; k < (slice ? k0 + 1 : n[2]); ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        seeds.push_back(grid.IndexToWorld(dti::Vector3(i, j, k)));

  dti::TrackingParameters tp; // the filter's defaults, the step in voxels
  tp.stepSize = 0.5 * grid.MinimumSpacing();
  tp.minimumStepSize = 0.01 * grid.MinimumSpacing();
  tp.maximumStepSize = 2.0 * grid.MinimumSpacing();
  const dti::Tracker<dti::TensorGrid> tracker(grid, tp);

  std::vector<double> times;
  std::size_t points = 0, fibers = 0;
  for (int r = 0; r < repeat; ++r)
  {
    std::vector<std::size_t> pointCounts(threads, 0), fiberCounts(threads, 0);
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
    {
      pool.emplace_back([&, t] {
        dti::FiberBuffer buffer;
        const std::size_t b = seeds.size() * t / threads, e = seeds.size() * (t + 1) / threads;
        for (std::size_t s = b; s < e; ++s)
        {
          const dti::FiberResult fr = tracker.Track(seeds[s], buffer);
          if (fr.kept)
          {
            pointCounts[t] += fr.pointCount;
            ++fiberCounts[t];
          }
          if (buffer.PointCount() > 1 << 16)
            buffer.Clear();
        }
      });
    }
    for (std::thread& th : pool)
      th.join();
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    points = fibers = 0;
    for (int t = 0; t < threads; ++t)
    {
      points += pointCounts[t];
      fibers += fiberCounts[t];
    }
  }
  std::sort(times.begin(), times.end());
  const double seconds = times[times.size() / 2];
  std::printf("pattern,seeds,threads,seconds,points,fibers,points_per_s\n");
  std::printf("%d,%zu,%d,%.6f,%zu,%zu,%.4g\n", static_cast<int>(p.pattern), seeds.size(), threads,
    seconds, points, fibers, points / seconds);
  return 0;
}
