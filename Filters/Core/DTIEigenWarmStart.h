// DTIEigenWarmStart.h: the eigen-analysis of the tensors along one fiber, warm-started
// from the previous vertex's frame.
//
// Tensors along a tracked (or resampled) fiber change little from vertex to vertex, so the
// previous vertex's eigenvectors V nearly diagonalize the next tensor: A = V^T D V has
// off-diagonal entries b_ij much smaller than the gaps g_ij = a_ii - a_jj. One step of
// second-order perturbation theory then gives the eigenvectors with an error of order rho^3,
// rho = max |b_ij| / min g_ij (cubic convergence, like a Newton step). WarmEigenSystem repeats
// such steps until rho <= kWarmAcceptRatio on entry to a step, so that the last step leaves
// errors at the rounding level of the products themselves (measured in
// Testing/Cxx/TestEigenWarmStart.cxx: as accurate as the full solver). A step costs two
// 3x3 products, three divisions and ~60 more multiplications and additions, no square root;
// FiberEigenSystems runs four chains as the lanes of one vector (docs/spiral-curl.md, Speed:
// about half the full solver's time per tensor on tracked-like fibers).
//
// It hands the tensor to dti::ComputeEigenSystem (and restarts the warm frame from its result)
// whenever the warm step is not safe: no previous frame (first vertex), NaN/Inf or zero tensor,
// a relative gap g_ij / max|a| below kWarmMinimumGap (near-degenerate tensors, whose
// eigenvectors the full solver's degeneracy rules decide), some |b_ij| / g_ij above
// kWarmMaximumRatio (a jump of the frame, or eigenvalues that swapped order), or no
// convergence within kWarmMaximumSteps. So the result keeps the whole contract of
// DTIEigenSystem.h: sorted eigenvalues, orthonormal right-handed frame with its sign
// convention, degeneracy flags, statuses, scale invariance (D is scaled by the same exact power
// of two), and it is a pure function of the tensors of its run of the fiber (deterministic for
// any thread count). A tensor bit-identical to the previous one gets the previous result.
#pragma once

#include "DTIEigenSystem.h"

#include <cstdint>

namespace dti
{
/// Smallest relative eigenvalue gap the warm step accepts (the guarded closed form hands over
/// at the same gap).
constexpr double kWarmMinimumGap = 1e-3;
/// Largest |b_ij| / g_ij at which a warm step is taken (beyond it: full solver).
constexpr double kWarmMaximumRatio = 0.2;
/// rho = max |b_ij| / min g_ij at or below which a step is the last one (its error is ~rho^3).
constexpr double kWarmAcceptRatio = 1e-5;
/// Perturbation steps before giving up and calling the full solver.
constexpr int kWarmMaximumSteps = 4;

/// The state carried along one fiber: the eigenvectors of the last vertex with a finite,
/// non-zero tensor. Start every fiber with a default-constructed one.
struct WarmFrame
{
  /// columns e1, e2, e3 of the last vertex (up to their signs: the frame the next step starts
  /// from, not necessarily with the sign convention of its result)
  Eigen::Matrix3d vectors = Eigen::Matrix3d::Identity();
  bool valid = false;
  // The last tensor and its result: a tensor bit-identical to the previous one (duplicate
  // points, constant stretches) gets the identical result, as from the full solver.
  Tensor lastTensor;
  EigenSystem last;
  bool haveLast = false;
  bool remember = true;
  // Statistics for tests and benchmarks: vertices solved by warm steps / by the full solver,
  // and the warm steps taken.
  std::int64_t warmCount = 0;
  std::int64_t fullCount = 0;
  std::int64_t stepCount = 0;
};

/// The builds of the lockstep step (DTIEigenWarmStep.h). Sse2 and Avx2 (no FMA) give the
/// same bits; Fma (AVX2 with fused multiply-adds) differs from them in the last bits, within
/// the same error bounds. By default (Fastest) AVX2 or SSE2 runs, whichever the CPU has: the same
/// bits on every x86-64 CPU; Fma only when asked for.
enum class WarmStep
{
  Fastest,
  Sse2,
  Avx2,
  Fma
};

/// Makes `step` the build that WarmEigenSystem and FiberEigenSystems use from now on, in the
/// whole process (for tests and benchmarks: not while other threads are solving). Returns false,
/// and changes nothing, where the CPU or this build of the library lacks it.
bool UseWarmStep(WarmStep step);

/// The eigen-analysis of `d` (same result contract as dti::ComputeEigenSystem with the default
/// solver), warm-started from and updating `warm`.
EigenSystem WarmEigenSystem(const Tensor& d, WarmFrame& warm);

/// Chains FiberEigenSystems runs side by side, and the shortest run it cuts.
constexpr int kWarmLanes = 4;
constexpr std::int64_t kWarmMinimumRun = 16;

/// How many runs FiberEigenSystems cuts a fiber of m vertices into: min(kWarmLanes,
/// m / kWarmMinimumRun), at least 1 (a function of m only: deterministic).
int WarmLanes(std::int64_t m);

/// The eigen-analysis of the m tensors d of one fiber, in order, into out. The fiber is cut into
/// WarmLanes(m) runs of consecutive vertices; each run is a warm chain (WarmEigenSystem from
/// vertex to vertex, its first vertex solved in full) and the runs advance in lockstep, so
/// that the CPU overlaps their latency chains (one chain is a sequence of dependent products
/// and divisions; several independent ones fill the pipelines). Each result equals
/// WarmEigenSystem along its run bit for bit. Adds the chains' counts to `statistics` if given.
void FiberEigenSystems(
  const Tensor* d, std::int64_t m, EigenSystem* out, WarmFrame* statistics = nullptr);
} // namespace dti
