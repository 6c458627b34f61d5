// DTITractProfile.h: the tract profile of a bundle (AFQ, Yeatman et al. 2012), as DIPY 1.6's
// dipy.stats.analysis.afq_profile computes it with weights=gaussian_weights.
//
// 1. Resampling (DIPY's set_number_of_points): a fiber P_0..P_{n-1} with cumulative arc length
//    s_0 = 0..s_{n-1} = L becomes `nodes` points at s = k L / (nodes - 1), each interpolated
//    linearly on the segment that contains s; the first and last points are the fiber's own.
//    A per-point value is interpolated at the same s with the same weights (linear between the
//    fiber's points; a node on a point takes that point's value alone). Fibers of fewer than
//    2 points, of zero length or with a non-finite coordinate cannot be resampled
//    (ResampleFiber returns false).
// 2. Orientation (DIPY's orient_by_streamline, n_points = 12): the fiber and the standard (the
//    bundle's first fiber) both resampled to 12 points; the fiber is flipped when the summed
//    distance of corresponding points, sum_i |F_i - S_i|, is larger than flipped,
//    sum_i |F_{11-i} - S_i| (ties keep the fiber as it is). Or towards a point: the end nearer
//    to it comes first (ties keep the fiber).
// 3. Weights (DIPY's gaussian_weights), node by node over the fibers' resampled points X_f:
//    m = mean of X_f, C = population covariance (ddof 0), U = C with its lower triangle set to
//    0 (DIPY builds this upper-triangular matrix and inverts it, not C itself; U^-1 is what its
//    Mahalanobis distance d_f = sqrt((X_f - m)^T U^-1 (X_f - m)) uses), w_f = (1 / d_f) /
//    sum_g (1 / d_g). As in DIPY: one fiber gets weight 1; a covariance whose entries are all
//    within 1e-8 of 0 (numpy.allclose) gives every fiber 1 / n. Where DIPY fails or gives NaN
//    we choose the limit instead: a singular U (some coordinate equal on every fiber at that
//    node, a flat bundle: numpy.linalg.inv raises) uses the coordinates that vary (the
//    distance in the constant ones is 0); fibers at distance 0 (exactly on the mean: DIPY's
//    1 / 0 gives NaN) share the whole weight equally, the others get 0.
// 4. Statistics per node over the fibers whose value there is finite (NaN values are left
//    out, and the weights renormalized over the rest, as numpy.average of the finite entries):
//    Mean = sum w v / sum w (afq_profile; the plain mean if only fibers of weight 0 have a
//    value there), StandardDeviation = sqrt(sum w (v - Mean)^2 / sum w)
//    (weighted, about the weighted mean), Median, Percentile5, Percentile95 unweighted with
//    numpy.percentile's linear interpolation, FiberCount. A node where no fiber has a finite
//    value gets 0 for every statistic and FiberCount 0 (never NaN). The core fiber is the plain
//    mean of the oriented resampled fibers; Position is the arc length along it from node 0, in
//    the fibers' units (mm).
// Huge and tiny inputs: lengths and distances go through Distance(), sums of squares
// (covariance, StandardDeviation) run on numbers divided by a power of two, so coordinates and
// values from ~1e-300 to ~1e300 give finite results with the same bits as the plain formulas
// wherever those do not overflow or underflow.
//
// Everything is a pure function of its inputs and runs fiber by fiber or node by node, so a
// caller can run fibers and nodes on threads and get the same bits whatever their number.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace dti
{
namespace profile
{
using Point = Eigen::Vector3d;

/// DIPY's orient_by_streamline default: fibers are compared at this many resampled points.
constexpr int OrientationNodes = 12;

/// |a - b|, the plain norm, or, where its squares would overflow or underflow (a difference
/// above 1e150 or below 1e-150), the norm of the difference divided by its largest component,
/// times that component.
double Distance(const Point& a, const Point& b);

/// One input fiber: `count` points, x y z interleaved, and optionally one value per point.
struct Fiber
{
  const double* xyz = nullptr;
  const double* values = nullptr; // may be null: only the geometry is resampled
  std::size_t count = 0;
};

/// Resamples `fiber` to `nodes` (>= 2) points at equal arc length (step 1 above); `values`
/// (nodes entries) receives the interpolated values when both it and fiber.values are given.
/// Returns false, writing nothing, when the fiber cannot be resampled.
bool ResampleFiber(const Fiber& fiber, int nodes, Point* points, double* values);

/// True when `fiber` should be reversed to agree with `standard` (both resampled to the same
/// number of points, normally OrientationNodes): step 2.
bool ShouldFlip(const std::vector<Point>& fiber, const std::vector<Point>& standard);

/// True when the fiber's last point is nearer to `target` than its first (step 2).
bool ShouldFlipTowards(const Fiber& fiber, const Point& target);

/// How fibers are oriented before they are resampled: as the standard (the bundle's first
/// fiber that can be resampled, Standard() below), towards a point, or as they come.
struct Orientation
{
  enum class Mode
  {
    FirstFiber,
    TowardsPoint,
    AsGiven
  };
  Mode mode = Mode::FirstFiber;
  std::vector<Point> standard; // FirstFiber: the standard resampled to OrientationNodes
  Point target = Point::Zero(); // TowardsPoint
};

/// The standard for Mode::FirstFiber: the first fiber of `fibers` that can be resampled, at
/// OrientationNodes points (empty when none can).
std::vector<Point> Standard(const std::vector<Fiber>& fibers);

/// Orients and resamples one fiber (steps 1 and 2): false when it cannot be resampled.
/// `flipped` (may be null) tells whether it was reversed.
bool PrepareFiber(const Fiber& fiber, int nodes, const Orientation& orientation, Point* points,
  double* values, bool* flipped);

/// A bundle resampled to the same number of nodes, fiber-major: node k of fiber f is at
/// index f * nodes + k. values has the same layout (NaN where a value is unknown).
struct Bundle
{
  int nodes = 0;
  std::size_t fibers = 0;
  std::vector<Point> points;
  std::vector<double> values;
};

/// One node's points and values of every fiber, gathered contiguously (the bundle is
/// fiber-major: reading a node straight from it strides across the whole bundle, 5 times),
/// with room for the weights and the sorted values.
struct NodeSamples
{
  std::vector<Point> points;
  std::vector<double> values;
  std::vector<double> weights;
  std::vector<double> sorted;
};

/// Copies node `node` of every fiber into `samples` (reusing its memory).
void GatherNode(const Bundle& bundle, int node, NodeSamples& samples);

/// DIPY's gaussian_weights of the gathered points (step 3) into samples.weights (sum 1).
void GaussianWeights(NodeSamples& samples);

/// DIPY's gaussian_weights at one node (step 3): bundle.fibers weights that sum to 1.
void GaussianWeightsAtNode(const Bundle& bundle, int node, double* weights);

/// The profile's statistics at one node (step 4).
struct NodeStatistics
{
  double mean = 0.0;
  double standardDeviation = 0.0;
  double median = 0.0;
  double percentile5 = 0.0;
  double percentile95 = 0.0;
  std::size_t fiberCount = 0; // fibers with a finite value at this node
  Point core = Point::Zero(); // the mean of the fibers' points at this node
};

/// Statistics of gathered samples with their weights (step 4). With no finite value at the
/// node, every statistic is 0 and fiberCount 0 (the caller warns).
NodeStatistics Summarize(NodeSamples& samples);

/// Statistics at `node` given that node's weights; `scratch` is reused between calls.
NodeStatistics ProfileAtNode(
  const Bundle& bundle, int node, const double* weights, std::vector<double>& scratch);

/// Gather, weights and statistics of one node, `samples` reused between calls.
NodeStatistics ProfileNode(const Bundle& bundle, int node, NodeSamples& samples);

/// numpy.percentile(sorted, q) with its default linear interpolation; sorted non-empty.
double Percentile(const std::vector<double>& sorted, double q);

/// Arc length from the first point to each point of a polyline.
std::vector<double> ArcPositions(const std::vector<Point>& polyline);

/// Every fiber through PrepareFiber, serially; fibers that cannot be resampled are left out
/// and counted in `skipped`.
Bundle PrepareBundle(const std::vector<Fiber>& fibers, int nodes, Orientation orientation,
  std::size_t* skipped);

/// The whole profile, serially (the reference the threaded filter is tested against).
struct Profile
{
  std::vector<NodeStatistics> nodes;
  std::vector<double> position;
};
Profile ComputeProfile(const Bundle& bundle);
} // namespace profile
} // namespace dti
