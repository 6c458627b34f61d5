// DTITensorFitData.h: private to DTITensorFit*.cxx, the precomputed scheme and the scratch.
//
// Parameters p = (Dxx, Dyy, Dzz, Dxy, Dxz, Dyz) * bScale, then ln S0. The six tensor columns of
// the design matrix are divided by bScale (the largest kept b) so that every column is O(1):
// the normal equations of the weighted fits are then well scaled (b = 3000 next to a column of
// ones would square to a 1e7 spread of pivots for nothing).
#pragma once

#include "DTITensorFit.h"

#include <Eigen/Core>
#include <Eigen/LU> // determinant

#include <cmath>
#include <vector>

namespace dti
{
namespace fit
{
using Vector7 = Eigen::Matrix<double, 7, 1>;
using Matrix7 = Eigen::Matrix<double, 7, 7>;

/// The scheme as Prepare leaves it (Fitter::Data is this; the helpers below take it by name).
struct SchemeData
{
  Options options;
  std::vector<int> kept;      ///< indices of the volumes fitted (b0 and b <= maximumB)
  std::vector<double> rows;   ///< kept.size() x 8: the scaled design row, padded with 0
  std::vector<double> pinv;   ///< kept.size() x 8: column i of the pseudo-inverse, padded
  std::vector<double> outer;  ///< kept.size() x 28: row_i row_i^T, lower triangle by columns
  double bScale = 1.0;        ///< largest kept b (after |g|^2 scaling), s/mm^2
  int volumeCount = 0;        ///< volumes of the scheme (signals per voxel)
  int b0Count = 0;
  int weightedCount = 0;
  int leftOut = 0;            ///< volumes above maximumB
  bool scaledByNorm = false;  ///< some |g| differed from 1 by more than 1e-6
  std::vector<double> shells; ///< distinct kept b-values (rounded to 1 s/mm^2), ascending
};

struct Fitter::Data : SchemeData
{
};

/// Per-thread scratch, sized for one scheme on first use (no allocation afterwards).
struct Fitter::Workspace
{
  std::vector<double> y;       ///< log signal (or signal for NLLS), per kept volume
  std::vector<double> s;       ///< the signal, per kept volume
  std::vector<double> w;       ///< weight per kept volume, 0 = not used
  std::vector<double> f;       ///< model signal (or its log), per kept volume
  std::vector<double> ok;      ///< 1 where the signal is usable (> 0, finite), else 0
                               ///< (RESTORE: its robust weights, then 0 for outliers)
  std::vector<double> usable;  ///< RESTORE: ok as it was before the robust weights
  std::vector<double> t;       ///< scratch, per kept volume
  std::vector<double> lanes;   ///< the batched fit's scratch (DTITensorFitLanes.h), 5 n kLanes
  void Size(std::size_t n)
  {
    if (y.size() != n)
    {
      for (std::vector<double>* v : { &y, &s, &w, &f, &ok, &t, &usable })
        v->assign(n, 0.0);
    }
  }
};

/// True when every principal minor of the symmetric d is >= 0 (no negative eigenvalue).
inline bool PositiveSemiDefinite(const Tensor& d)
{
  const double m01 = d(0, 0) * d(1, 1) - d(0, 1) * d(0, 1);
  const double m02 = d(0, 0) * d(2, 2) - d(0, 2) * d(0, 2);
  const double m12 = d(1, 1) * d(2, 2) - d(1, 2) * d(1, 2);
  return d(0, 0) >= 0 && d(1, 1) >= 0 && d(2, 2) >= 0 && m01 >= 0 && m02 >= 0 && m12 >= 0 &&
    d.determinant() >= 0;
}

/// The tensor (mm^2/s) of the parameters p (scaled by bScale).
inline Tensor TensorOf(const double* p, double bScale)
{
  const double k = 1.0 / bScale;
  Tensor d;
  d << p[0] * k, p[3] * k, p[4] * k, p[3] * k, p[1] * k, p[5] * k, p[4] * k, p[5] * k, p[2] * k;
  return d;
}

/// Relative Cholesky pivot below which one voxel's usable volumes do not determine the fit.
constexpr double kPivotTolerance = 1e-13;

/// Levenberg-Marquardt on the signal from the start `p` (DTITensorFitNlls.cxx). Uses the
/// volumes with w > 0 (finite signals). False when no step could be evaluated (p unchanged).
bool RefineNonLinear(const SchemeData& data, Fitter::Workspace& ws, int maxIterations,
  Vector7& p);

/// RESTORE (DTITensorFitRestore.cxx) from the NLLS fit `p` (ws.f its model signals):
/// false when too few volumes are left after the outliers (the voxel fails). `usable`: the
/// volumes fitted in the end.
bool RefineRobust(const SchemeData& data, Fitter::Workspace& ws, Vector7& p, int& usable);

/// exp(row . p) for every kept volume into ws.f; false when one overflows or is not finite.
bool ModelSignals(const SchemeData& data, const Vector7& p, Fitter::Workspace& ws);

/// Solves sum_i c_i row_i row_i^T p = sum_i r_i row_i (c = coefficients, r = right-hand
/// weights, n values each) by Cholesky; false when the kept rows with c > 0 leave the system
/// singular (relative pivot below 1e-13) or the result is not finite. No allocation.
bool SolveNormal(const SchemeData& data, const double* c, const double* r, Vector7& p);

/// Solves a x = b for the symmetric a (lower triangle read) by Cholesky, written out for 7x7
/// (Eigen's general unblocked LLT was a fifth of WLS's time); false when a pivot is at or below
/// `tolerance` times the largest diagonal entry (singular, or not positive definite).
inline bool SolveCholesky(const Matrix7& a, const Vector7& b, double tolerance, Vector7& x)
{
  const double largest = a.diagonal().maxCoeff();
  if (!(largest > 0))
    return false;
  double l[7][7];
  double inverse[7];
  for (int j = 0; j < 7; ++j)
  {
    double d = a(j, j);
    for (int k = 0; k < j; ++k)
      d -= l[j][k] * l[j][k];
    if (!(d > tolerance * largest))
      return false;
    l[j][j] = std::sqrt(d);
    inverse[j] = 1 / l[j][j];
    for (int i = j + 1; i < 7; ++i)
    {
      double v = a(i, j);
      for (int k = 0; k < j; ++k)
        v -= l[i][k] * l[j][k];
      l[i][j] = v * inverse[j];
    }
  }
  double y[7];
  for (int i = 0; i < 7; ++i)
  {
    double v = b[i];
    for (int k = 0; k < i; ++k)
      v -= l[i][k] * y[k];
    y[i] = v * inverse[i];
  }
  for (int i = 6; i >= 0; --i)
  {
    double v = y[i];
    for (int k = i + 1; k < 7; ++k)
      v -= l[k][i] * x[k];
    x[i] = v * inverse[i];
  }
  return x.allFinite();
}

/// Views of the precomputed columns (volume i = column i).
inline Eigen::Map<const Eigen::Matrix<double, 8, Eigen::Dynamic>> Rows(const SchemeData& d)
{
  return { d.rows.data(), 8, static_cast<Eigen::Index>(d.kept.size()) };
}
inline Eigen::Map<Eigen::VectorXd> Values(std::vector<double>& v)
{
  return { v.data(), static_cast<Eigen::Index>(v.size()) };
}
} // namespace fit
} // namespace dti
