// DTIPrincipalDirection.h: the fast path of the tracker's inner loop, e1 and the eigenvalues of
// one symmetric tensor given as 6 values (VTK order XX YY ZZ XY YZ XZ).
//
// Why not ComputeEigenSystem: a fiber step evaluates the field up to 7 times and only needs e1
// and the eigenvalues (for FA / cl), not a right-handed frame with sign conventions. Here:
//  - l1 by Newton's method on the characteristic cubic from an upper bound (no acos / cos:
//    the trigonometric solution cost a third of a stage), l2 and l3 from the remaining
//    quadratic. The isolated largest eigenvalue of a prolate tensor (the DTI case, l2 ~ l3) is
//    accurate to rounding; only the split of l2, l3 blurs there (FA uses invariants instead);
//  - e1 as the largest cross product of two rows of D - l1 I (its rows span e2, e3); error
//    about eps / g^2 for the relative gap g = (l1 - l2) / max|l| (the cubic's l1 errs by
//    ~eps / g, the cross product divides by g once more): measured below 3e-12 rad for
//    g >= 1e-2;
//  - below a relative gap of kFastPathGuardGap (oblate, planar or nearly isotropic tensors)
//    the tensor goes to ComputeEigenSystem (Iterative), so e1 and e1Defined are those of the
//    core's reference solver there (angle error ~eps / g).
// Accuracy against ComputeEigenSystem is tested in Testing/Cxx/TestTrackingEigen.cxx. No heap
// allocation, no virtual call; inline so that it fuses with the interpolation.
#pragma once

#include "DTIEigenSystem.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace dti
{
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
// FA and cl of sorted eigenvalues, clamped at 0, with the formulas of DTIMeasures.cxx.
inline void ShapeOf(double l1, double l2, double l3, PrincipalDirection& out)
{
  const double c1 = std::max(l1, 0.0);
  if (!(c1 > 0.0))
  {
    out.fa = 0.0;
    out.cl = 0.0;
    return;
  }
  const double n2 = std::max(l2, 0.0) / c1;
  const double n3 = std::max(l3, 0.0) / c1;
  const double d12 = 1.0 - n2, d23 = n2 - n3, d13 = 1.0 - n3;
  const double sq = d12 * d12 + d23 * d23 + d13 * d13;
  const double j = 1.0 + n2 * n2 + n3 * n3;
  out.fa = std::min(1.0, std::sqrt(sq / (2.0 * j)));
  out.cl = std::min(1.0, std::max(0.0, d12 / (1.0 + n2 + n3)));
}

inline void Fallback(const double t[6], PrincipalDirection& out)
{
  Tensor d;
  d << t[0], t[3], t[5], t[3], t[1], t[4], t[5], t[4], t[2];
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

/// e1, eigenvalues, FA and cl of the symmetric tensor t = (XX, YY, ZZ, XY, YZ, XZ).
inline void ComputePrincipalDirection(const double t[6], PrincipalDirection& out)
{
  double m = 0.0;
  bool finite = true;
  for (int i = 0; i < 6; ++i)
  {
    finite = finite && std::isfinite(t[i]);
    m = std::max(m, std::abs(t[i]));
  }
  out.finite = finite;
  out.e1Defined = false;
  if (!finite)
  {
    out.l1 = out.l2 = out.l3 = out.fa = out.cl = 0.0;
    return;
  }
  if (m == 0.0)
  {
    out.l1 = out.l2 = out.l3 = out.fa = out.cl = 0.0;
    out.e1 = Vector3::UnitX();
    return;
  }
  // Scale to max|entry| = 1: the cubic's products neither overflow nor underflow.
  const double s = 1.0 / m;
  const double xx = t[0] * s, yy = t[1] * s, zz = t[2] * s;
  const double xy = t[3] * s, yz = t[4] * s, xz = t[5] * s;
  const double q = (xx + yy + zz) * (1.0 / 3.0);
  const double b00 = xx - q, b11 = yy - q, b22 = zz - q;
  const double off = xy * xy + yz * yz + xz * xz;
  const double p2 = (b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * off) * (1.0 / 6.0);
  if (!(p2 > 1e-24))
  {
    detail::Fallback(t, out); // isotropic to ~1e-12: let the reference solver decide
    return;
  }
  // l1 is the largest root of f(l) = det(l I - D) = l^3 - I1 l^2 + I2 l - I3. Newton's method
  // from the upper bound q + 2 sqrt(p2) (the cubic's trigonometric solution with cos = 1)
  // decreases monotonically to l1 (f is increasing and convex above l1); for a prolate tensor
  // (l2 = l3) the bound is l1 itself, otherwise one to three steps reach rounding level. No
  // acos / cos in the hot path.
  const double i1 = xx + yy + zz;
  const double i2 = xx * yy + yy * zz + xx * zz - off;
  const double spread = std::sqrt(p2);
  double l1 = q + 2.0 * spread;
  // Stop once a correction is below 1e-9 spread: Newton converges quadratically, so the error
  // left is ~ correction^2 / (l1 - l2) <= 1e-16 spread at the guard gap. Waiting for f <= 0
  // instead ran all 16 iterations on ~40% of interpolated tensors (rounding keeps f > 0 by a
  // few ulps), which was half of the tracker's time.
  const double converged = 1e-9 * spread;
  for (int it = 0; it < 16; ++it)
  {
    // f and f' from the shifted matrix l I - D: near l1 its entries are small, so f loses
    // far fewer digits than the expanded polynomial would.
    const double a = l1 - xx, b = l1 - yy, c = l1 - zz;
    const double mbc = b * c - yz * yz, mac = a * c - xz * xz, mab = a * b - xy * xy;
    const double f = a * mbc - xy * (xy * c + yz * xz) - xz * (xy * yz + b * xz);
    const double fp = mbc + mac + mab;
    if (!(f > 0.0 && fp > 0.0))
    {
      break; // at the root to rounding
    }
    const double correction = f / fp;
    l1 -= correction;
    if (correction <= converged)
    {
      break;
    }
  }
  // l2, l3: the roots of l^2 - s l + (I2 - l1 s), s = l2 + l3.
  const double sum = i1 - l1;
  const double root = std::sqrt(std::max(sum * sum - 4.0 * (i2 - l1 * sum), 0.0));
  const double l2 = 0.5 * (sum + root);
  const double l3 = 0.5 * (sum - root);
  const double scale = std::max(std::abs(l1), std::abs(l3));
  if (!(l1 - l2 > kFastPathGuardGap * scale))
  {
    detail::Fallback(t, out);
    return;
  }
  // Rows of D - l1 I span {e2, e3}; the largest cross product of two of them is along e1.
  const Vector3 r0(xx - l1, xy, xz), r1(xy, yy - l1, yz), r2(xz, yz, zz - l1);
  const Vector3 c0 = r0.cross(r1), c1 = r0.cross(r2), c2 = r1.cross(r2);
  const double n0 = c0.squaredNorm(), n1 = c1.squaredNorm(), n2 = c2.squaredNorm();
  Vector3 e = c0;
  double n = n0;
  if (n1 > n)
  {
    e = c1;
    n = n1;
  }
  if (n2 > n)
  {
    e = c2;
    n = n2;
  }
  out.e1 = e * (1.0 / std::sqrt(n));
  out.e1Defined = true;
  out.l1 = l1 * m;
  out.l2 = l2 * m;
  out.l3 = l3 * m;
  if (l3 >= 0.0)
  {
    // FA from invariants: sum (l_i - q)^2 = 6 p2 and sum l_i^2 = |D|_F^2, exact where the
    // cubic blurs l2 and l3.
    const double frob = xx * xx + yy * yy + zz * zz + 2.0 * off;
    out.fa = std::min(1.0, std::sqrt(9.0 * p2 / frob));
    out.cl = std::min(1.0, std::max(0.0, (l1 - l2) / (3.0 * q)));
  }
  else
  {
    detail::ShapeOf(l1, l2, l3, out);
  }
}
} // namespace dti
