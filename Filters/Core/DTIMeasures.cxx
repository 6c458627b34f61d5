// DTIMeasures.cxx: Table 1 measures and Eq. (1) normalized eigenvalues (see DTIMeasures.h).
//
// Everything dimensionless is computed from n_i = max(l_i, 0) / max(l_1, 0), so n_1 = 1 and
// n_2, n_3 in [0, 1]: no product can overflow or underflow whatever the tensor's units, and
// with s = n_1 + n_2 + n_3 (= 3 mu1 / l1, in [1, 3]):
//   cl = (n1 - n2) / s,  cp = 2 (n2 - n3) / s,  cs = 3 n3 / s,  ln_i = n_i / s,
//   FA = sqrt(S / (2 J)),  RA = sqrt(S / 2) / s,
// where S = (n1 - n2)^2 + (n2 - n3)^2 + (n1 - n3)^2 = 9 mu2 / l1^2 and J = J4 / l1^2.
#include "DTIMeasures.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <utility>

namespace dti
{
Measures ComputeMeasures(const Vector3& sortedEigenvalues)
{
  Measures r; // defaults: the isotropic limit (cs = 1, ln_i = 1/3), valid
  double l1 = sortedEigenvalues[0];
  double l2 = sortedEigenvalues[1];
  double l3 = sortedEigenvalues[2];
  if (!std::isfinite(l1) || !std::isfinite(l2) || !std::isfinite(l3))
  {
    r.valid = false;
    return r;
  }
  // Defensive: the contract asks for sorted input, but unsorted input must not give cl < 0.
  if (l1 < l2)
  {
    std::swap(l1, l2);
  }
  if (l2 < l3)
  {
    std::swap(l2, l3);
  }
  if (l1 < l2)
  {
    std::swap(l1, l2);
  }

  r.md = (l1 + l2 + l3) / 3.0;
  if (!std::isfinite(r.md))
  {
    // Eigenvalues near DBL_MAX: the mean of finite values is finite, round-off aside.
    r.md = std::min(std::max(l1 / 3.0 + l2 / 3.0 + l3 / 3.0, -DBL_MAX), DBL_MAX);
  }
  // Negative beyond rounding only: l3 = -1e-20 next to l1 = 1e-3 is a zero (DTIMeasures.h).
  r.nonPositive = IsNegativeEigenvalue(l3, Vector3(l1, l2, l3));

  const ShapeRatios shape = RatiosOf(l1, l2, l3);
  if (!shape.positive)
  {
    return r; // zero or negative semi-definite: the isotropic limit
  }
  const double c1 = l1; // > 0 here
  const double s = 1.0 + shape.n2 + shape.n3;
  r.cl = LinearAnisotropyOf(shape);
  r.cp = PlanarAnisotropyOf(shape);
  r.cs = SphericalAnisotropyOf(shape);
  r.fa = FractionalAnisotropyOf(shape);
  const double rootSq = std::sqrt(SpreadOf(shape));
  r.ra = Clamp01(rootSq * (std::sqrt(0.5) * shape.inv));
  r.normalized = NormalizedEigenvaluesOf(shape);

  r.mu1 = c1 * (s / 3.0);
  // mu2 and j4 may overflow to Inf (never NaN: no Inf * 0) for eigenvalues beyond ~1e154.
  const double rootMu2 = c1 * rootSq / 3.0;
  r.mu2 = rootMu2 * rootMu2;
  r.j4 = (c1 * c1) * SquaresOf(shape);
  return r;
}

Vector3 EigenvaluesFromShape(double cl, double cp, double cs, double trace)
{
  const double l3 = cs * trace / 3.0;
  const double l2 = l3 + cp * trace / 2.0;
  const double l1 = l2 + cl * trace;
  return Vector3(l1, l2, l3);
}
} // namespace dti
