// DTIMeasures.h: the anisotropy measures of the paper's Table 1 and the normalized eigenvalues
// of its Eq. (1).
//
//   mu1 = (l1 + l2 + l3) / 3
//   mu2 = ((l1 - l2)^2 + (l2 - l3)^2 + (l1 - l3)^2) / 9
//   J4  = l1^2 + l2^2 + l3^2
//   cl = (l1 - l2) / (3 mu1)    cp = 2 (l2 - l3) / (3 mu1)    cs = l3 / mu1
//   FA = 3 / sqrt(2) * sqrt(mu2 / J4)        RA = sqrt(mu2) / (sqrt(2) mu1)
//   ln_i = l_i / (3 mu1)
//   MD = mu1 (mean diffusivity, in the tensor's own units)
//
// Defined results for every input (tested in Testing/Cxx/TestMeasures.cxx):
// - Negative eigenvalues are not physical diffusivities. The measures are computed from the
//   eigenvalues clamped at zero, max(l_i, 0), i.e. from the nearest positive semi-definite
//   tensor in the Frobenius norm; nonPositive reports a clamping beyond rounding. So FA, RA,
//   cl, cp, cs, ln_i all stay in [0, 1] and cl + cp + cs = ln_1 + ln_2 + ln_3 = 1 for every
//   input.
//   MD is the signed mean of the unclamped eigenvalues (it is the trace / 3 of the data).
// - Rounding is not negativity: an eigenvalue that is exactly 0 in exact arithmetic (planar or
//   linear phantoms, rank-deficient fits) comes out of the eigen-solver as +-1e-20 or so. An
//   eigenvalue counts as negative (nonPositive) only below -EigenvalueZeroTolerance(l), i.e.
//   more than kEigenvalueZeroUlps ulps of the largest |l_i| below 0. TestEigenSystem.cxx
//   measures 8 eps max|l_i| on its samples, but rank-deficient tensors with a small second
//   eigenvalue reach 164 eps (diag(2.1e-3, 3.1e-6, 0) of a 1024-row Fig. 4(a) phantom gives
//   l3 = -1.3e-17 = 27 eps; 800000 random diag(a, b, 0) with b / a down to 1e-17, rotated or
//   not: at most 164 eps), so the tolerance is 512 eps: still 1e-13 relative, far below any
//   negativity that noise makes (1e-2). IsNegativeEigenvalue() is the measures' rule
//   (TensorStatus); the tracker tests against its user tolerance (NegativeEigenvalueTolerance,
//   0.01 of the largest by default), floored at this same kEigenvalueZeroUlps.
// - Zero (or all eigenvalues <= 0): the isotropic limit, FA = RA = cl = cp = 0, cs = 1,
//   ln_i = 1/3.
// - Scale invariant: the eigenvalues are divided by the largest before any product, so the
//   dimensionless measures neither overflow nor underflow for entries from 1e-300 to 1e300.
//   mu1, mu2 and J4 are reported in the tensor's own units (squared for mu2 and J4); those two
//   can overflow to Inf (never to NaN) only beyond 1e154, far outside any diffusivity.
// - Non-finite eigenvalues give all measures 0 (ln_i = 1/3, cs = 1) and valid = false.
#pragma once

#include "DTITensor.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace dti
{
/// Eigenvalues within this many ulps (DBL_EPSILON units) of the largest |eigenvalue| around 0
/// are rounding, not a sign: they count as 0 (see the file comment).
constexpr double kEigenvalueZeroUlps = 512.0;

/// The magnitude below which an eigenvalue of a tensor with eigenvalues `l` counts as 0:
/// kEigenvalueZeroUlps * DBL_EPSILON * max|l_i| (0 for the zero tensor; never overflows).
inline double EigenvalueZeroTolerance(const Vector3& l)
{
  const double largest = std::max({ std::abs(l[0]), std::abs(l[1]), std::abs(l[2]) });
  return kEigenvalueZeroUlps * DBL_EPSILON * largest;
}

/// True when `lambda`, one of the eigenvalues `l` of a tensor, is negative beyond rounding
/// (lambda < -EigenvalueZeroTolerance(l)). False for NaN.
inline bool IsNegativeEigenvalue(double lambda, const Vector3& l)
{
  return lambda < -EigenvalueZeroTolerance(l);
}

/// Table 1 and Eq. (1) in ratios to the largest eigenvalue: the one home of these formulas
/// (ComputeMeasures, the tracker's fallback path in DTIPrincipalDirection.h and the spiral
/// curl's amplitudes use them). From sorted eigenvalues clamped at 0 (see the file comment):
/// n2 = max(l2, 0) / max(l1, 0), n3 likewise, inv = 1 / (1 + n2 + n3) = l1 / (3 mu1);
/// `positive` is false for a zero or negative semi-definite tensor (the isotropic limit), and
/// then the measures below must not be used.
struct ShapeRatios
{
  double n2 = 0.0;
  double n3 = 0.0;
  double inv = 1.0;
  bool positive = false;
};

inline ShapeRatios RatiosOf(double l1, double l2, double l3)
{
  ShapeRatios r;
  const double c1 = std::max(l1, 0.0);
  if (!(c1 > 0.0) || !std::isfinite(c1))
  {
    return r;
  }
  r.n2 = std::max(l2, 0.0) / c1;
  r.n3 = std::max(l3, 0.0) / c1;
  r.inv = 1.0 / (1.0 + r.n2 + r.n3);
  r.positive = true;
  return r;
}

inline double Clamp01(double x)
{
  return std::min(std::max(x, 0.0), 1.0);
}

/// S = (1 - n2)^2 + (n2 - n3)^2 + (1 - n3)^2 = 9 mu2 / l1^2.
inline double SpreadOf(const ShapeRatios& r)
{
  const double d12 = 1.0 - r.n2, d23 = r.n2 - r.n3, d13 = 1.0 - r.n3;
  return d12 * d12 + d23 * d23 + d13 * d13;
}

/// J = 1 + n2^2 + n3^2 = J4 / l1^2.
inline double SquaresOf(const ShapeRatios& r)
{
  return 1.0 + r.n2 * r.n2 + r.n3 * r.n3;
}

/// FA = 3 / sqrt(2) sqrt(mu2 / J4) = sqrt(S / (2 J)).
inline double FractionalAnisotropyOf(const ShapeRatios& r)
{
  return Clamp01(std::sqrt(SpreadOf(r) / (2.0 * SquaresOf(r))));
}

/// cl = (l1 - l2) / (3 mu1)
inline double LinearAnisotropyOf(const ShapeRatios& r)
{
  return Clamp01((1.0 - r.n2) * r.inv);
}

/// cp = 2 (l2 - l3) / (3 mu1)
inline double PlanarAnisotropyOf(const ShapeRatios& r)
{
  return Clamp01(2.0 * (r.n2 - r.n3) * r.inv);
}

/// cs = 3 l3 / (3 mu1)
inline double SphericalAnisotropyOf(const ShapeRatios& r)
{
  return Clamp01(3.0 * r.n3 * r.inv);
}

/// Eq. (1): ln_i = l_i / (l1 + l2 + l3).
inline Vector3 NormalizedEigenvaluesOf(const ShapeRatios& r)
{
  return Vector3(r.inv, Clamp01(r.n2 * r.inv), Clamp01(r.n3 * r.inv));
}

struct Measures
{
  double cl = 0.0;
  double cp = 0.0;
  double cs = 1.0;
  double fa = 0.0;
  double ra = 0.0;
  double md = 0.0;
  double mu1 = 0.0; ///< of the clamped eigenvalues
  double mu2 = 0.0; ///< of the clamped eigenvalues
  double j4 = 0.0;  ///< of the clamped eigenvalues
  Vector3 normalized = Vector3::Constant(1.0 / 3.0); ///< ln_1, ln_2, ln_3
  bool nonPositive = false; ///< some eigenvalue is negative beyond rounding (IsNegativeEigenvalue)
  bool valid = true;        ///< false for non-finite eigenvalues
};

/// Measures from sorted eigenvalues l1 >= l2 >= l3 (unsorted input is sorted first). No heap
/// allocation; a small fraction of an eigen-analysis (docs/eigen-solver-accuracy.md).
Measures ComputeMeasures(const Vector3& sortedEigenvalues);

/// Eigenvalues (l1 >= l2 >= l3) with the given cl, cp, cs (cl + cp + cs = 1) and trace:
/// l3 = cs trace / 3, l2 = l3 + cp trace / 2, l1 = l2 + cl trace. The inverse of Table 1, used by
/// the phantom and by tests.
Vector3 EigenvaluesFromShape(double cl, double cp, double cs, double trace);
} // namespace dti
