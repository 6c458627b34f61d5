// DTIEigenWarmStart.cxx: warm-started eigen-analysis along a fiber (see the header).
//
// One step, with V = (v0, v1, v2) the current frame and A = V^T D V (D scaled as in
// DTIEigenSystem.cxx: by the exact power of two that brings max|entry| into [0.5, 1)):
// - diagonal a_i, off-diagonal b_ij, gaps g_ij = a_i - a_j (i < j, all > 0 when the order holds),
//   r_ij = b_ij / g_ij;
// - second-order perturbation theory (Rayleigh-Schroedinger, the diagonal of A as the unperturbed
//   spectrum): the eigenvector of a_i is v_i + sum_j K_ij v_j with
//   K_ij = b_ij / (a_i - a_j) + b_jk b_ki / ((a_i - a_j)(a_i - a_k)), k the third index; the
//   eigenvalues are a_i + sum_j b_ij^2 / (a_i - a_j); both with errors O(rho^3), with
//   rho = max|b_ij| / min g_ij (which bounds every term of order n by ~rho^n);
// - new e1 = normalized (v0 + K01 v1 + K02 v2), e2 = the same for v1 made orthogonal to e1,
//   e3 = e1 x e2 (right-handed). The normalizations must be exact to rounding: the Rayleigh
//   quotients a_i of the next step take the vectors as unit (a truncated series for
//   1/sqrt(1 + d) alone left vectors off unit length by ~1e-8 after a step with rho ~ 0.1,
//   and eigenvalue errors of 1e-10; see InverseSqrtNearOne).
// The last step (rho <= kWarmAcceptRatio on entry) leaves eigenvector errors ~rho^3 and
// eigenvalue errors ~rho^3 g, i.e. at the rounding level of the products themselves.
#include "DTIEigenWarmStart.h"

#include "DTIFloatBits.h"
#include "DTIEigenWarmStep.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <cfloat>
#include <cmath>
#include <cstring>

namespace dti
{
namespace
{
using bits::ApplySignConvention;
using bits::ExponentOf;
using bits::FiniteBits;
using bits::ScaleByPowerOfTwo;
inline void Remember(const Tensor& d, const EigenSystem& es, WarmFrame& warm)
{
  if (!warm.remember)
  {
    return;
  }
  warm.lastTensor = d;
  warm.last = es;
  warm.haveLast = true;
}

// True when a and b are bit for bit the same tensor (inline: a memcmp call per vertex showed).
// Along a fiber the first entries nearly always differ: that one comparison answers (a
// well-predicted branch), instead of all nine entries of both tensors loaded and compared for
// every lane of every row (lockstep time / full-solver time on the helix fibers 0.409 against
// 0.431, four interleaved rounds; docs/spiral-curl.md, item 14).
inline bool SameBits(const Tensor& a, const Tensor& b)
{
  std::uint64_t a0, b0;
  std::memcpy(&a0, a.data(), sizeof a0);
  std::memcpy(&b0, b.data(), sizeof b0);
  if (a0 != b0)
  {
    return false;
  }
  std::uint64_t x[9], y[9];
  std::memcpy(x, a.data(), sizeof x);
  std::memcpy(y, b.data(), sizeof y);
  std::uint64_t differ = 0;
  for (int i = 0; i < 9; ++i)
  {
    differ |= x[i] ^ y[i];
  }
  return differ == 0;
}

// True when d is bit for bit the tensor of the previous call.
inline bool Repeated(const Tensor& d, const WarmFrame& warm)
{
  return warm.haveLast && SameBits(d, warm.lastTensor);
}

EigenSystem Full(const Tensor& d, WarmFrame& warm)
{
  const EigenSystem es = ComputeEigenSystem(d, DefaultEigenSolver());
  ++warm.fullCount;
  if (es.status == EigenStatus::Ok)
  {
    warm.vectors = es.vectors;
    warm.valid = true;
  }
  Remember(d, es, warm);
  return es; // NaN, Inf or zero: the frame of the last good vertex is kept
}
} // namespace

namespace
{
// The scaled upper triangle of d mirrored into `s` (as DTIEigenSystem.cxx); false for NaN, Inf
// and zero tensors, which the full solver classifies.
inline bool ScaledTensor(const Tensor& d, Eigen::Matrix3d& s, int& e)
{
  std::uint64_t nonFinite = 0;
  for (int i = 0; i < 9; ++i)
  {
    nonFinite |= static_cast<std::uint64_t>(!FiniteBits(d.data()[i]));
  }
  const double m = bits::MaxAbsUpperTriangle(d);
  if (nonFinite || m == 0.0)
  {
    return false;
  }
  e = ExponentOf(m);
  s = bits::ScaledSymmetric(d, e);
  return true;
}

// The lockstep step, chosen at run time: AVX2 where the CPU has it, else SSE2; the two give the
// same bits (no FMA, sums in a fixed order), so the curl's output is the same on every x86-64
// CPU. The FMA build (DTIEigenWarmStepFma.cxx) differs in the last bits and is not chosen
// by default: its gain on the curl filter's workloads was within the noise of BenchSpiralCurl
// (DTI_WARM_STEP=fma against avx2, 2026-12-18), not worth output that depends on the CPU; tests
// and benchmarks can still ask for it (UseWarmStep). Both WarmEigenSystem and FiberEigenSystems
// call this one, so they agree bit for bit.
void StepLanesDefault(warm::Lanes& x)
{
  warm::StepLanes(x);
}
using StepFunction = void (*)(warm::Lanes&);
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
__attribute__((target("avx2"))) void StepLanesAvx2(warm::Lanes& x)
{
  warm::StepLanes(x);
}
// The build of `step`, or null where the CPU or this build lacks it.
StepFunction StepOf(WarmStep step)
{
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2");
  const bool fma = warm::kStepLanesFma && avx2 && __builtin_cpu_supports("fma");
  switch (step)
  {
    case WarmStep::Fastest:
      return avx2 ? &StepLanesAvx2 : &StepLanesDefault;
    case WarmStep::Sse2:
      return &StepLanesDefault;
    case WarmStep::Avx2:
      return avx2 ? &StepLanesAvx2 : nullptr;
    case WarmStep::Fma:
      return fma ? warm::kStepLanesFma : nullptr;
  }
  return nullptr;
}
#else
StepFunction StepOf(WarmStep step)
{
  return step == WarmStep::Fastest || step == WarmStep::Sse2 ? &StepLanesDefault : nullptr;
}
#endif
std::atomic<StepFunction>& CurrentStep()
{
  static std::atomic<StepFunction> step(StepOf(WarmStep::Fastest));
  return step;
}
inline void Step(warm::Lanes& x)
{
  CurrentStep().load(std::memory_order_relaxed)(x);
}
using warm::kVectorLanes;
using warm::Lanes;
using warm::Vd;
using warm::Vm;

// The warm result of lane c into `out` if its steps converged (true; else false, and the caller
// asks the full solver). The carried frame of a converged lane is the lane's own frame
// (FiberEigenSystems keeps it there; WarmEigenSystem copies it to warm.vectors): its signs may
// differ from out's, which has the sign convention, and sign flips of the frame change no bit of
// the next step's result but signs (every operation of a step is odd or even in each vector).
inline bool Finish(const Lanes& x, int c, WarmFrame& warm, EigenSystem& out)
{
  const double l0 = x.l[0][c], l1 = x.l[1][c], l2 = x.l[2][c];
  if (!(x.ok[c] != 0 && x.unit[c] != 0 && x.rho[c] <= kWarmAcceptRatio && l0 > l1 && l1 > l2))
  {
    return false;
  }
  ++warm.warmCount;
  Vector3 v0(x.v[0][c], x.v[1][c], x.v[2][c]);
  Vector3 v1(x.v[3][c], x.v[4][c], x.v[5][c]);
  ApplySignConvention(v0);
  ApplySignConvention(v1);
  out.vectors.col(0) = v0;
  out.vectors.col(1) = v1;
  out.vectors.col(2) = v0.cross(v1);
  const double maxAbs = std::max(std::abs(l0), std::abs(l2));
  out.e1Defined = (l0 - l1) > kDegenerateGap * maxAbs;
  out.e3Defined = (l1 - l2) > kDegenerateGap * maxAbs;
  const double l[3] = { l0, l1, l2 };
  for (int i = 0; i < 3; ++i)
  {
    out.values[i] = std::min(std::max(ScaleByPowerOfTwo(l[i], x.exponent[c]), -DBL_MAX), DBL_MAX);
  }
  out.status = EigenStatus::Ok;
  return true;
}

// Starts lane c on tensor d from the carried frame (warm.vectors, copied into the lane unless
// `laneHasFrame`); false when the full solver must decide.
inline bool Start(Lanes& x, int c, const Tensor& d, const WarmFrame& warm, bool laneHasFrame)
{
  Eigen::Matrix3d s;
  if (!warm.valid || !ScaledTensor(d, s, x.exponent[c]))
  {
    return false;
  }
  x.sxx[c] = s(0, 0);
  x.sxy[c] = s(0, 1);
  x.sxz[c] = s(0, 2);
  x.syy[c] = s(1, 1);
  x.syz[c] = s(1, 2);
  x.szz[c] = s(2, 2);
  if (!laneHasFrame)
  {
    for (int i = 0; i < 9; ++i)
    {
      x.v[i][c] = warm.vectors(i % 3, i / 3);
    }
  }
  return true;
}

// Before a row's steps, on all lanes at once (whole-vector stores, which the step's vector loads
// can take straight from the store buffer; lane by lane stores would stall them): the per-step
// flags and estimates reset, and `stepping` the lanes that start.
inline void ResetRow(Lanes& x, Vm stepping)
{
  const Vd zero = {};
  x.ok = x.unit = Vm{} - 1;
  x.rho = zero;
  x.l[0] = x.l[1] = x.l[2] = zero;
  x.stepping = stepping;
}

// The steps of a row: every stepping lane steps until rho <= kWarmAcceptRatio on entry to its
// last step, a bound breaks, or kWarmMaximumSteps; `steps`: the steps each lane took. (One
// function for WarmEigenSystem and FiberEigenSystems, whose results must agree bit for bit;
// an out-parameter, since returning a 32-byte vector draws GCC's ABI note.)
inline void StepRow(Lanes& x, Vm& steps)
{
  steps = Vm{};
  for (int step = 0; step < kWarmMaximumSteps && warm::Any(x.stepping); ++step)
  {
    Step(x);
    steps -= x.stepping; // +1 on every lane that stepped
    x.stepping &= x.ok & (x.rho > kWarmAcceptRatio);
  }
}
// Every lane idle on a harmless problem (identity frame, tensor diag(1, 0.5, 0)).
inline void ResetLanes(Lanes& x)
{
  const Vd zero = {};
  x.sxx = zero + 1.0;
  x.syy = zero + 0.5;
  x.szz = x.sxy = x.sxz = x.syz = zero;
  for (int i = 0; i < 9; ++i)
    x.v[i] = zero + (i % 4 == 0 ? 1.0 : 0.0);
  for (int i = 0; i < 3; ++i)
    x.l[i] = zero;
  x.rho = zero;
  x.ok = x.unit = Vm{} - 1;
  x.stepping = Vm{};
  for (int c = 0; c < kVectorLanes; ++c)
    x.exponent[c] = 0;
}
} // namespace

EigenSystem WarmEigenSystem(const Tensor& d, WarmFrame& warm)
{
  if (Repeated(d, warm))
  {
    ++warm.warmCount;
    return warm.last;
  }
  // Lane 0 of the lockstep code (the other lanes idle): the same bits as FiberEigenSystems.
  Lanes x;
  ResetLanes(x);
  if (!Start(x, 0, d, warm, false))
  {
    return Full(d, warm);
  }
  ResetRow(x, Vm{ -1, 0, 0, 0 });
  Vm steps;
  StepRow(x, steps);
  warm.stepCount += steps[0];
  EigenSystem out;
  if (!Finish(x, 0, warm, out))
  {
    return Full(d, warm);
  }
  // The lane's frame as it is, as FiberEigenSystems carries it (its e3 is the step's cross
  // product, which may differ in the last bit from out's, made from the sign-fixed e1 and e2).
  for (int i = 0; i < 9; ++i)
  {
    warm.vectors(i % 3, i / 3) = x.v[i][0];
  }
  Remember(d, out, warm);
  return out;
}

bool UseWarmStep(WarmStep step)
{
  const StepFunction f = StepOf(step);
  if (f)
  {
    CurrentStep().store(f);
  }
  return f != nullptr;
}

int WarmLanes(std::int64_t m)
{
  return static_cast<int>(
    std::max<std::int64_t>(1, std::min<std::int64_t>(kWarmLanes, m / kWarmMinimumRun)));
}

void FiberEigenSystems(const Tensor* d, std::int64_t m, EigenSystem* out, WarmFrame* statistics)
{
  const int lanes = WarmLanes(m);
  WarmFrame warm[kWarmLanes];
  for (WarmFrame& w : warm)
  {
    w.remember = false; // the previous vertex is out[i - 1]
  }
  Lanes x;
  ResetLanes(x);
  bool started[kWarmLanes] = {};
  bool repeated[kWarmLanes] = {};
  bool laneHasFrame[kWarmLanes] = {}; // the lane holds warm[c]'s frame (else warm[c].vectors)
  std::int64_t begin[kWarmLanes + 1] = {};
  for (int c = 0; c <= lanes; ++c)
  {
    begin[c] = c * m / lanes;
  }
  std::int64_t run = 0; // the longest run
  for (int c = 0; c < lanes; ++c)
  {
    run = std::max(run, begin[c + 1] - begin[c]);
  }
  for (std::int64_t k = 0; k < run; ++k)
  {
    Vm stepping = {};
    for (int c = 0; c < lanes; ++c)
    {
      const std::int64_t i = begin[c] + k;
      // The previous vertex of the run stands for WarmEigenSystem's remembered call (no copy).
      repeated[c] = i < begin[c + 1] && i > begin[c] && SameBits(d[i], d[i - 1]);
      started[c] =
        i < begin[c + 1] && !repeated[c] && Start(x, c, d[i], warm[c], laneHasFrame[c]);
      stepping[c] = started[c] ? -1 : 0;
    }
    ResetRow(x, stepping);
    // A lane stops where WarmEigenSystem would: the results are the same bit for bit.
    Vd before[9]; // the frames the steps start from (restored if the full solver keeps them)
    for (int v = 0; v < 9; ++v)
    {
      before[v] = x.v[v]; // (not memcpy: GCC makes that a slow `rep movsq`)
    }
    Vm steps;
    StepRow(x, steps);
    for (int c = 0; c < lanes; ++c)
    {
      warm[c].stepCount += steps[c];
    }
    for (int c = 0; c < lanes; ++c)
    {
      const std::int64_t i = begin[c] + k;
      if (repeated[c])
      {
        ++warm[c].warmCount;
        out[i] = out[i - 1];
      }
      else if (i < begin[c + 1])
      {
        if (started[c] && Finish(x, c, warm[c], out[i]))
        {
          laneHasFrame[c] = true; // warm[c].vectors is left behind
          continue;
        }
        out[i] = Full(d[i], warm[c]);
        if (out[i].status == EigenStatus::Ok)
        {
          laneHasFrame[c] = false; // the full solver's frame, in warm[c].vectors
        }
        else if (started[c])
        {
          // No new frame: the one carried is the lane's before its refused steps.
          for (int v = 0; v < 9; ++v)
            x.v[v][c] = before[v][c];
        }
      }
    }
  }
  if (statistics)
  {
    for (int c = 0; c < lanes; ++c)
    {
      statistics->warmCount += warm[c].warmCount;
      statistics->fullCount += warm[c].fullCount;
      statistics->stepCount += warm[c].stepCount;
    }
  }
}
} // namespace dti
