// DTIEigenWarmStep.h: the lockstep perturbation step of the warm-started eigen-analysis
// (DTIEigenWarmStart.cxx has the derivation), shared by the translation units that compile
// it for different instruction sets: DTIEigenWarmStart.cxx (SSE2, and AVX2 without FMA)
// and DTIEigenWarmStepFma.cxx (AVX2 with FMA contraction, ~30% fewer instructions).
// Everything here has internal linkage, so that no copy compiled for AVX2 can stand in for
// another (the linker merges inline functions with external linkage).
#pragma once

#include "DTIEigenWarmStart.h"

#include <cfloat>

// Four lanes of doubles and of masks (GCC/Clang vector extensions: SSE2 pairs by default, AVX2
// registers where StepLanes is compiled for AVX2). The helpers are inlined, never called across
// an ABI boundary: GCC's note that passing 32-byte vectors by value changes the ABI without AVX
// (-Wpsabi) does not apply. (GCC reports it at the end of a file, so the warning stays off for
// the rest of the files that include this one.)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace dti
{
namespace warm
{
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

static inline Vd Abs(Vd a)
{
  return (Vd)((Vm)a & (Vm{} + 0x7fffffffffffffffLL)); // clears the sign bits
}

static inline Vd Max(Vd a, Vd b)
{
  return a > b ? a : b;
}

// True when some lane of m is set.
static inline bool Any(Vm m)
{
  long long any = 0;
  for (int c = 0; c < kVectorLanes; ++c)
    any |= m[c];
  return any != 0;
}

// 1 / sqrt(x) for x = 1 + d, |d| < ~0.1, on the lanes of `on`, without a square root (none on
// vector extensions): the series 1 - d/2 + 3 d^2 / 8 (relative error ~5 |d|^3 / 16: below
// rounding for |d| <= 2e-6, which is every lane of a chain's last steps, |d| ~ rho^2), then a
// Newton step (which squares the error, times 1.5) on the lanes with |d| > 2e-6 and a second
// one on those with |d| > 1e-3: below rounding up to |d| = 0.05. Each lane's number of Newton
// steps depends on its own d only (a lane's result never depends on the others); the steps are
// skipped when no lane needs them. Finish refuses results whose last step did not start from
// unit vectors.
static inline Vd InverseSqrtNearOne(Vd x, Vm on)
{
  const Vd d = x - 1.0;
  Vd y = 1.0 - d * (0.5 - 0.375 * d);
  const Vd size = Abs(d);
  const Vm once = (size > 2e-6) & on;
  if (Any(once))
  {
    y = once ? y * (1.5 - (0.5 * x) * (y * y)) : y;
    const Vm twice = (size > 1e-3) & on;
    if (Any(twice))
    {
      y = twice ? y * (1.5 - (0.5 * x) * (y * y)) : y;
    }
  }
  return y;
}

// One perturbation step (DTIEigenWarmStart.cxx) on every stepping lane. Branch-free: a
// step out of bounds only clears `ok` (its numbers are then discarded by Finish). The sums in a
// fixed order: compiled without FMA contraction, the SSE2 and AVX2 versions give the same bits.
static inline __attribute__((always_inline)) void StepLanes(Lanes& x)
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
  // e1 = normalized u, u = v0 + K01 v1 + K02 v2; e2 = t = v1 + K10 v0 + K12 v2 made
  // orthogonal to u (o = t - (u.t / u.u) u: not to the normalized e1, so that the two
  // normalizations do not wait for each other), normalized; e3 = e1 x e2.
  const Vm on = x.stepping;
  const Vd u0 = (p0 + k01 * q0) + k02 * r0;
  const Vd u1 = (p1 + k01 * q1) + k02 * r1;
  const Vd u2 = (p2 + k01 * q2) + k02 * r2;
  const Vd t0 = (q0 + k10 * p0) + k12 * r0;
  const Vd t1 = (q1 + k10 * p1) + k12 * r1;
  const Vd t2 = (q2 + k10 * p2) + k12 * r2;
  const Vd uu = (u0 * u0 + u1 * u1) + u2 * u2;
  const Vd along = ((u0 * t0 + u1 * t1) + u2 * t2) / uu;
  const Vd o0 = t0 - along * u0, o1 = t1 - along * u1, o2 = t2 - along * u2;
  const Vd n0 = InverseSqrtNearOne(uu, on);
  const Vd n1 = InverseSqrtNearOne((o0 * o0 + o1 * o1) + o2 * o2, on);
  const Vd e0 = u0 * n0, e1 = u1 * n0, e2 = u2 * n0;
  const Vd f0 = o0 * n1, f1 = o1 * n1, f2 = o2 * n1;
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


/// StepLanes compiled with AVX2 and FMA (DTIEigenWarmStepFma.cxx), or null where the
/// compiler could not build it.
extern void (*const kStepLanesFma)(Lanes&);
} // namespace warm
} // namespace dti
