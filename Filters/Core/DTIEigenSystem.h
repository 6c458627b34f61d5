// DTIEigenSystem.h: eigen-analysis of a symmetric 3x3 tensor.
//
// Contract (tested in Testing/Cxx/TestEigenSystem.cxx; accuracy measured in
// docs/eigen-solver-accuracy.md):
// - values: lambda1 >= lambda2 >= lambda3 (signed; negative eigenvalues are kept here, the
//   measures in DTIMeasures.h decide how to treat them);
// - vectors: columns e1, e2, e3, orthonormal and right-handed (det = +1), to rounding. Signs are
//   deterministic: the component of e1 (and of e2) with the largest magnitude is positive
//   (the first such component on exact ties), and e3 = e1 x e2;
// - only the upper triangle of D is used for the analysis, but a non-finite input (NaN or Inf in
//   any of the nine entries) gives status NonFinite, values 0 and the identity frame; nothing
//   non-finite is ever returned (eigenvalues of tensors with entries beyond DBL_MAX / 3 saturate
//   at +-DBL_MAX instead of overflowing);
// - the zero tensor gives status Zero, values 0 and the identity frame;
// - e1Defined / e3Defined say whether e1 (resp. e3) is determined by the tensor: false when the
//   relative gap (lambda1 - lambda2) / max|lambda| (resp. lambda2 - lambda3) of the computed
//   eigenvalues is at or below kDegenerateGap. The frame returned is still orthonormal and
//   right-handed; in a degenerate eigenspace its vectors are some valid basis of it (residual
//   |D e - lambda e| stays at rounding level), not a particular one. An eigenvector whose
//   relative gap g is above kDegenerateGap has an angle error of about eps / g (up to ~4 eps / g
//   measured): a few 1e-6 rad at the threshold itself (ClosedForm: the same below
//   kClosedFormGuardGap, where it hands over, and at most ~4e-11 rad above it);
// - the analysis is scale invariant: D is multiplied by 2^-k, the power of two that brings its
//   largest |entry| into [0.5, 1), before solving. That scaling is exact, so D and 2^j D give
//   bit-identical frames, and entries from 1e-300 to 1e300 give the same directions and
//   relative accuracy (subnormal entries below ~1e-308 carry fewer significant digits);
// - no heap allocation; safe to call concurrently.
#pragma once

#include "DTITensor.h"

namespace dti
{
enum class EigenSolver
{
  /// Eigen::SelfAdjointEigenSolver::compute (Householder tridiagonalization + implicit QR):
  /// backward stable, angle errors ~eps / gap.
  Iterative,
  /// Eigen::SelfAdjointEigenSolver::computeDirect (trigonometric roots of the characteristic
  /// cubic, eigenvectors from cross products), about twice as fast on DTI-like tensors
  /// (docs/eigen-solver-accuracy.md has the measured table). Its errors
  /// grow as ~0.2 eps / g (values) and ~4e-17 / g^2 rad (vectors) as a relative gap g closes:
  /// the plain formula returns meaningless pair vectors below g ~ 1e-7 while the computed gap
  /// still reads ~1e-8 (so the degeneracy flags would be wrong). Therefore tensors whose
  /// smallest computed relative gap is below kClosedFormGuardGap (and that are not exactly
  /// isotropic) are handed to the Iterative solver; with that guard the closed form's angle
  /// errors stay below ~4e-11 rad and the contract above holds for both solvers.
  ClosedForm
};

enum class EigenStatus
{
  Ok,
  Zero,
  NonFinite
};

/// Relative eigenvalue gap at or below which an eigenvector is reported as undefined.
constexpr double kDegenerateGap = 1e-10;

/// EigenSolver::ClosedForm hands a tensor to the Iterative solver when its smallest relative
/// eigenvalue gap is below this (see EigenSolver::ClosedForm): the closed form's vector error,
/// ~4e-17 / g^2 rad, is then at most ~4e-11 rad.
constexpr double kClosedFormGuardGap = 1e-3;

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
