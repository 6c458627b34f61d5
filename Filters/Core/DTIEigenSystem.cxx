// DTIEigenSystem.cxx: eigen-analysis of a symmetric 3x3 tensor (see DTIEigenSystem.h).
//
// Per call: no heap allocation (fixed-size Eigen types only), one Eigen solve (two when the
// closed form's guard hands over), ~30 ns of post-processing. Pipeline:
//  1. non-finite check on all nine entries -> NonFinite; zero upper triangle -> Zero;
//  2. the upper triangle is mirrored into a symmetric matrix and multiplied by 2^-e, where 2^e is
//     the power of two just above max|entry| (so the scaled max is in [0.5, 1)); scaling by a
//     power of two is exact, so D and 2^k D give bit-identical frames;
//  3. Eigen solve (Iterative: tridiagonal QR; ClosedForm: trigonometric roots + cross products,
//     redone by the Iterative solver when a relative gap is below kClosedFormGuardGap);
//  4. descending order; for the closed form, e2 made orthogonal to the better-separated end of
//     the spectrum (e1 when l1 - l2 >= l2 - l3, else e3) and the other end rebuilt by a cross
//     product; then the sign convention and e3 = e1 x e2;
//  5. degeneracy flags from the scaled eigenvalues, eigenvalues scaled back by 2^e (saturating
//     at +-DBL_MAX instead of overflowing to Inf for entries near DBL_MAX).
#include "DTIEigenSystem.h"
#include "DTIFloatBits.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>

namespace dti
{
namespace
{
using Matrix3 = Eigen::Matrix3d;
using bits::ApplySignConvention;
using bits::ExponentOf;
using bits::FiniteBits;
using bits::ScaleByPowerOfTwo;

// Unit vector orthogonal to the unit vector a, from b (meant to be nearly orthogonal to a and
// of unit length). Falls back to the coordinate axis least aligned with a when b is
// (pathologically) nearly parallel to a.
inline Vector3 OrthogonalUnit(const Vector3& a, const Vector3& b)
{
  Vector3 r = b - a.dot(b) * a;
  double n2 = r.squaredNorm();
  if (!(n2 > 0.25))
  {
    int k = 0;
    if (std::abs(a[1]) < std::abs(a[k]))
    {
      k = 1;
    }
    if (std::abs(a[2]) < std::abs(a[k]))
    {
      k = 2;
    }
    r = -a[k] * a;
    r[k] += 1.0;
    n2 = r.squaredNorm();
  }
  return r * (1.0 / std::sqrt(n2));
}

// Runs one Eigen solver on the scaled symmetric matrix; ascending values as Eigen returns them.
// Returns false if the solver failed or produced a non-finite number (not observed).
inline bool Solve(const Matrix3& a, EigenSolver solver, Vector3& values, Matrix3& vectors)
{
  Eigen::SelfAdjointEigenSolver<Matrix3> es;
  if (solver == EigenSolver::ClosedForm)
  {
    es.computeDirect(a, Eigen::ComputeEigenvectors);
  }
  else
  {
    es.compute(a, Eigen::ComputeEigenvectors);
  }
  values = es.eigenvalues();
  vectors = es.eigenvectors();
  // Entries are O(1) after scaling, so the sum is finite exactly when every entry is.
  return es.info() == Eigen::Success && FiniteBits(values.sum() + vectors.sum());
}
} // namespace

EigenSolver DefaultEigenSolver()
{
  // Chosen from the measurements in docs/eigen-solver-accuracy.md: the guarded closed form is
  // ~1.9x faster on DTI-like tensors, and its worst angle error (~4e-11 rad) is far below any
  // DTI noise; near degeneracy it is the Iterative solver.
  return EigenSolver::ClosedForm;
}

EigenSystem ComputeEigenSystem(const Tensor& d, EigenSolver solver)
{
  EigenSystem out; // zeros, identity frame, status Zero, flags false
  std::uint64_t nonFinite = 0; // IsFinite(d), inlined: all nine entries are checked
  for (int i = 0; i < 9; ++i)
  {
    nonFinite |= static_cast<std::uint64_t>(!FiniteBits(d.data()[i]));
  }
  if (nonFinite)
  {
    out.status = EigenStatus::NonFinite;
    return out;
  }

  // Largest |entry| of the upper triangle (the only part that is used).
  const double m = bits::MaxAbsUpperTriangle(d);
  if (m == 0.0)
  {
    out.status = EigenStatus::Zero;
    return out;
  }

  const int e = ExponentOf(m);
  const Matrix3 a = bits::ScaledSymmetric(d, e);

  Vector3 ascending;
  Matrix3 q;
  EigenSolver used = solver;
  bool solved = Solve(a, used, ascending, q);
  if (solved && used == EigenSolver::ClosedForm)
  {
    // The cubic formula loses accuracy as eps / gap (values) and eps / gap^2 (vectors) when
    // two eigenvalues approach each other: below kClosedFormGuardGap, redo it iteratively.
    const double gap = std::min(ascending[2] - ascending[1], ascending[1] - ascending[0]);
    const double scale = std::max(std::abs(ascending[0]), std::abs(ascending[2]));
    // Three exactly equal values come from a zero deviatoric part: exact, identity frame.
    if (gap < kClosedFormGuardGap * scale && ascending[2] != ascending[0])
    {
      used = EigenSolver::Iterative;
      solved = Solve(a, used, ascending, q);
    }
  }
  if (!solved)
  {
    // Not observed for finite input; try the other solver before giving up.
    used = used == EigenSolver::ClosedForm ? EigenSolver::Iterative : EigenSolver::ClosedForm;
    if (!Solve(a, used, ascending, q))
    {
      out.status = EigenStatus::NonFinite;
      return out;
    }
  }

  // Descending order (Eigen returns ascending; enforce it against rounding anyway).
  double l[3] = { ascending[2], ascending[1], ascending[0] };
  Vector3 v[3] = { q.col(2), q.col(1), q.col(0) };
  auto order = [&](int i, int j) {
    if (l[i] < l[j])
    {
      std::swap(l[i], l[j]);
      std::swap(v[i], v[j]);
    }
  };
  order(0, 1);
  order(1, 2);
  order(0, 1);

  // Orthonormal, right-handed frame. The QR iteration returns vectors orthonormal to rounding;
  // the closed form does not (its third vector is a cross product of two that need not be
  // orthogonal), so there e2 is re-orthogonalized against the better-determined end of the
  // spectrum: e1 when l1 - l2 >= l2 - l3, else e3 (Eigen returns unit vectors, so the anchor is
  // kept as it is). Selections by exact 0/1 blends: the choice is data dependent and branches
  // would mispredict.
  Vector3 e1 = v[0];
  Vector3 e2 = v[1];
  if (used == EigenSolver::ClosedForm)
  {
    const double t = (l[0] - l[1]) >= (l[1] - l[2]) ? 1.0 : 0.0;
    const Vector3 anchor = t * v[0] + (1.0 - t) * v[2];
    // Eigen 3.4 computes the middle vector as a normalized cross product of the other two, so
    // it is already orthogonal to the anchor; re-orthogonalize only if it is not.
    if (!(std::abs(anchor.dot(e2)) <= 4.0 * DBL_EPSILON))
    {
      e2 = OrthogonalUnit(anchor, e2);
    }
    e1 = t * anchor + (1.0 - t) * e2.cross(anchor); // e1 = e2 x e3 when anchored on e3
  }
  ApplySignConvention(e1);
  ApplySignConvention(e2);
  out.vectors.col(0) = e1;
  out.vectors.col(1) = e2;
  out.vectors.col(2) = e1.cross(e2);

  // Degeneracy flags on the scaled values (no under/overflow possible there).
  const double maxAbs = std::max(std::abs(l[0]), std::abs(l[2]));
  out.e1Defined = (l[0] - l[1]) > kDegenerateGap * maxAbs;
  out.e3Defined = (l[1] - l[2]) > kDegenerateGap * maxAbs;

  for (int i = 0; i < 3; ++i)
  {
    const double s = ScaleByPowerOfTwo(l[i], e);
    out.values[i] = std::min(std::max(s, -DBL_MAX), DBL_MAX);
  }
  out.status = EigenStatus::Ok;
  return out;
}

void AlignFrame(Eigen::Matrix3d& frame, const Eigen::Matrix3d& previous)
{
  Vector3 e1 = frame.col(0);
  Vector3 e2 = frame.col(1);
  if (e1.dot(previous.col(0)) < 0.0)
  {
    e1 = -e1;
  }
  if (e2.dot(previous.col(1)) < 0.0)
  {
    e2 = -e2;
  }
  frame.col(0) = e1;
  frame.col(1) = e2;
  frame.col(2) = e1.cross(e2);
}
} // namespace dti
