// DTITensorFitNlls.cxx: non-linear least squares on the signal, sum (S0 exp(-b g^T D g) - S)^2,
// by Levenberg-Marquardt (Marquardt's diagonal scaling) on the 7 parameters of the log fit
// (ln S0 and the scaled D), started from the WLS fit, so that the model stays positive.
#include "DTITensorFitData.h"

#include <cmath>
#include <limits>

namespace dti
{
namespace fit
{
namespace
{
// Sum of squared residuals f - s over the usable volumes (ws.f: the model signals), each
// times its ws.ok (1 for NLLS; RESTORE's robust weights in (0, 1]).
double Cost(Fitter::Workspace& ws)
{
  const auto ok = Values(ws.ok).array();
  return (ok > 0).select(ok * (Values(ws.f).array() - Values(ws.s).array()).square(), 0.0).sum();
}

// J^T J and J^T r of the residuals r_i = f_i - s_i, J_i = f_i row_i, weighted by ws.ok:
// sum ok_i f_i^2 row_i row_i^T is one product with the precomputed outer products.
void Normal(const SchemeData& data, Fitter::Workspace& ws, Matrix7& jtj, Vector7& jtr)
{
  const Eigen::Index n = static_cast<Eigen::Index>(data.kept.size());
  const auto ok = Values(ws.ok).array();
  const auto f = Values(ws.f).array();
  Values(ws.w).array() = ok * f * f;
  Values(ws.t).array() = (ok > 0).select(ok * f * (f - Values(ws.s).array()), 0.0);
  const Eigen::Map<const Eigen::Matrix<double, 28, Eigen::Dynamic>> outer(
    data.outer.data(), 28, n);
  Eigen::Matrix<double, 28, 1> packed;
  packed.noalias() = outer * Values(ws.w);
  Eigen::Matrix<double, 8, 1> g;
  g.noalias() = Rows(data) * Values(ws.t);
  jtr = g.head<7>();
  for (int col = 0, e = 0; col < 7; ++col)
    for (int row = col; row < 7; ++row)
      jtj(row, col) = jtj(col, row) = packed[e++];
}
} // namespace

bool RefineNonLinear(const SchemeData& data, Fitter::Workspace& ws, int maxIterations, Vector7& p)
{
  if (!ModelSignals(data, p, ws))
    return false;
  double cost = Cost(ws);
  const auto ok = Values(ws.ok).array();
  // Sum of S^2: the size against which a cost is negligible.
  const double scale = (ok > 0).select(Values(ws.s).array().square(), 0.0).sum();
  Matrix7 jtj;
  Vector7 jtr;
  Normal(data, ws, jtj, jtr);
  double mu = 1e-3;
  for (int it = 0; it < maxIterations; ++it)
  {
    // An exact fit (noise-free data) has nothing left to gain: stop before the damping climbs.
    if (!(cost > 1e-30 * scale))
      break;
    Matrix7 a = jtj;
    a.diagonal() += mu * jtj.diagonal().cwiseMax(1e-300);
    Vector7 step;
    const bool solved = SolveCholesky(a, -jtr, 1e-300, step);
    const Vector7 trial = p + step;
    double trialCost = std::numeric_limits<double>::infinity();
    if (solved && ModelSignals(data, trial, ws))
      trialCost = Cost(ws);
    if (trialCost < cost)
    {
      const bool converged = cost - trialCost <= 1e-12 * cost ||
        step.lpNorm<Eigen::Infinity>() <= 1e-12 * (1 + p.lpNorm<Eigen::Infinity>());
      p = trial;
      cost = trialCost;
      mu = std::max(mu * 0.3, 1e-12);
      if (converged)
        break;
      Normal(data, ws, jtj, jtr);
    }
    else
    {
      mu *= 10;
      if (mu > 1e12)
        break;
    }
  }
  return ModelSignals(data, p, ws);
}
} // namespace fit
} // namespace dti
