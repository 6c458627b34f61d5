// DTISpiralCurl.h: the spiral curls of the paper's section 5 (Eqs. 8-11), one fiber at a time.
//
// For a fiber F with vertices P_i and tensors D_i the curl is the polyline
//
//   C(t_i) = P_i + a2(D_i) cos(W t_i) e2(D_i) + a3(D_i) sin(W t_i) e3(D_i)          (Eq. 8, 9)
//
// with t_i = t0 + (arc length of F from its first vertex to P_i), t0 a per-fiber phase, W the
// frequency (radians per unit length), and the amplitudes of Eq. 10, a2 = A ln2, a3 = A ln3
// (AmplitudeMapping::NormalizedEigenvalues, the default; ln_i of Eq. 1, DTIMeasures.h), or
// AmplitudeMapping::CpRange (below). docs/spiral-curl.md has the derivations and measurements;
// Testing/Cxx/TestSpiralCurl*.cxx tests every rule written here.
//
// Per-fiber phase: t0 = phi0 / W, phi0 = 2 pi U(seed, fiber index) with U a counter-based hash
// (splitmix64, as the phantom noise), so it depends only on (seed, index): reproducible and
// independent of thread count and order. With randomPhase off, t0 = 0 for every fiber.
//
// Resampling: a turn is 2 pi / W long; a segment longer than h = 2 pi / (W samplesPerTurn) is
// split into ceil(length / h) equal parts. Inserted vertices interpolate position AND tensor
// linearly between the segment's end points (the tensor, not its eigenvectors, which have no
// sign and may swap). Segments no longer than h are kept, so a fiber that is dense enough comes
// out with exactly its own vertices.
//
// The frame (e2, e3) is made continuous along the fiber: e2 . e2prev >= 0 and e3 . e3prev >= 0
// (each sign chosen on its own; the right-handed frame is then (e2 x e3, e2, e3), and e1's sign
// never enters Eq. 11). Where the tensor leaves directions undetermined (EigenSystem flags):
// - e1 undefined (l1 = l2, planar, e.g. cp = 1): e3 is the plane normal and e2 is taken in the
//   plane perpendicular to the fiber tangent T, e2 = e3 x T / |e3 x T| (so that the curl is a
//   visible sine in the diffusion plane; the tangent stands for e1, as in the paper, where
//   fibers follow e1). If T is (nearly) along e3: the previous e2 projected into the plane
//   (parallel transport), else the solver's e2;
// - e3 undefined (l2 = l3, e.g. linear or linear-to-spherical): e2 is the previous e2 projected
//   onto the plane perpendicular to e1 (parallel transport: no twist, no jump), e3 = e1 x e2;
//   at the first vertex the solver's basis;
// - both undefined (isotropic, cs = 1): the plane is the one perpendicular to T (the previous
//   e1 if there is no tangent); e2 is transported as above, e3 = T x e2 (a helix around F);
// - no diffusion (zero tensor, or every eigenvalue <= 0) and NaN/Inf tensors: displacement 0,
//   the vertex stays on F; the frame carried to the next vertex is unchanged.
// The tangent at an input vertex is the normalized sum of the unit directions of its nearest
// non-degenerate segments on both sides (duplicate points skipped); inside a segment it is that
// segment's direction. A fiber of one point (or only duplicate points) has no tangent.
//
// The eigen-analysis of a fiber's (resampled) tensors is warm-started from vertex to vertex
// (DTIEigenWarmStart.h: the contract and accuracy of dti::ComputeEigenSystem, which it
// falls back to for first vertices, jumps and near-degenerate tensors).
//
// No heap allocation happens per vertex: the caller gives the output buffers; FiberCurl's
// scratch (per segment and per curl vertex, the analysis) lives in a Workspace the caller
// reuses across fibers. AnalyzeFiber / SynthesizeFiber split the work so that callers can cache the
// expensive, parameter-independent half (vtkDTISpiralCurl does).
#pragma once

#include "DTIEigenSystem.h"
#include "DTITensor.h"

#include <cstdint>
#include <string>
#include <vector>

namespace dti
{
namespace curl
{
enum class AmplitudeMapping
{
  /// Eq. 10: a2 = A ln2, a3 = A ln3 (the paper; the default).
  NormalizedEigenvalues = 0,
  /// The paper's section 7 suggestion, tuned to a known cp range [cpLow, cpHigh]: writing Eq. 10
  /// as a2 = A (cs/3 + cp/2), a3 = A cs/3, the planar part cp is replaced by
  /// s = clamp((cp - cpLow) / (cpHigh - cpLow), 0, 1): a2 = A (cs/3 + s/2), a3 = A cs/3.
  /// Curls of cp <= cpLow are round (as if cp = 0), those of cp >= cpHigh are flattened as
  /// much as a purely planar tensor's. cpLow = 0, cpHigh = 1 gives Eq. 10 exactly.
  CpRange = 1
};

struct Parameters
{
  double amplitude = 2.0;  ///< A, in world units (mm)
  double frequency = 1.0;  ///< W, radians per world unit (rad/mm)
  std::uint64_t randomSeed = 0;
  bool randomPhase = true; ///< off: t0 = 0 for every fiber
  int samplesPerTurn = 16; ///< minimum vertices per turn (2 pi / W) after resampling
  AmplitudeMapping mapping = AmplitudeMapping::NormalizedEigenvalues;
  double cpLow = 0.0;      ///< CpRange only
  double cpHigh = 1.0;     ///< CpRange only
};

/// Limits CheckParameters enforces (beyond them the curl means nothing or would not fit in
/// memory).
constexpr int kMinSamplesPerTurn = 3;
constexpr int kMaxSamplesPerTurn = 1000;
constexpr double kMaxAmplitude = 1e6;

/// Empty when `p` is usable, otherwise a sentence naming the bad field and the valid range.
std::string CheckParameters(const Parameters& p);

/// phi0 = W t0 of fiber `fiberIndex`, in radians in [0, 2 pi) (0 when randomPhase is off).
/// Kept as an angle so that the phase keeps full precision for any W.
double FiberPhaseAngle(const Parameters& p, std::uint64_t fiberIndex);

/// h = 2 pi / (W samplesPerTurn): the longest segment the resampling keeps.
double MaximumSegmentLength(const Parameters& p);

/// How many parts a segment of `length` is split into (>= 1). Saturates at 2^40 so that absurd
/// inputs cannot overflow; callers compare totals against their own limit.
std::int64_t SegmentParts(double length, double maximumSegmentLength);

/// Number of curl vertices of a fiber of `n` points (0 for n = 0).
std::int64_t ResampledCount(const Vector3* points, std::int64_t n, double maximumSegmentLength);

/// The amplitudes (a2, a3) of the mapping for sorted eigenvalues l1 >= l2 >= l3. Returns false
/// (and 0, 0) when the tensor carries no diffusion (every eigenvalue <= 0 or non-finite).
bool Amplitudes(const Parameters& p, const Vector3& sortedEigenvalues, double& a2, double& a3);

/// Where each curl vertex comes from: input vertex `first` and, with weight `weight` in [0, 1),
/// its successor (weight 0: exactly input vertex `first`). Lets callers interpolate their own
/// per-vertex data the same way the tensors were.
struct Source
{
  std::int64_t first = 0;
  double weight = 0.0;
};

/// One curl vertex before the parameters that are cheap to change (A, W in the angle, phase)
/// are applied: the curl is C = position + A (cos(W t + phi0) u2 + sin(W t + phi0) u3).
/// Computing it needs the eigen-analysis (warm-started along the fiber, DTIEigenWarmStart.h)
/// and the frame rules; applying it costs about a tenth of that (docs/spiral-curl.md), so a
/// caller that keeps these can redo the curl for a new A, seed or
/// phase without any eigen-analysis.
/// (No default values: AnalyzeFiber writes every field, and large arrays of these need not be
/// filled first.)
struct Analysis
{
  Vector3 position; ///< F(t): the (resampled) fiber vertex
  double t;         ///< arc length from the fiber's first vertex (no t0)
  Vector3 u2;       ///< (a2 / A) e2
  Vector3 u3;       ///< (a3 / A) e3
};

/// The data of `v` grown to at least n elements. Never shrinks it: a scratch vector reused from
/// fiber to fiber keeps its elements (shrinking and growing again would construct them anew for
/// every fiber).
template <typename T>
T* Grown(std::vector<T>& v, std::int64_t n)
{
  if (v.size() < static_cast<std::size_t>(n))
    v.resize(static_cast<std::size_t>(n));
  return v.data();
}

/// Reusable scratch space of FiberCurl (one per thread).
struct Workspace
{
  std::vector<Vector3> segmentDirection;
  std::vector<Vector3> nextDirection;
  std::vector<double> segmentLength;
  std::vector<std::int64_t> segmentParts;
  std::vector<Tensor> tensor;       ///< per curl vertex, where the fiber is resampled
  std::vector<EigenSystem> eigen;   ///< per curl vertex
  std::vector<Analysis> analysis;
};

/// Output buffers of FiberCurl, each sized for ResampledCount(...) vertices; any may be null.
struct FiberOutput
{
  double* curl = nullptr;         ///< 3 per vertex: C(t)
  double* displacement = nullptr; ///< 3 per vertex: C(t) - F(t)
  Source* source = nullptr;
};

/// The expensive half of FiberCurl: resampling, eigen-analysis, frames and amplitudes of one
/// fiber, into `analysis` (and `source`, if not null), each of ResampledCount(...) entries.
/// Depends on p only through the amplitude mapping, cp range, frequency and samplesPerTurn
/// (the last two only through MaximumSegmentLength), not on amplitude or phase.
void AnalyzeFiber(const Parameters& p, const Vector3* points, const Tensor* tensors,
  std::int64_t n, Workspace& workspace, Analysis* analysis, Source* source);

/// sin and cos of x[0..n) (errors below 3 ulp, and below 1e-18 absolute next to the zeros of
/// sin and cos: TestEigenWarmStart.cxx, SinCosWithinThreeUlpAwayFromZeros), for
/// |x| <= kSinCosLimit; several times faster than std::sin and std::cos and vectorizable
/// (SynthesizeFiber uses it, and std::sin / std::cos for fibers with larger angles).
constexpr double kSinCosLimit = 1e5;
void SinCos(const double* x, std::int64_t n, double* sine, double* cosine);

/// The cheap half: the curl (and displacement) of `m` analysed vertices of fiber `fiberIndex`
/// for the amplitude, frequency and phase of `p`. `curl` or `displacement` may be null.
void SynthesizeFiber(const Parameters& p, std::uint64_t fiberIndex, const Analysis* analysis,
  std::int64_t m, double* curl, double* displacement);

/// The curl of one fiber of `n` vertices `points` with tensors `tensors` (symmetric):
/// AnalyzeFiber, then SynthesizeFiber. Writes ResampledCount(points, n, MaximumSegmentLength(p))
/// vertices; p must pass CheckParameters.
void FiberCurl(const Parameters& p, std::uint64_t fiberIndex, const Vector3* points,
  const Tensor* tensors, std::int64_t n, Workspace& workspace, const FiberOutput& out);
} // namespace curl
} // namespace dti
