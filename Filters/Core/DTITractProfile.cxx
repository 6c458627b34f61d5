#include "DTITractProfile.h"


#include <algorithm>
#include <cmath>
#include <limits>

namespace dti
{
namespace profile
{
namespace
{
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Point PointOf(const Fiber& fiber, std::size_t i)
{
  return Point(fiber.xyz[3 * i], fiber.xyz[3 * i + 1], fiber.xyz[3 * i + 2]);
}

double FiberLength(const Fiber& fiber)
{
  double length = 0.0;
  for (std::size_t i = 1; i < fiber.count; ++i)
    length += Distance(PointOf(fiber, i), PointOf(fiber, i - 1));
  return length;
}
} // namespace

double Distance(const Point& a, const Point& b)
{
  const Point d = a - b;
  const double largest = d.cwiseAbs().maxCoeff();
  const bool squaresOverflowOrVanish = largest > 1e150 || (largest < 1e-150 && largest > 0.0);
  return squaresOverflowOrVanish ? largest * (d / largest).norm() : d.norm();
}

bool ResampleFiber(const Fiber& fiber, int nodes, Point* points, double* values)
{
  if (nodes < 2 || fiber.count < 2 || !fiber.xyz)
    return false;
  const double length = FiberLength(fiber); // NaN or Inf with any non-finite coordinate
  if (!std::isfinite(length) || length <= 0.0)
    return false;
  const bool withValues = values && fiber.values;
  const std::size_t last = fiber.count - 1;
  points[0] = PointOf(fiber, 0);
  points[nodes - 1] = PointOf(fiber, last);
  if (withValues)
  {
    values[0] = fiber.values[0];
    values[nodes - 1] = fiber.values[last];
  }
  // Walk the segments once: `start` is the arc length at point `segment`.
  std::size_t segment = 0;
  double start = 0.0;
  double segmentLength = Distance(PointOf(fiber, 1), PointOf(fiber, 0));
  for (int k = 1; k < nodes - 1; ++k)
  {
    const double target = length * k / (nodes - 1);
    while (segment + 1 < last && start + segmentLength < target)
    {
      start += segmentLength;
      ++segment;
      segmentLength = Distance(PointOf(fiber, segment + 1), PointOf(fiber, segment));
    }
    // Zero-length segments are never chosen (the walk passes them), except by rounding at
    // the very end, where the ratio is clamped.
    const double ratio =
      segmentLength > 0.0 ? std::clamp((target - start) / segmentLength, 0.0, 1.0) : 1.0;
    const Point a = PointOf(fiber, segment), b = PointOf(fiber, segment + 1);
    points[k] = a + ratio * (b - a);
    if (withValues)
    {
      // A node on a point takes that point's value alone: a NaN or Inf at the segment's other
      // end reaches only the nodes strictly inside the segment.
      const double va = fiber.values[segment], vb = fiber.values[segment + 1];
      values[k] = ratio == 0.0 ? va : ratio == 1.0 ? vb : va + ratio * (vb - va);
    }
  }
  return true;
}

bool ShouldFlip(const std::vector<Point>& fiber, const std::vector<Point>& standard)
{
  const std::size_t n = std::min(fiber.size(), standard.size());
  double direct = 0.0, flipped = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    direct += Distance(fiber[i], standard[i]);
    flipped += Distance(fiber[n - 1 - i], standard[i]);
  }
  return direct > flipped;
}

bool ShouldFlipTowards(const Fiber& fiber, const Point& target)
{
  if (fiber.count < 2)
    return false;
  return Distance(PointOf(fiber, fiber.count - 1), target) < Distance(PointOf(fiber, 0), target);
}

std::vector<Point> Standard(const std::vector<Fiber>& fibers)
{
  std::vector<Point> standard(OrientationNodes);
  for (const Fiber& fiber : fibers)
  {
    if (ResampleFiber(fiber, OrientationNodes, standard.data(), nullptr))
      return standard;
  }
  return {};
}

bool PrepareFiber(const Fiber& fiber, int nodes, const Orientation& orientation, Point* points,
  double* values, bool* flipped)
{
  if (!ResampleFiber(fiber, nodes, points, values))
    return false;
  bool flip = false;
  if (orientation.mode == Orientation::Mode::TowardsPoint)
  {
    flip = ShouldFlipTowards(fiber, orientation.target);
  }
  else if (orientation.mode == Orientation::Mode::FirstFiber && !orientation.standard.empty())
  {
    std::vector<Point> coarse(OrientationNodes);
    ResampleFiber(fiber, OrientationNodes, coarse.data(), nullptr);
    flip = ShouldFlip(coarse, orientation.standard);
  }
  if (flip)
  {
    // Equal arc-length nodes of the reversed fiber are the reversed nodes.
    std::reverse(points, points + nodes);
    if (values && fiber.values)
      std::reverse(values, values + nodes);
  }
  if (flipped)
    *flipped = flip;
  return true;
}

Bundle PrepareBundle(const std::vector<Fiber>& fibers, int nodes, Orientation orientation,
  std::size_t* skipped)
{
  if (orientation.mode == Orientation::Mode::FirstFiber && orientation.standard.empty())
    orientation.standard = Standard(fibers);
  Bundle bundle;
  bundle.nodes = nodes;
  bundle.points.resize(fibers.size() * nodes);
  bundle.values.resize(fibers.size() * nodes, kNaN);
  std::size_t used = 0;
  for (const Fiber& fiber : fibers)
  {
    if (PrepareFiber(fiber, nodes, orientation, bundle.points.data() + used * nodes,
          bundle.values.data() + used * nodes, nullptr))
      ++used;
  }
  bundle.fibers = used;
  bundle.points.resize(used * nodes);
  bundle.values.resize(used * nodes);
  if (skipped)
    *skipped = fibers.size() - used;
  return bundle;
}
} // namespace profile
} // namespace dti
