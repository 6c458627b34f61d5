// SpiralCurlTestUtilities.h: fibers, tensors and a one-fiber curl driver shared by the spiral
// curl tests (TestSpiralCurl.cxx, TestSpiralCurlDegenerate.cxx).
#pragma once

#include "DTISpiralCurl.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace dti_test
{
using dti::Tensor;
using dti::Vector3;
namespace curl = dti::curl;
constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

inline Tensor Diagonal(double a, double b, double c)
{
  return Vector3(a, b, c).asDiagonal();
}

inline Tensor FromFrame(const Vector3& e1, const Vector3& e2, const Vector3& l)
{
  const Vector3 e3 = e1.cross(e2);
  return l[0] * e1 * e1.transpose() + l[1] * e2 * e2.transpose() + l[2] * e3 * e3.transpose();
}

// The curl of one fiber, with every output.
struct Curl
{
  std::vector<Vector3> curl, displacement;
  std::vector<curl::Source> source;
};

inline Curl CurlOf(const curl::Parameters& p, const std::vector<Vector3>& points,
  const std::vector<Tensor>& tensors, std::uint64_t fiber = 0)
{
  const auto n = static_cast<std::int64_t>(points.size());
  const std::int64_t m = curl::ResampledCount(points.data(), n, curl::MaximumSegmentLength(p));
  Curl c;
  c.curl.resize(m);
  c.displacement.resize(m);
  c.source.resize(m);
  curl::Workspace workspace;
  curl::FiberCurl(p, fiber, points.data(), tensors.data(), n, workspace,
    { c.curl[0].data(), c.displacement[0].data(), c.source.data() });
  return c;
}

// n points `step` apart along `direction`, from the origin.
inline std::vector<Vector3> Line(int n, double step, const Vector3& direction = Vector3::UnitX())
{
  std::vector<Vector3> points;
  for (int i = 0; i < n; ++i)
    points.push_back(i * step * direction);
  return points;
}

// Parameters without the random phase, so that t = 0 at the first point.
inline curl::Parameters Fixed(double amplitude = 2.0, double frequency = 1.0)
{
  curl::Parameters p;
  p.amplitude = amplitude;
  p.frequency = frequency;
  p.randomPhase = false;
  return p;
}

// The largest distance between consecutive points: a jump in a curl shows here.
inline double MaxJump(const std::vector<Vector3>& v)
{
  double jump = 0.0;
  for (std::size_t i = 1; i < v.size(); ++i)
    jump = std::max(jump, (v[i] - v[i - 1]).norm());
  return jump;
}
} // namespace dti_test
