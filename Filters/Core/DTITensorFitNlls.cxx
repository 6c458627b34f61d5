// DTITensorFitNlls.cxx: non-linear least squares on the signal, sum (S0 exp(-b g^T D g) - S)^2,
// by Levenberg-Marquardt (Marquardt's diagonal scaling) on the 7 parameters of the log fit
// (ln S0 and the scaled D), started from the WLS fit, so that the model stays positive.
#include "DTITensorFitData.h"

#include <Eigen/Cholesky>

#include <cmath>
#include <limits>

namespace dti
{
namespace fit
{
namespace
{
// Sum of squared residuals over the volumes with w > 0, from ws.f (the model signals).
double Cost(const SchemeData& data, const Fitter::Workspace& ws)
{
  double cost = 0;
  for (std::size_t i = 0; i < data.kept.size(); ++i)
    if (ws.w[i] > 0)
    {
      const double r = ws.f[i] - ws.s[i];
      cost += r * r;
    }
  return cost;
}

// J^T J and J^T r of the residuals f_i - s_i, J_i = f_i row_i.
void Normal(const SchemeData& data, const Fitter::Workspace& ws, Matrix7& jtj, Vector7& jtr)
{
  jtj.setZero();
  jtr.setZero();
  for (std::size_t i = 0; i < data.kept.size(); ++i)
  {
    if (!(ws.w[i] > 0))
      continue;
    const Vector7 j = ws.f[i] * Eigen::Map<const Vector7>(&data.rows[8 * i]);
    jtj.selfadjointView<Eigen::Lower>().rankUpdate(j);
    jtr += (ws.f[i] - ws.s[i]) * j;
  }
  jtj = jtj.selfadjointView<Eigen::Lower>();
}
} // namespace

bool RefineNonLinear(
  const SchemeData& data, Fitter::Workspace& ws, int maxIterations, Vector7& p)
{
  if (!ModelSignals(data, p, ws))
    return false;
  double cost = Cost(data, ws);
  double scale = 0; // sum of S^2: the size against which a cost is negligible
  for (std::size_t i = 0; i < data.kept.size(); ++i)
    if (ws.w[i] > 0)
      scale += ws.s[i] * ws.s[i];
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
    const Vector7 step = -Eigen::LDLT<Matrix7>(a).solve(jtr);
    const Vector7 trial = p + step;
    double trialCost = std::numeric_limits<double>::infinity();
    if (step.allFinite() && ModelSignals(data, trial, ws))
      trialCost = Cost(data, ws);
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
