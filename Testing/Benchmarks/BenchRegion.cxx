// BenchRegion.cxx: the selection core alone: 1M fibers x 100 points (float, as DTI Fiber
// Tracking outputs them) against a box, a sphere, a plane and a label image, one thread and
// all of them (std::thread over blocks of fibers). Prints fibers/s; docs/bundles.md cites it.
#include "DTIRegion.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>
#include <vector>

namespace
{
using dti::Region;
using dti::RegionSet;
using dti::Vector3;

// Straight-ish fibers of 1 mm steps through a 100 mm cube, deterministic.
std::vector<float> MakeFibers(std::size_t fibers, std::size_t points)
{
  std::vector<float> xyz(fibers * points * 3);
  for (std::size_t f = 0; f < fibers; ++f)
  {
    const double u = std::fmod(f * 0.6180339887, 1.0), v = std::fmod(f * 0.7548776662, 1.0);
    const Vector3 start(-50.0, 100.0 * u - 50.0, 100.0 * v - 50.0);
    const Vector3 step = Vector3(1.0, 0.3 * (v - 0.5), 0.3 * (u - 0.5)).normalized();
    for (std::size_t i = 0; i < points; ++i)
    {
      const Vector3 p = start + double(i) * step;
      for (int k = 0; k < 3; ++k)
        xyz[(f * points + i) * 3 + k] = static_cast<float>(p[k]);
    }
  }
  return xyz;
}

double Run(const RegionSet& regions, const std::vector<float>& xyz, std::size_t fibers,
  std::size_t points, unsigned threads, std::size_t& selected)
{
  std::vector<std::size_t> counts(threads, 0);
  const auto begin = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      const std::size_t first = fibers * t / threads, last = fibers * (t + 1) / threads;
      for (std::size_t f = first; f < last; ++f)
        counts[t] += dti::Select(regions, xyz.data() + f * points * 3, points);
    });
  for (auto& thread : pool)
    thread.join();
  selected = 0;
  for (std::size_t c : counts)
    selected += c;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
}

Region LabelsSphere()
{
  Region labels; // 1 mm voxels over [-50, 50]^3, a ball of radius 10 mm wanted
  labels.shape = dti::RegionShape::Labels;
  labels.dims[0] = labels.dims[1] = labels.dims[2] = 101;
  labels.worldToLocal.translation = Vector3::Constant(50.0);
  auto wanted = std::make_shared<std::vector<std::uint8_t>>(101 * 101 * 101, 0);
  for (int k = 0; k < 101; ++k)
    for (int j = 0; j < 101; ++j)
      for (int i = 0; i < 101; ++i)
        (*wanted)[(k * 101 + j) * 101 + i] = Vector3(i - 50, j - 50, k - 50).norm() <= 10.0;
  labels.wanted = wanted;
  return labels;
}
} // namespace

int main(int argc, char** argv)
{
  const std::size_t fibers = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 1000000;
  const std::size_t points = 100;
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  const std::vector<float> xyz = MakeFibers(fibers, points);
  const struct
  {
    const char* name;
    bool include;
    Region region;
  } cases[] = { { "include box", true, Region::Box(Vector3(-5, -5, -5), Vector3(5, 5, 5)) },
    { "exclude box", false, Region::Box(Vector3(-5, -5, -5), Vector3(5, 5, 5)) },
    { "include sphere", true, Region::Sphere(Vector3(0, 0, 0), 10) },
    { "include plane", true, Region::Plane(Vector3(20, 0, 0), Vector3(1, 0.1, 0)) },
    { "include labels", true, LabelsSphere() } };
  std::printf("%zu fibers x %zu points (float), best of 3\n", fibers, points);
  std::printf("%-16s %8s %12s %12s %12s\n", "region", "selected", "1 thread s", "threads", "all s");
  for (const auto& c : cases)
  {
    RegionSet set;
    (c.include ? set.include : set.exclude).push_back(c.region);
    double best1 = 1e30, bestN = 1e30;
    std::size_t selected = 0;
    for (int r = 0; r < 3; ++r)
    {
      best1 = std::min(best1, Run(set, xyz, fibers, points, 1, selected));
      bestN = std::min(bestN, Run(set, xyz, fibers, points, threads, selected));
    }
    std::printf("%-16s %8zu %12.3f %12u %12.3f\n", c.name, selected, best1, threads, bestN);
  }
  return 0;
}
