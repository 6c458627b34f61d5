// DTISpiralCurlWarmFrame.cxx: warm-started eigen-analysis along a fiber (see the header).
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
#include "DTISpiralCurlWarmFrame.h"

#include "DTIFloatBits.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>

namespace dti
{
namespace curl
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
inline bool SameBits(const Tensor& a, const Tensor& b)
{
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

// Four lanes of doubles and of masks (GCC/Clang vector extensions: SSE2 pairs by default, AVX2
// registers where StepLanes is compiled for AVX2). The helpers below are inlined, never called
// across an ABI boundary: GCC's note that passing 32-byte vectors by value changes the ABI
// without AVX (-Wpsabi) does not apply.
// (GCC reports it at the end of the file, so the warning stays off for the rest of this file.)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif
typedef double Vd __attribute__((vector_size(32)));
typedef long long Vm __attribute__((vector_size(32)));
constexpr int kVectorLanes = 4;
static_assert(kWarmLanes == kVectorLanes, "one vector of lanes");

// The warm chains of up to four runs in lockstep, one lane per run, structure of arrays: the
// same operations on every lane, vectorized across lanes, and the lanes' latency chains overlap.
struct Lanes
{
  Vd sxx, sxy, sxz, syy, syz, szz; // scaled tensor
  Vd v[9];                         // frame: v0 (x, y, z), v1, v2
  Vd l[3];                         // eigenvalue estimates of the last step
  Vd rho;                          // rho on entry to the last step
  Vm ok;                           // every step had its order, gaps and rho within bounds
  Vm unit;                         // the last step started from unit vectors
  Vm stepping;                     // lanes that take this step (the others keep their numbers)
  int exponent[kVectorLanes];
};

inline Vd Abs(Vd a)
{
  return a < 0.0 ? -a : a;
}

inline Vd Max(Vd a, Vd b)
{
  return a > b ? a : b;
}

// 1 / sqrt(x) for x = 1 + d, |d| < ~0.1, without a square root (none on vector extensions): the
// series 1 - d/2 + 3 d^2 / 8 (relative error 5 d^3 / 16) and two Newton steps (each squares
// the error, times 1.5): below rounding for |d| <= 0.05; the last step of a chain has
// |d| ~ rho^2 <= 1e-10, and Finish refuses results whose last step did not start from unit
// vectors.
inline Vd InverseSqrtNearOne(Vd x)
{
  const Vd d = x - 1.0;
  Vd y = 1.0 - d * (0.5 - 0.375 * d);
  y = y * (1.5 - (0.5 * x) * (y * y));
  return y * (1.5 - (0.5 * x) * (y * y));
}

// One perturbation step (the file comment) on every stepping lane. Branch-free: a step out of
// bounds only clears `ok` (its numbers are then discarded by Finish). No FMA and the sums in a
// fixed order: the SSE2 and AVX2 versions give the same bits.
inline __attribute__((always_inline)) void StepLanes(Lanes& x)
{
  const Vd sxx = x.sxx, sxy = x.sxy, sxz = x.sxz, syy = x.syy, syz = x.syz, szz = x.szz;
  const Vd p0 = x.v[0], p1 = x.v[1], p2 = x.v[2];
  const Vd q0 = x.v[3], q1 = x.v[4], q2 = x.v[5];
  const Vd r0 = x.v[6], r1 = x.v[7], r2 = x.v[8];
  // w = S v for the three frame vectors, then A = V^T S V.
  const Vd wp0 = (sxx * p0 + sxy * p1) + sxz * p2;
  const Vd wp1 = (sxy * p0 + syy * p1) + syz * p2;
  const Vd wp2 = (sxz * p0 + syz * p1) + szz * p2;
  const Vd wq0 = (sxx * q0 + sxy * q1) + sxz * q2;
  const Vd wq1 = (sxy * q0 + syy * q1) + syz * q2;
  const Vd wq2 = (sxz * q0 + syz * q1) + szz * q2;
  const Vd wr0 = (sxx * r0 + sxy * r1) + sxz * r2;
  const Vd wr1 = (sxy * r0 + syy * r1) + syz * r2;
  const Vd wr2 = (sxz * r0 + syz * r1) + szz * r2;
  const Vd a0 = (p0 * wp0 + p1 * wp1) + p2 * wp2;
  const Vd a1 = (q0 * wq0 + q1 * wq1) + q2 * wq2;
  const Vd a2 = (r0 * wr0 + r1 * wr1) + r2 * wr2;
  const Vd b01 = (p0 * wq0 + p1 * wq1) + p2 * wq2;
  const Vd b02 = (p0 * wr0 + p1 * wr1) + p2 * wr2;
  const Vd b12 = (q0 * wr0 + q1 * wr1) + q2 * wr2;
  const Vd g01 = a0 - a1, g12 = a1 - a2, g02 = a0 - a2;
  const Vd scale = Max(Abs(a0), Abs(a2));
  // The Rayleigh quotients a_i take the vectors as unit: checked for the last step.
  const Vd pp = (p0 * p0 + p1 * p1) + p2 * p2;
  const Vd qq = (q0 * q0 + q1 * q1) + q2 * q2;
  const Vm unit = (Abs(pp - 1.0) <= 8 * DBL_EPSILON) & (Abs(qq - 1.0) <= 8 * DBL_EPSILON);
  const Vd i01 = 1.0 / g01, i12 = 1.0 / g12, i02 = 1.0 / g02;
  const Vd r01 = b01 * i01, r02 = b02 * i02, r12 = b12 * i12;
  // Order kept, gaps well open, no jump (all false for NaN too).
  const Vm ok = (g01 > kWarmMinimumGap * scale) & (g12 > kWarmMinimumGap * scale) &
    (Max(Abs(r01), Max(Abs(r02), Abs(r12))) <= kWarmMaximumRatio);
  // The convergence measure: the largest coupling over the smallest gap. Every term of order n
  // of the perturbation series is bounded by ~rho^n with this rho, also when the gaps differ
  // by orders of magnitude (max |b_ij / g_ij| alone would not bound terms such as
  // b01 b02 / (g01 g12), and left errors of ~700 eps / gap at gap ratios of 500).
  const Vd rho = Max(Abs(b01), Max(Abs(b02), Abs(b12))) * Max(i01, i12);
  const Vd k01 = r01 + (r02 * b12) * i01;
  const Vd k02 = r02 + (r01 * b12) * i02;
  const Vd k10 = -r01 - (r12 * b02) * i01;
  const Vd k12 = r12 - (r01 * b02) * i12;
  const Vd l0 = (a0 + b01 * r01) + b02 * r02;
  const Vd l1 = (a1 - b01 * r01) + b12 * r12;
  const Vd l2 = (a2 - b02 * r02) - b12 * r12;
  // e1 = normalized (v0 + K01 v1 + K02 v2); e2 = (v1 + K10 v0 + K12 v2) made orthogonal to e1,
  // normalized; e3 = e1 x e2.
  const Vd u0 = (p0 + k01 * q0) + k02 * r0;
  const Vd u1 = (p1 + k01 * q1) + k02 * r1;
  const Vd u2 = (p2 + k01 * q2) + k02 * r2;
  const Vd n0 = InverseSqrtNearOne((u0 * u0 + u1 * u1) + u2 * u2);
  const Vd e0 = u0 * n0, e1 = u1 * n0, e2 = u2 * n0;
  const Vd t0 = (q0 + k10 * p0) + k12 * r0;
  const Vd t1 = (q1 + k10 * p1) + k12 * r1;
  const Vd t2 = (q2 + k10 * p2) + k12 * r2;
  const Vd dot = (e0 * t0 + e1 * t1) + e2 * t2;
  const Vd o0 = t0 - dot * e0, o1 = t1 - dot * e1, o2 = t2 - dot * e2;
  const Vd n1 = InverseSqrtNearOne((o0 * o0 + o1 * o1) + o2 * o2);
  const Vd f0 = o0 * n1, f1 = o1 * n1, f2 = o2 * n1;
  const Vm on = x.stepping;
  x.v[0] = on ? e0 : p0;
  x.v[1] = on ? e1 : p1;
  x.v[2] = on ? e2 : p2;
  x.v[3] = on ? f0 : q0;
  x.v[4] = on ? f1 : q1;
  x.v[5] = on ? f2 : q2;
  x.v[6] = on ? e1 * f2 - e2 * f1 : r0;
  x.v[7] = on ? e2 * f0 - e0 * f2 : r1;
  x.v[8] = on ? e0 * f1 - e1 * f0 : r2;
  x.l[0] = on ? l0 : x.l[0];
  x.l[1] = on ? l1 : x.l[1];
  x.l[2] = on ? l2 : x.l[2];
  x.rho = on ? rho : x.rho;
  x.unit = on ? unit : x.unit;
  x.ok = on ? (x.ok & ok) : x.ok;
}

// The lockstep step, compiled for AVX2 as well where the compiler can (x86-64 GCC or Clang),
// chosen at run time.
void StepLanesDefault(Lanes& x)
{
  StepLanes(x);
}
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
__attribute__((target("avx2"))) void StepLanesAvx2(Lanes& x)
{
  StepLanes(x);
}
inline void Step(Lanes& x)
{
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2)
    StepLanesAvx2(x);
  else
    StepLanesDefault(x);
}
#else
inline void Step(Lanes& x)
{
  StepLanesDefault(x);
}
#endif

// The warm result of lane c for the tensor d into `out` if its steps converged (true; else
// false, and the caller asks the full solver). The carried frame of a converged lane is the lane's own frame (FiberEigenSystems keeps it there;
// WarmEigenSystem copies it to warm.vectors): its signs may differ from out's, which has the
// sign convention, and sign flips of the frame change no bit of the next step's result but
// signs (every operation of a step is odd or even in each vector).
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
  x.ok[c] = -1;
  x.unit[c] = -1;
  x.rho[c] = 0.0;
  x.l[0][c] = x.l[1][c] = x.l[2][c] = 0.0;
  return true;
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
  x.stepping[0] = -1;
  for (int step = 0; step < kWarmMaximumSteps && x.stepping[0]; ++step)
  {
    ++warm.stepCount;
    Step(x);
    x.stepping[0] = x.ok[0] != 0 && x.rho[0] > kWarmAcceptRatio ? -1 : 0;
  }
  EigenSystem out;
  if (!Finish(x, 0, warm, out))
  {
    return Full(d, warm);
  }
  warm.vectors = out.vectors;
  Remember(d, out, warm);
  return out;
}

int WarmLanes(std::int64_t m)
{
  return static_cast<int>(std::max<std::int64_t>(1, std::min<std::int64_t>(kWarmLanes, m / kWarmMinimumRun)));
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
    bool any = false;
    for (int c = 0; c < lanes; ++c)
    {
      const std::int64_t i = begin[c] + k;
      // The previous vertex of the run stands for WarmEigenSystem's remembered call (no copy).
      repeated[c] = i < begin[c + 1] && i > begin[c] && SameBits(d[i], d[i - 1]);
      started[c] =
        i < begin[c + 1] && !repeated[c] && Start(x, c, d[i], warm[c], laneHasFrame[c]);
      x.stepping[c] = started[c] ? -1 : 0;
      any = any || started[c];
    }
    // A lane stops where WarmEigenSystem would: the results are the same bit for bit.
    Vd before[9]; // the frames the steps start from (restored if the full solver keeps them)
    std::memcpy(before, x.v, sizeof before);
    for (int step = 0; step < kWarmMaximumSteps && any; ++step)
    {
      Step(x);
      any = false;
      for (int c = 0; c < lanes; ++c)
      {
        if (x.stepping[c])
        {
          ++warm[c].stepCount;
          x.stepping[c] = x.ok[c] != 0 && x.rho[c] > kWarmAcceptRatio ? -1 : 0;
          any = any || x.stepping[c] != 0;
        }
      }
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
} // namespace curl
} // namespace dti
