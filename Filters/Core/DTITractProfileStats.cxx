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
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// numpy.allclose(c, 0) with its default atol (rtol times 0 adds nothing).
constexpr double kAllCloseAtol = 1e-8;

using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;

void EqualWeights(std::size_t n, double* weights)
{
  std::fill(weights, weights + n, 1.0 / static_cast<double>(n));
}

// DIPY's upper-triangular "covariance" of the node's points, and their mean.
Eigen::Matrix3d UpperCovariance(const Bundle& bundle, int node, Point& mean)
{
  const std::size_t n = bundle.fibers;
  mean.setZero();
  for (std::size_t f = 0; f < n; ++f)
    mean += bundle.points[f * bundle.nodes + node];
  mean /= static_cast<double>(n);
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (std::size_t f = 0; f < n; ++f)
  {
    const Point d = bundle.points[f * bundle.nodes + node] - mean;
    c += d * d.transpose();
  }
  c /= static_cast<double>(n); // ddof = 0
  return c.triangularView<Eigen::Upper>();
}

// 1 / d normalized, or, when some d are 0 (fibers exactly on the mean), the limit of that as
// those d go to 0: they share the weight equally.
void NormalizeInverseDistances(std::size_t n, double* distanceThenWeight)
{
  std::size_t atMean = 0;
  for (std::size_t f = 0; f < n; ++f)
    atMean += distanceThenWeight[f] == 0.0 ? 1 : 0;
  double sum = 0.0;
  for (std::size_t f = 0; f < n; ++f)
  {
    double& w = distanceThenWeight[f];
    w = atMean ? (w == 0.0 ? 1.0 / static_cast<double>(atMean) : 0.0) : 1.0 / w;
    sum += w;
  }
  for (std::size_t f = 0; f < n; ++f)
    distanceThenWeight[f] /= sum;
}
} // namespace

void GaussianWeightsAtNode(const Bundle& bundle, int node, double* weights)
{
  const std::size_t n = bundle.fibers;
  if (n == 0)
    return;
  if (n == 1)
  {
    weights[0] = 1.0;
    return;
  }
  Point mean;
  const Eigen::Matrix3d upper = UpperCovariance(bundle, node, mean);
  if (upper.cwiseAbs().maxCoeff() <= kAllCloseAtol)
  {
    EqualWeights(n, weights);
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
  const SmallMatrix inverse = sub.inverse();
  SmallVector delta(k);
  for (std::size_t f = 0; f < n; ++f)
  {
    const Point d = bundle.points[f * bundle.nodes + node] - mean;
    for (int r = 0; r < k; ++r)
      delta[r] = d[varying[r]];
    // Never negative in exact arithmetic for a covariance's U^-1; clamped against rounding.
    weights[f] = std::sqrt(std::max(0.0, delta.dot(inverse * delta)));
  }
  NormalizeInverseDistances(n, weights);
}

double Percentile(const std::vector<double>& sorted, double q)
{
  const double position = q / 100.0 * static_cast<double>(sorted.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  const double t = position - static_cast<double>(below);
  return sorted[below] + t * (sorted[above] - sorted[below]);
}

NodeStatistics ProfileAtNode(
  const Bundle& bundle, int node, const double* weights, std::vector<double>& scratch)
{
  NodeStatistics s;
  scratch.clear();
  double weightSum = 0.0, weighted = 0.0;
  for (std::size_t f = 0; f < bundle.fibers; ++f)
  {
    const std::size_t i = f * bundle.nodes + node;
    s.core += bundle.points[i];
    if (!std::isfinite(bundle.values[i]))
      continue;
    scratch.push_back(bundle.values[i]);
    weightSum += weights[f];
    weighted += weights[f] * bundle.values[i];
  }
  if (bundle.fibers)
    s.core /= static_cast<double>(bundle.fibers);
  s.fiberCount = scratch.size();
  if (scratch.empty())
  {
    s.mean = s.standardDeviation = s.median = s.percentile5 = s.percentile95 = kNaN;
    return s;
  }
  // Only fibers of weight 0 have values here (the fibers on the mean have none): unweighted.
  const bool unweighted = !(weightSum > 0.0);
  s.mean = unweighted ? 0.0 : weighted / weightSum;
  double squares = 0.0;
  if (unweighted)
  {
    for (double v : scratch)
      s.mean += v / static_cast<double>(scratch.size());
  }
  for (std::size_t f = 0; f < bundle.fibers; ++f)
  {
    const double v = bundle.values[f * bundle.nodes + node];
    if (!std::isfinite(v))
      continue;
    const double w = unweighted ? 1.0 / static_cast<double>(scratch.size()) : weights[f];
    squares += w * (v - s.mean) * (v - s.mean);
  }
  s.standardDeviation = std::sqrt(squares / (unweighted ? 1.0 : weightSum));
  std::sort(scratch.begin(), scratch.end());
  s.median = Percentile(scratch, 50.0);
  s.percentile5 = Percentile(scratch, 5.0);
  s.percentile95 = Percentile(scratch, 95.0);
  return s;
}

std::vector<double> ArcPositions(const std::vector<Point>& polyline)
{
  std::vector<double> position(polyline.size(), 0.0);
  for (std::size_t i = 1; i < polyline.size(); ++i)
    position[i] = position[i - 1] + (polyline[i] - polyline[i - 1]).norm();
  return position;
}

Profile ComputeProfile(const Bundle& bundle)
{
  Profile profile;
  profile.nodes.resize(bundle.nodes);
  std::vector<double> weights(bundle.fibers), scratch;
  std::vector<Point> core(bundle.nodes);
  for (int k = 0; k < bundle.nodes; ++k)
  {
    GaussianWeightsAtNode(bundle, k, weights.data());
    profile.nodes[k] = ProfileAtNode(bundle, k, weights.data(), scratch);
    core[k] = profile.nodes[k].core;
  }
  profile.position = ArcPositions(core);
  return profile;
}
} // namespace profile
} // namespace dti
