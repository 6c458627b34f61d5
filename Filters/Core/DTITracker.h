// DTITracker.h: streamline tractography along e1 of an interpolated tensor field (paper
// section 3.1), VTK-free. Used by vtkDTIFiberTracking and by the C++ tests and benchmark.
//
// Schemes: Euler, midpoint, classical RK4 and Dormand-Prince 5(4), each defined once as its
// Butcher tableau (DTIButcherTableau.h) and run by one loop (DTITrackerSteps.h); the adaptive
// method's step size from DTIStepController.h.
//
// Contract (tested in Testing/Cxx/TestTracking*.cxx):
// - Direction field: e1 of the field's tensor, its sign aligned at EVERY stage: the first stage
//   of a step with the previous step's first-stage direction, every other stage (and the new
//   point) with the current step's first-stage direction. The seed starts both halves with its
//   own e1: +e1 forward, -e1 backward (sign convention of DTIEigenSystem.h, largest component
//   positive), never with the last direction of the other half.
// - Every field evaluation (each stage of each step, and the new point) is tested, in this
//   order: inside the volume (LeftVolume), cell free of invalid voxels (InvalidTensor), mask
//   (LeftMask), finite and not negative beyond the tolerance (InvalidTensor), anisotropy >=
//   threshold (LowAnisotropy), e1 defined (UndefinedDirection), angle to the reference
//   direction <= MaximumAngle (HighCurvature). A fixed-step method stops at the first failed
//   test, at the last point all of whose tests passed; the adaptive method first retries with
//   a shorter step (down to the minimum step), so it ends closer to the boundary. So every
//   output point is inside, valid, in the mask and above the threshold.
// - Length: the arc-length parameter of the integration (the sum of the step sizes h; the
//   field is a unit vector field, so this is the arc length of the traced curve; the sum of
//   the polyline's chords is shorter by O(h^2 curvature^2)). MaximumLength and MaximumSteps
//   apply to each half; the last step is shortened to end exactly at MaximumLength.
// - Output of one seed: one polyline ordered from the backward end through the seed to the
//   forward end; per point the arc length from the first point, and on request the
//   interpolated tensor and FA; per fiber the termination reason of each end. A seed that
//   fails its own tests, or a fiber shorter than MinimumLength or with fewer than 2 points,
//   gives no fiber (and says why).
// - Hot path: no heap allocation once the caller's buffer has grown, no virtual call (the
//   field is a template parameter), e1 from ComputePrincipalDirection. The two halves of a
//   fiber are traced together, one step of each at once, their stages interleaved statement
//   by statement (TensorGrid::Sample2, ComputePrincipalDirections2): the halves are
//   independent, so the processor overlaps their dependency chains (an evaluation is one long
//   chain: interpolation, cubic, cross product, normalisation, next position), clearly more
//   points per second than one half after the other (docs/tracking-accuracy.md). Each half does exactly the arithmetic it
//   does alone, so the output is the same to the bit (Testing/Cxx/TestTrackingTogether.cxx).
#pragma once

#include "DTITensor.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace dti
{
struct PrincipalDirection;
struct RegionSet;
class RegionWalk;

enum class Integrator : int
{
  Euler = 0,
  RungeKutta2 = 1,  ///< midpoint
  RungeKutta4 = 2,  ///< classical
  RungeKutta45 = 3  ///< Dormand-Prince 5(4), error control, first-same-as-last
};

enum class AnisotropyMeasure : int
{
  FA = 0,
  Cl = 1
};

/// Why one end of a fiber ended (also why a seed was rejected). Values are stable: the VTK
/// filter writes them into its TerminationReason cell array.
enum class Termination : std::uint8_t
{
  Seed = 0,               ///< this end is the seed (tracking in one direction only)
  LowAnisotropy = 1,      ///< FA or cl below the threshold
  HighCurvature = 2,      ///< angle to the previous direction above MaximumAngle
  MaximumLength = 3,      ///< MaximumLength reached (per half)
  MaximumSteps = 4,       ///< MaximumSteps taken (per half)
  LeftVolume = 5,         ///< next point outside the image
  LeftMask = 6,           ///< next point outside the mask
  InvalidTensor = 7,      ///< NaN, Inf or non-positive-definite tensor
  UndefinedDirection = 8, ///< l1 = l2: e1 is not defined (planar, isotropic or zero tensor)
  ExcludeRegion = 9,      ///< the fiber met an exclude region (rejected while traced)
  MissedRegion = 10,      ///< the fiber missed an include region or an end region
  None = 255              ///< internal: no termination
};
constexpr int kTerminationCount = 11;

/// A short name ("LowAnisotropy", ...), for tables and the field data of the VTK filter.
const char* TerminationName(Termination reason);

struct TrackingParameters
{
  Integrator integrator = Integrator::RungeKutta4;
  double stepSize = 0.5;         ///< mm (initial step of the adaptive method)
  double minimumStepSize = 0.01; ///< mm, adaptive method only
  double maximumStepSize = 2.0;  ///< mm, adaptive method only
  /// mm, adaptive method: the bound on every accepted step's local error estimate (5th- minus
  /// embedded 4th-order solution). Local errors add up: a fiber's integration error is bounded
  /// by the sum of its estimates (FiberResult::errorSum), at most steps x tolerance; the
  /// interpolation error of a sampled field comes on top (docs/tracking-accuracy.md checks both).
  double tolerance = 1e-4;
  AnisotropyMeasure measure = AnisotropyMeasure::FA;
  double threshold = 0.2;        ///< stop where the measure is below this
  double maximumAngle = 45.0;    ///< degrees, between successive directions
  double maximumLength = 200.0;  ///< mm, per half
  double minimumLength = 0.0;    ///< mm, whole fiber; shorter fibers are discarded
  long maximumSteps = 10000;     ///< per half
  bool forward = true;           ///< trace along +e1 of the seed
  bool backward = true;          ///< trace along -e1 of the seed
  double negativeTolerance = 0.01; ///< l3 < -tolerance max|l| is an invalid tensor
  bool recordTensors = false;    ///< store the interpolated tensor of every point
  bool recordFA = false;         ///< store the FA of every point
  /// Regions of interest (DTIRegion.h), or null: a fiber that meets an exclude region is
  /// dropped as soon as it does (its halves stop there), one that misses an include or end
  /// region is dropped at the end; the kept fibers are exactly those dti::Select keeps from the
  /// tracking without regions. Not owned; must outlive the tracker.
  const RegionSet* regions = nullptr;
  /// The regions see the points as the caller stores them: rounded to float when true (the
  /// VTK filter's single-precision output), so that selecting its output decides alike.
  bool regionsOnFloatPoints = false;
};

/// Per-point columns of fiber points.
struct FiberColumns
{
  std::vector<double> points;    ///< 3 per point, world mm
  std::vector<double> arcLength; ///< 1 per point, mm from the fiber's first point
  std::vector<double> tensors;   ///< 6 per point (XX YY ZZ XY YZ XZ), if recorded
  std::vector<double> fa;        ///< 1 per point, if recorded
  std::size_t PointCount() const { return this->arcLength.size(); }
  void Truncate(std::size_t pointCount);
};

/// Points of many fibers, appended one after the other (reuse it: clear, keep capacity).
struct FiberBuffer : FiberColumns
{
  /// Internal: the forward half of the fiber being traced, while both halves are traced
  /// together (see Tracker::Track).
  FiberColumns forward;
  void Clear();
};

struct FiberResult
{
  bool kept = false;       ///< a fiber was appended
  Termination rejection = Termination::None; ///< why the seed gave no fiber (if not kept)
  bool tooShort = false;   ///< rejected by MinimumLength or fewer than 2 points
  Termination startReason = Termination::Seed; ///< end at the fiber's first point
  Termination endReason = Termination::Seed;   ///< end at the fiber's last point
  std::size_t firstPoint = 0; ///< index of the fiber's first point in the buffer
  std::size_t pointCount = 0;
  double length = 0.0;     ///< mm
  long steps = 0;          ///< accepted steps, both halves
  long rejectedSteps = 0;  ///< adaptive method: retried steps
  double errorSum = 0.0;   ///< adaptive method: sum of the accepted steps' error estimates (mm)
  double errorMax = 0.0;   ///< adaptive method: largest accepted error estimate (mm)
};

/// Traces fibers through a field (TensorGrid or AnalyticTensorField, DTITensorField.h).
/// Thread-safe: Track is const; give each thread its own FiberBuffer.
template <class Field>
class Tracker
{
public:
  Tracker(const Field& field, const TrackingParameters& parameters);
  FiberResult Track(const Vector3& seed, FiberBuffer& buffer) const;

private:
  struct Probe;
  struct Half;
  Termination Evaluate(const Vector3& x, const Vector3& reference, Probe& out) const;
  Termination Classify(const PrincipalDirection& pd, const Vector3& reference, Probe& out) const;
  bool Evaluate2(const Vector3& xa, const Vector3& ra, Probe& a, const Vector3& xb,
    const Vector3& rb, Probe& b) const;
  template <int L>
  bool EvaluateLanes(
    const Vector3* x, const Vector3* reference, Probe* const* out, Termination& failed) const;
  template <class Scheme, int L>
  bool Attempt(Half* const* half, const double* h, Vector3* x1, Probe* next, double* error,
    Termination& failed) const;
  void Record(const Vector3& x, double arc, const Probe& p, FiberColumns& out) const;
  Termination TraceHalf(Half& half) const;
  Termination Step(Half& half) const;
  void Commit(Half& half, double step, double remaining, const Vector3& x1, const Probe& next) const;
  Vector3 AsStored(const Vector3& x) const;
  bool Regions(FiberResult& r, FiberBuffer& buffer, const RegionWalk* walk) const;
  template <class Scheme>
  Termination FixedStep(Half& half, double step, double remaining) const;
  bool Control(Half& half, double& step, double remaining, double error, bool canShrink,
    bool& rejectedBefore) const;
  Termination AdaptiveStep(Half& half, double step, int attempt, bool rejectedBefore,
    double remaining) const;
  template <class Scheme>
  void TraceHalvesTogether(Half& a, Half& b, Termination& endA, Termination& endB) const;
  void TraceBoth(Half& back, Half& front, Termination& backEnd, Termination& frontEnd) const;

  const Field& F;
  TrackingParameters P;
  double CosMaximumAngle;
};
} // namespace dti
