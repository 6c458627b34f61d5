// DTITensorFitRestore.cxx: RESTORE, robust estimation of tensors by outlier rejection (Chang,
// Jones and Pierpaoli, MRM 53:1088-1095, 2005), as DIPY 1.6's restore_fit_tensor does it: from
// the NLLS fit, when some volume's residual exceeds 3 sigma (sigma: the noise's standard
// deviation, Options::noiseSigma), a fit weighted by the Geman-McClure M-estimator (scale C =
// 1.4826 x the median absolute deviation of the residuals); the volumes whose residual still
// exceeds 3 sigma are then left out and the rest fitted again (WLS, then NLLS).
#include "DTITensorFitData.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dti
{
namespace fit
{
namespace
{
// Geman-McClure reweightings (iteratively reweighted Levenberg-Marquardt): the weights settle
// in a few; DIPY minimises the same criterion by one call of scipy's leastsq.
constexpr int kRobustIterations = 5;

// Residuals s - f of the volumes of ws.usable into ws.t; true when one exceeds `limit`.
bool Residuals(Fitter::Workspace& ws, double limit)
{
  bool beyond = false;
  for (std::size_t i = 0; i < ws.s.size(); ++i)
  {
    ws.t[i] = ws.usable[i] > 0 ? ws.s[i] - ws.f[i] : 0.0;
    beyond = beyond || (ws.usable[i] > 0 && std::abs(ws.t[i]) > limit);
  }
  return beyond;
}

// 1.4826 x the median absolute deviation of the residuals in ws.t (ws.w as scratch).
double RobustScale(Fitter::Workspace& ws)
{
  std::size_t m = 0;
  for (std::size_t i = 0; i < ws.t.size(); ++i)
    if (ws.usable[i] > 0)
      ws.w[m++] = ws.t[i];
  const auto median = [&ws](std::size_t count) {
    std::nth_element(ws.w.begin(), ws.w.begin() + count / 2, ws.w.begin() + count);
    return ws.w[count / 2];
  };
  const double center = median(m);
  for (std::size_t i = 0; i < m; ++i)
    ws.w[i] = std::abs(ws.w[i] - center);
  return 1.4826 * median(m);
}

// The weighted log-linear fit (OLS by ws.ok, then WLS by the predictions) from which the last
// NLLS starts, on the volumes left (ws.ok 0 or 1).
bool CleanStart(const SchemeData& data, Fitter::Workspace& ws, Vector7& p)
{
  for (std::size_t i = 0; i < ws.s.size(); ++i)
    ws.t[i] = ws.ok[i] * ws.y[i];
  if (!SolveNormal(data, ws.ok.data(), ws.t.data(), p) || !ModelSignals(data, p, ws))
    return false;
  double top = 0;
  for (std::size_t i = 0; i < ws.s.size(); ++i)
    top = ws.ok[i] > 0 ? std::max(top, ws.f[i]) : top;
  for (std::size_t i = 0; i < ws.s.size(); ++i)
  {
    const double r = ws.f[i] / top;
    ws.w[i] = ws.ok[i] > 0 ? std::max(r * r, std::numeric_limits<double>::min()) : 0.0;
    ws.t[i] = ws.w[i] * ws.y[i];
  }
  return SolveNormal(data, ws.w.data(), ws.t.data(), p);
}
} // namespace

bool RefineRobust(const SchemeData& data, Fitter::Workspace& ws, Vector7& p, int& usable)
{
  const double limit = 3 * data.options.noiseSigma;
  ws.usable = ws.ok;
  if (!ModelSignals(data, p, ws) || !Residuals(ws, limit))
    return true; // no outlier: the NLLS fit stands
  for (int k = 0; k < kRobustIterations; ++k)
  {
    // A scale of 0 (more than half the volumes fitted exactly) would give them infinite
    // weight: floored at a millionth of the noise.
    const double c = std::max(RobustScale(ws), 1e-6 * data.options.noiseSigma), c2 = c * c;
    for (std::size_t i = 0; i < ws.s.size(); ++i)
    {
      const double q = c2 / (c2 + ws.t[i] * ws.t[i]); // Geman-McClure: psi(r) / r, up to C^2
      ws.ok[i] = ws.usable[i] > 0 ? std::max(q * q, 1e-300) : 0.0;
    }
    if (!RefineNonLinear(data, ws, data.options.nllsIterations, p))
      return false;
    Residuals(ws, limit);
  }
  usable = 0;
  for (std::size_t i = 0; i < ws.s.size(); ++i)
  {
    ws.ok[i] = ws.usable[i] > 0 && std::abs(ws.t[i]) <= limit ? 1.0 : 0.0;
    usable += ws.ok[i] > 0 ? 1 : 0;
  }
  if (usable < 7 || !CleanStart(data, ws, p))
    return false;
  return RefineNonLinear(data, ws, data.options.nllsIterations, p);
}
} // namespace fit
} // namespace dti
