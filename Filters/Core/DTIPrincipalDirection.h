// DTIPrincipalDirection.h: the fast path of the tracker's inner loop, e1 and the eigenvalues of
// one symmetric tensor given as 6 values (VTK order XX YY ZZ XY YZ XZ).
//
// Why not ComputeEigenSystem: a fiber step evaluates the field up to 7 times and only needs e1
// and the eigenvalues (for FA / cl), not a right-handed frame with sign conventions. Here:
//  - l1 by Halley's method on the characteristic cubic from an upper bound (no acos / cos:
//    the trigonometric solution cost a third of a stage), l2 and l3 from the remaining
//    quadratic. The isolated largest eigenvalue of a prolate tensor (the DTI case, l2 ~ l3) is
//    accurate to rounding; only the split of l2, l3 blurs there (FA uses invariants instead);
//  - e1 as the longest column of adj(l1 I - D), i.e. the largest cross product of two rows of
//    D - l1 I (its rows span e2, e3), picked by the largest diagonal cofactor; error about
//    eps / g^2 for the relative gap g = (l1 - l2) / max|l| (the cubic's l1 errs by ~eps / g,
//    the cross product divides by g once more): measured below 3e-12 rad for g >= 1e-2;
//  - cheap on the critical path (a fiber evaluation is one long dependency chain): no divide
//    for the scale (see Prepare), one divide per Halley step, max and sums as trees; and
//    ComputePrincipalDirections2 interleaves two tensors' chains (the tracker's two halves);
//  - below a relative gap of kFastPathGuardGap (oblate, planar or nearly isotropic tensors)
//    the tensor goes to ComputeEigenSystem (Iterative), so e1 and e1Defined are those of the
//    core's reference solver there (angle error ~eps / g).
// Accuracy against ComputeEigenSystem is tested in Testing/Cxx/TestTrackingEigen.cxx. No heap
// allocation, no virtual call; inline so that it fuses with the interpolation.
#pragma once

#include "DTIEigenSystem.h"
#include "DTIMeasures.h"
#include "DTITensor.h" // ReadTensor

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace dti
{
#if defined(__GNUC__)
#define DTI_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define DTI_ALWAYS_INLINE inline
#endif

/// Relative gap (l1 - l2) / max|l| below which the cubic formula is not trusted.
constexpr double kFastPathGuardGap = 1e-2;

struct PrincipalDirection
{
  Vector3 e1 = Vector3::UnitX(); ///< unit, sign arbitrary (deterministic)
  double l1 = 0.0, l2 = 0.0, l3 = 0.0; ///< descending, signed, in the tensor's units
  double fa = 0.0; ///< Table 1 FA of the eigenvalues clamped at 0 (as DTIMeasures.h), in [0, 1]
  double cl = 0.0; ///< Table 1 cl of the clamped eigenvalues, in [0, 1]
  bool finite = true;    ///< false: NaN or Inf entry (nothing else is meaningful)
  bool e1Defined = false; ///< false for zero, isotropic and l1 = l2 tensors
};

namespace detail
{
// FA and cl of sorted eigenvalues, clamped at 0: Table 1 as DTIMeasures.h defines it.
inline void ShapeOf(double l1, double l2, double l3, PrincipalDirection& out)
{
  const ShapeRatios r = RatiosOf(l1, l2, l3);
  out.fa = r.positive ? FractionalAnisotropyOf(r) : 0.0;
  out.cl = r.positive ? LinearAnisotropyOf(r) : 0.0;
}

inline void Fallback(const double t[6], PrincipalDirection& out)
{
  const Tensor d = ReadTensor(t, ComponentOrder::Vtk6); // t: XX YY ZZ XY YZ XZ
  const EigenSystem es = ComputeEigenSystem(d, EigenSolver::Iterative);
  out.finite = es.Valid();
  out.e1 = es.e1();
  out.l1 = es.values[0];
  out.l2 = es.values[1];
  out.l3 = es.values[2];
  out.e1Defined = es.Valid() && es.e1Defined;
  ShapeOf(out.l1, out.l2, out.l3, out);
}
} // namespace detail

namespace detail
{
// The fast path in three phases (Prepare, HalleyStep until it returns true, Finish), so that
// ComputePrincipalDirections2 can interleave two tensors' dependency chains statement by
// statement while doing exactly the arithmetic of ComputePrincipalDirection for each.
struct CubicState
{
  double xx, yy, zz, xy, yz, xz; ///< the tensor, scaled (see Prepare)
  double unscale;                ///< 1 / the scale
  double q, off, p2, i1, i2, spread;
  double l1; ///< the Halley iterate
};

/// False when out is already complete (NaN / Inf, zero, or a tensor for the reference solver).
DTI_ALWAYS_INLINE bool Prepare(const double t[6], CubicState& c, PrincipalDirection& out)
{
  // max|entry| as a tree (the chain of six maxima was on the critical path); NaN entries
  // make the sum NaN, Inf entries make m Inf (a NaN that std::max drops is caught by the sum).
  const double m = std::max(std::max(std::max(std::abs(t[0]), std::abs(t[1])),
                              std::max(std::abs(t[2]), std::abs(t[3]))),
    std::max(std::abs(t[4]), std::abs(t[5])));
  const double total = ((t[0] + t[1]) + (t[2] + t[3])) + (t[4] + t[5]);
  bool finite = m <= std::numeric_limits<double>::max() && total == total;
  if (!finite || m > 1e50)
  {
    // The sum of huge finite entries can overflow to Inf - Inf: decide entry by entry.
    finite = true;
    for (int i = 0; i < 6; ++i)
    {
      finite = finite && std::isfinite(t[i]);
    }
  }
  out.finite = finite;
  out.e1Defined = false;
  if (!finite)
  {
    out.l1 = out.l2 = out.l3 = out.fa = out.cl = 0.0;
    return false;
  }
  if (m == 0.0)
  {
    out.l1 = out.l2 = out.l3 = out.fa = out.cl = 0.0;
    out.e1 = Vector3::UnitX();
    return false;
  }
  // Scaling: every test below is homogeneous in the tensor's scale, and for max|entry| in
  // [1e-50, 1e50] no product below (degree <= 6) leaves the range of doubles, so such tensors
  // are used as they are: scaling them by a power of two would give the same bits (exact), and
  // the unscaled path keeps the scaling off the critical path. Outside that range: scale by a
  // power of two built from m's exponent bits (exact, no divide), or by 1 / m if m is subnormal.
  double s = 1.0, unscale = 1.0;
  if (!(m >= 1e-50 && m <= 1e50))
  {
    std::uint64_t bits;
    std::memcpy(&bits, &m, sizeof bits);
    const std::uint64_t exponent = (bits >> 52) & 0x7ff; // m > 0 and finite: sign bit 0
    if (exponent >= 1 && exponent <= 2045)
    {
      const std::uint64_t scaleBits = (2046 - exponent) << 52, unscaleBits = exponent << 52;
      std::memcpy(&s, &scaleBits, sizeof s);
      std::memcpy(&unscale, &unscaleBits, sizeof unscale);
    }
    else
    {
      s = 1.0 / m;
      unscale = m;
    }
  }
  c.unscale = unscale;
  const double xx = c.xx = t[0] * s, yy = c.yy = t[1] * s, zz = c.zz = t[2] * s;
  const double xy = c.xy = t[3] * s, yz = c.yz = t[4] * s, xz = c.xz = t[5] * s;
  const double m2 = (m * s) * (m * s); // max|entry|^2 of the (scaled) tensor
  const double q = c.q = (xx + yy + zz) * (1.0 / 3.0);
  const double b00 = xx - q, b11 = yy - q, b22 = zz - q;
  const double off = c.off = xy * xy + yz * yz + xz * xz;
  const double p2 = c.p2 = (b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * off) * (1.0 / 6.0);
  if (!(p2 > 1e-24 * m2))
  {
    Fallback(t, out); // isotropic to ~1e-12: let the reference solver decide
    return false;
  }
  // l1 is the largest root of f(l) = det(l I - D) = l^3 - I1 l^2 + I2 l - I3. Halley's method
  // from the upper bound q + 2 sqrt(p2) (the cubic's trigonometric solution with cos = 1): for
  // a prolate tensor (l2 = l3) the bound is l1 itself, otherwise the bound is off by
  // O((l2 - l3)^2) and one step (cubic convergence: one divide) usually reaches rounding level,
  // where Newton's method took two or three divides. Above l1 the step never overshoots (with
  // u_i = l - l_i > 0, S1 = sum 1/u_i, S2 = sum 1/u_i^2 the step is 2 S1 / (S1^2 + S2) < u_1);
  // should rounding put l below l1, the same formula steps back up. No acos / cos.
  c.i1 = xx + yy + zz;
  c.i2 = xx * yy + yy * zz + xx * zz - off;
  c.spread = std::sqrt(p2);
  c.l1 = q + 2.0 * c.spread;
  return true;
}

/// One Halley step on c.l1; true when converged (no more steps).
DTI_ALWAYS_INLINE bool HalleyStep(CubicState& c)
{
  // f, f', f'' from the shifted matrix l I - D: near l1 its entries are small, so f loses
  // far fewer digits than the expanded polynomial would.
  const double xy = c.xy, yz = c.yz, xz = c.xz;
  const double a = c.l1 - c.xx, b = c.l1 - c.yy, cc = c.l1 - c.zz;
  const double mbc = b * cc - yz * yz, mac = a * cc - xz * xz, mab = a * b - xy * xy;
  const double f = a * mbc - xy * (xy * cc + yz * xz) - xz * (xy * yz + b * xz);
  const double fp = mbc + mac + mab;
  const double fpp = 2.0 * (a + b + cc);
  const double den = 2.0 * fp * fp - f * fpp;
  if (!(f != 0.0 && fp > 0.0 && den > 0.0))
  {
    return true; // at the root to rounding
  }
  const double correction = 2.0 * f * fp / den;
  c.l1 -= correction;
  // Error left after a Halley step: <= 3 c^3 / g^2 (g = l1 - l2 >= f' / (l1 - l3), and
  // l1 - l3 <= sqrt(12 p2)), so 36 |c|^3 spread^2 / f'^2 <= 1e-16 spread stops at rounding.
  const double size = std::abs(correction);
  return size * size * size * c.spread <= 2.5e-18 * fp * fp;
}

/// At most this many Halley steps (a safeguard: one or two are the rule).
constexpr int kMaximumHalleySteps = 16;

DTI_ALWAYS_INLINE void Finish(const double t[6], const CubicState& c, PrincipalDirection& out)
{
  const double xx = c.xx, yy = c.yy, zz = c.zz, xy = c.xy, yz = c.yz, xz = c.xz, l1 = c.l1;
  // l2, l3: the roots of l^2 - s l + (I2 - l1 s), s = l2 + l3.
  const double sum = c.i1 - l1;
  const double root = std::sqrt(std::max(sum * sum - 4.0 * (c.i2 - l1 * sum), 0.0));
  const double l2 = 0.5 * (sum + root);
  const double l3 = 0.5 * (sum - root);
  const double scale = std::max(std::abs(l1), std::abs(l3));
  if (!(l1 - l2 > kFastPathGuardGap * scale))
  {
    Fallback(t, out);
    return;
  }
  // e1 is along every column of adj(l1 I - D) = (l1 - l2)(l1 - l3) e1 e1^T; column i is the
  // cross product of the two rows of D - l1 I other than i, and its length is largest for the
  // largest diagonal entry (the cofactors of Halley's f'). So: one column, no three cross
  // products to compare.
  const double a = l1 - xx, b = l1 - yy, cc = l1 - zz;
  const double a00 = b * cc - yz * yz, a11 = a * cc - xz * xz, a22 = a * b - xy * xy;
  const double a01 = xy * cc + yz * xz, a02 = xy * yz + b * xz, a12 = a * yz + xy * xz;
  Vector3 e(a00, a01, a02);
  if (a11 > a00 && a11 >= a22)
  {
    e = Vector3(a01, a11, a12);
  }
  else if (a22 > a00 && a22 > a11)
  {
    e = Vector3(a02, a12, a22);
  }
  const double n = e.squaredNorm();
  out.e1 = e * (1.0 / std::sqrt(n));
  out.e1Defined = true;
  out.l1 = l1 * c.unscale;
  out.l2 = l2 * c.unscale;
  out.l3 = l3 * c.unscale;
  if (l3 >= 0.0)
  {
    // FA from invariants: sum (l_i - q)^2 = 6 p2 and sum l_i^2 = |D|_F^2, exact where the
    // cubic blurs l2 and l3.
    const double frob = xx * xx + yy * yy + zz * zz + 2.0 * c.off;
    out.fa = std::min(1.0, std::sqrt(9.0 * c.p2 / frob));
    out.cl = std::min(1.0, std::max(0.0, (l1 - l2) / (3.0 * c.q)));
  }
  else
  {
    ShapeOf(l1, l2, l3, out);
  }
}
} // namespace detail

/// e1, eigenvalues, FA and cl of the symmetric tensor t = (XX, YY, ZZ, XY, YZ, XZ).
inline void ComputePrincipalDirection(const double t[6], PrincipalDirection& out)
{
  detail::CubicState c;
  if (!detail::Prepare(t, c, out))
  {
    return;
  }
  for (int it = 0; it < detail::kMaximumHalleySteps && !detail::HalleyStep(c); ++it)
  {
  }
  detail::Finish(t, c, out);
}

/// ComputePrincipalDirection of two tensors, a and b, with their dependency chains interleaved
/// (the tracker's two fiber halves): the results are those of two separate calls, to the bit.
inline void ComputePrincipalDirections2(
  const double ta[6], const double tb[6], PrincipalDirection& a, PrincipalDirection& b)
{
  detail::CubicState ca{}, cb{}; // {}: only the fast path sets them (-Wmaybe-uninitialized)
  const bool fastA = detail::Prepare(ta, ca, a);
  const bool fastB = detail::Prepare(tb, cb, b);
  bool doneA = !fastA, doneB = !fastB;
  for (int it = 0; it < detail::kMaximumHalleySteps && !(doneA && doneB); ++it)
  {
    if (!doneA)
      doneA = detail::HalleyStep(ca);
    if (!doneB)
      doneB = detail::HalleyStep(cb);
  }
  if (fastA)
    detail::Finish(ta, ca, a);
  if (fastB)
    detail::Finish(tb, cb, b);
}
} // namespace dti
