// DTITractProfileStats.cxx: steps 3 and 4 of DTITractProfile.h (weights and statistics).
#include "DTITractProfile.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>

namespace dti
{
namespace profile
{
namespace
{
// numpy.allclose(c, 0) with its default atol (rtol times 0 adds nothing).
constexpr double kAllCloseAtol = 1e-8;

using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;

// A power of two s with s <= largest < 2 s (0.5 for 0): numbers up to `largest` divided by it
// are below 2, their differences below 4, so sums of their squares cannot overflow; dividing by
// a power of two changes only exponents, so the results have the unscaled computation's bits
// wherever that one does not overflow.
double PowerOfTwoScale(double largest)
{
  int exponent = 0;
  std::frexp(largest, &exponent);
  // At least the smallest normal double, so that 1 / scale is finite and exact.
  return std::ldexp(1.0, std::max(exponent - 1, std::numeric_limits<double>::min_exponent - 1));
}

// The mean as numpy computes it (sum, then divide), or, where that sum overflows, the sum of
// the points divided first.
Point MeanOf(const std::vector<Point>& points)
{
  const double n = static_cast<double>(points.size());
  Point mean = Point::Zero();
  for (const Point& p : points)
    mean += p;
  mean /= n;
  if (!mean.allFinite())
  {
    mean.setZero();
    for (const Point& p : points)
      mean += p / n;
  }
  return mean;
}

// DIPY's upper-triangular "covariance" of the node's points (ddof 0), of the deviations from
// `mean` divided by `scale` (a power of two, so the distances are those of the unscaled
// deviations, bit for bit).
Eigen::Matrix3d ScaledUpperCovariance(
  const std::vector<Point>& points, const Point& mean, double scale)
{
  const double inverse = 1.0 / scale; // exact: a power of two
  const Point scaledMean = mean * inverse;
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (const Point& p : points)
  {
    const Point d = p * inverse - scaledMean;
    c += d * d.transpose();
  }
  c /= static_cast<double>(points.size());
  return c.triangularView<Eigen::Upper>();
}

// 1 / d normalized, or, when some d are 0 (fibers exactly on the mean), the limit of that as
// those d go to 0: they share the weight equally.
void NormalizeInverseDistances(std::vector<double>& distanceThenWeight)
{
  std::size_t atMean = 0;
  for (double d : distanceThenWeight)
    atMean += d == 0.0 ? 1 : 0;
  double sum = 0.0;
  for (double& w : distanceThenWeight)
  {
    w = atMean ? (w == 0.0 ? 1.0 / static_cast<double>(atMean) : 0.0) : 1.0 / w;
    sum += w;
  }
  for (double& w : distanceThenWeight)
    w /= sum;
}
} // namespace

void GatherNode(const Bundle& bundle, int node, NodeSamples& samples)
{
  samples.points.resize(bundle.fibers);
  samples.values.resize(bundle.fibers);
  for (std::size_t f = 0; f < bundle.fibers; ++f)
  {
    samples.points[f] = bundle.points[f * bundle.nodes + node];
    samples.values[f] = bundle.values[f * bundle.nodes + node];
  }
}

void GaussianWeights(NodeSamples& samples)
{
  const std::vector<Point>& points = samples.points;
  std::vector<double>& weights = samples.weights;
  const std::size_t n = points.size();
  weights.resize(n);
  if (n <= 1)
  {
    std::fill(weights.begin(), weights.end(), 1.0);
    return;
  }
  const Point mean = MeanOf(points);
  double largest = 0.0;
  for (const Point& p : points)
    largest = std::max(largest, p.cwiseAbs().maxCoeff());
  const double scale = PowerOfTwoScale(largest);
  const Eigen::Matrix3d upper = ScaledUpperCovariance(points, mean, scale);
  // numpy.allclose(C, 0) on the unscaled C = upper scale^2 (the bound may overflow to Inf
  // for tiny deviations, rightly: that C is ~0).
  if (upper.cwiseAbs().maxCoeff() <= kAllCloseAtol / scale / scale)
  {
    std::fill(weights.begin(), weights.end(), 1.0 / static_cast<double>(n));
    return;
  }
  // The coordinates that vary at this node (a constant one has an exact 0 on the diagonal,
  // its deviations being exact zeros): the others add 0 to the distance.
  int varying[3];
  int k = 0;
  for (int i = 0; i < 3; ++i)
  {
    if (upper(i, i) != 0.0)
      varying[k++] = i;
  }
  SmallMatrix sub(k, k);
  for (int r = 0; r < k; ++r)
    for (int c = 0; c < k; ++c)
      sub(r, c) = upper(varying[r], varying[c]);
  // The inverse back in 3 x 3, zero in the constant coordinates' rows and columns (so that
  // the loop below runs on fixed-size matrices).
  const SmallMatrix subInverse = sub.inverse();
  Eigen::Matrix3d inverse = Eigen::Matrix3d::Zero();
  for (int r = 0; r < k; ++r)
    for (int c = 0; c < k; ++c)
      inverse(varying[r], varying[c]) = subInverse(r, c);
  const Point scaledMean = mean / scale;
  for (std::size_t f = 0; f < n; ++f)
  {
    const Point d = points[f] * (1.0 / scale) - scaledMean;
    // Never negative in exact arithmetic for a covariance's U^-1; clamped against rounding.
    weights[f] = std::sqrt(std::max(0.0, d.dot(inverse * d)));
  }
  NormalizeInverseDistances(weights);
}

void GaussianWeightsAtNode(const Bundle& bundle, int node, double* weights)
{
  NodeSamples samples;
  GatherNode(bundle, node, samples);
  GaussianWeights(samples);
  std::copy(samples.weights.begin(), samples.weights.end(), weights);
}

double Percentile(const std::vector<double>& sorted, double q)
{
  const double position = q / 100.0 * static_cast<double>(sorted.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  const double t = position - static_cast<double>(below);
  const double a = sorted[below], b = sorted[above];
  const double value = t == 0.0 ? a : a + t * (b - a);
  return std::isfinite(value) ? value : (1.0 - t) * a + t * b; // b - a overflowed
}

NodeStatistics Summarize(NodeSamples& samples)
{
  NodeStatistics s;
  const std::vector<double>& values = samples.values;
  const std::vector<double>& weights = samples.weights;
  std::vector<double>& sorted = samples.sorted;
  sorted.clear();
  double weightSum = 0.0, weighted = 0.0;
  for (std::size_t f = 0; f < values.size(); ++f)
  {
    s.core += samples.points[f];
    if (!std::isfinite(values[f]))
      continue;
    sorted.push_back(values[f]);
    weightSum += weights[f];
    weighted += weights[f] * values[f];
  }
  if (!values.empty())
    s.core /= static_cast<double>(values.size());
  s.fiberCount = sorted.size();
  if (sorted.empty())
    return s; // every statistic 0, fiberCount 0

  // Only fibers of weight 0 have values here (the fibers on the mean have none): unweighted.
  const bool unweighted = !(weightSum > 0.0);
  const double share = 1.0 / static_cast<double>(sorted.size());
  s.mean = 0.0;
  if (unweighted)
  {
    for (double v : sorted)
      s.mean += share * v;
  }
  else
  {
    s.mean = weighted / weightSum;
  }
  // Deviations scaled by a power of two: no overflow of their squares (values ~1e200).
  double largest = 0.0;
  for (double v : sorted)
    largest = std::max(largest, std::abs(v));
  const double scale = PowerOfTwoScale(largest);
  const double inverse = 1.0 / scale, scaledMean = s.mean / scale;
  double squares = 0.0;
  for (std::size_t f = 0; f < values.size(); ++f)
  {
    const double d = values[f] * inverse - scaledMean;
    if (std::isfinite(values[f]))
      squares += (unweighted ? share : weights[f]) * d * d;
  }
  // At most twice the largest |value|: above DBL_MAX only for values near DBL_MAX.
  s.standardDeviation = std::min(std::numeric_limits<double>::max(),
    std::sqrt(squares / (unweighted ? 1.0 : weightSum)) * scale);
  std::sort(sorted.begin(), sorted.end());
  s.median = Percentile(sorted, 50.0);
  s.percentile5 = Percentile(sorted, 5.0);
  s.percentile95 = Percentile(sorted, 95.0);
  return s;
}

NodeStatistics ProfileAtNode(
  const Bundle& bundle, int node, const double* weights, std::vector<double>& scratch)
{
  NodeSamples samples;
  GatherNode(bundle, node, samples);
  samples.weights.assign(weights, weights + bundle.fibers);
  samples.sorted.swap(scratch);
  const NodeStatistics s = Summarize(samples);
  samples.sorted.swap(scratch);
  return s;
}

NodeStatistics ProfileNode(const Bundle& bundle, int node, NodeSamples& samples)
{
  GatherNode(bundle, node, samples);
  GaussianWeights(samples);
  return Summarize(samples);
}

std::vector<double> ArcPositions(const std::vector<Point>& polyline)
{
  std::vector<double> position(polyline.size(), 0.0);
  for (std::size_t i = 1; i < polyline.size(); ++i)
    position[i] = position[i - 1] + Distance(polyline[i], polyline[i - 1]);
  return position;
}

Profile ComputeProfile(const Bundle& bundle)
{
  Profile profile;
  profile.nodes.resize(bundle.nodes);
  NodeSamples samples;
  std::vector<Point> core(bundle.nodes);
  for (int k = 0; k < bundle.nodes; ++k)
  {
    profile.nodes[k] = ProfileNode(bundle, k, samples);
    core[k] = profile.nodes[k].core;
  }
  profile.position = ArcPositions(core);
  return profile;
}
} // namespace profile
} // namespace dti
