// DTIEigenSystem.h: eigen-analysis of a symmetric 3x3 tensor.
//
// Contract (tested in Testing/Cxx/TestEigenSystem.cxx):
// - values: lambda1 >= lambda2 >= lambda3 (signed; negative eigenvalues are kept here, the
//   measures in DTIMeasures.h decide how to treat them);
// - vectors: columns e1, e2, e3, orthonormal and right-handed (det = +1). Signs are
//   deterministic: the component of e1 (and of e2) with the largest magnitude is positive
//   (the first such component on ties), and e3 = e1 x e2;
// - a non-finite input (NaN or Inf in any entry) gives status NonFinite, values 0 and the
//   identity frame; nothing non-finite is ever returned;
// - the zero tensor gives status Zero, values 0 and the identity frame;
// - e1Defined / e3Defined say whether e1 (resp. e3) is determined by the tensor: false when the
//   relative gap (lambda1 - lambda2) / max|lambda| (resp. lambda2 - lambda3) is at or below
//   kDegenerateGap. The frame returned is still orthonormal and right-handed; in a degenerate
//   eigenspace its vectors are some valid basis of it (residual |D e - lambda e| stays at
//   rounding level), not a particular one.
// - The analysis is scale invariant: D is divided by its largest |entry| before solving, so
//   entries from 1e-300 to 1e300 give the same directions and relative accuracy.
#pragma once

#include "DTITensor.h"

namespace dti
{
enum class EigenSolver
{
  Iterative,  ///< Eigen::SelfAdjointEigenSolver::compute (tridiagonal QR)
  ClosedForm  ///< Eigen::SelfAdjointEigenSolver::computeDirect (trigonometric cubic roots)
};

enum class EigenStatus
{
  Ok,
  Zero,
  NonFinite
};

/// Relative eigenvalue gap at or below which an eigenvector is reported as undefined.
constexpr double kDegenerateGap = 1e-10;

struct EigenSystem
{
  Vector3 values = Vector3::Zero();           ///< lambda1 >= lambda2 >= lambda3
  Eigen::Matrix3d vectors = Eigen::Matrix3d::Identity(); ///< columns e1, e2, e3
  EigenStatus status = EigenStatus::Zero;
  bool e1Defined = false;
  bool e3Defined = false;

  Vector3 e1() const { return vectors.col(0); }
  Vector3 e2() const { return vectors.col(1); }
  Vector3 e3() const { return vectors.col(2); }
  bool Valid() const { return status != EigenStatus::NonFinite; }
};

/// The solver the plugin uses by default; chosen from the measurements in
/// docs/eigen-solver-accuracy.md.
EigenSolver DefaultEigenSolver();

/// Eigen-analysis of the symmetric tensor `d` (only its upper triangle is read).
EigenSystem ComputeEigenSystem(const Tensor& d, EigenSolver solver = DefaultEigenSolver());

/// Flips the signs of `frame` columns e1 and e2 (and keeps e3 = e1 x e2) so that e1 and e2 point
/// into the same half-spaces as `previous`'s e1 and e2. Used along fibers so that
/// e_i(P) . e_i(R) >= 0 between neighbouring vertices.
void AlignFrame(Eigen::Matrix3d& frame, const Eigen::Matrix3d& previous);
} // namespace dti
