// DTITensorFit.cxx: the scheme's precomputation (Prepare) and the linear fits (OLS, WLS, IWLS).
//
// Log-linear model: ln S_i = row_i . p with row_i = (-b gx^2, -b gy^2, -b gz^2, -2b gx gy,
// -2b gx gz, -2b gy gz, 1) (tensor columns divided by bScale, see DTITensorFitData.h). OLS on a
// voxel whose signals are all usable is one product with the pseudo-inverse computed here;
// WLS/IWLS (and OLS on a voxel with unusable signals) solve the 7x7 normal equations by LDLT.
#include "DTITensorFit.h"

#include "DTITensorFitData.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace dti
{
namespace fit
{
namespace
{
// Relative singular value (of the scaled design) below which a scheme does not determine the
// tensor, and relative LDLT pivot below which one voxel's usable volumes do not.
constexpr double kRankTolerance = 1e-10;
constexpr double kPivotTolerance = 1e-13;

std::string Number(double v)
{
  char text[64];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// Rank of the six quadratic forms of the directions (the tensor part of the design): the
// number of independent (non-collinear, non-coplanar-enough) gradient directions it sees.
int DirectionRank(const std::vector<Eigen::Matrix<double, 1, 7>>& rows)
{
  if (rows.empty())
    return 0;
  Eigen::MatrixXd m(rows.size(), 6);
  for (std::size_t i = 0; i < rows.size(); ++i)
    m.row(i) = rows[i].head<6>() / std::max(rows[i].head<6>().norm(), 1e-300);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  const auto& sv = svd.singularValues();
  int rank = 0;
  for (int k = 0; k < sv.size(); ++k)
    rank += sv[k] > kRankTolerance * sv[0] ? 1 : 0;
  return rank;
}

bool CheckOptions(const Options& o, std::string& error)
{
  if (o.method != Method::OLS && o.method != Method::WLS && o.method != Method::IWLS &&
    o.method != Method::NLLS)
    error = "unknown fit method " + std::to_string(static_cast<int>(o.method)) +
      " (expected OLS 0, WLS 1, IWLS 2 or NLLS 3)";
  else if (o.method == Method::IWLS && (o.iterations < 1 || o.iterations > 100))
    error = "Iterations is " + std::to_string(o.iterations) + " (expected 1 to 100)";
  else if (o.method == Method::NLLS && (o.nllsIterations < 1 || o.nllsIterations > 10000))
    error = "NLLS iterations is " + std::to_string(o.nllsIterations) + " (expected 1 to 10000)";
  else if (!std::isfinite(o.b0Threshold) || o.b0Threshold < 0)
    error = "b0 threshold is " + Number(o.b0Threshold) + " (expected a finite value >= 0 s/mm^2)";
  else if (!std::isfinite(o.maximumB) || o.maximumB < 0)
    error = "maximum b is " + Number(o.maximumB) + " (expected 0 for all shells, or > 0 s/mm^2)";
  return error.empty();
}

// Sum of w_i row_i row_i^T and w_i y_i row_i over the volumes with w_i > 0, solved by LDLT.
bool SolveWeighted(const SchemeData& data, const Fitter::Workspace& ws, Vector7& p)
{
  Matrix7 a = Matrix7::Zero();
  Vector7 rhs = Vector7::Zero();
  int used = 0;
  const std::size_t n = data.kept.size();
  for (std::size_t i = 0; i < n; ++i)
  {
    const double w = ws.w[i];
    if (!(w > 0))
      continue;
    ++used;
    const Eigen::Map<const Vector7> row(&data.rows[8 * i]);
    a.selfadjointView<Eigen::Lower>().rankUpdate(row, w);
    rhs += (w * ws.y[i]) * row;
  }
  if (used < 7)
    return false;
  const Eigen::LDLT<Matrix7, Eigen::Lower> ldlt(a);
  const auto pivots = ldlt.vectorD();
  if (ldlt.info() != Eigen::Success || !(pivots.minCoeff() > kPivotTolerance * pivots.maxCoeff()))
    return false;
  p = ldlt.solve(rhs);
  return p.allFinite();
}

// Weights S_fit^2 from the fit p over the volumes that `usable` kept (ws.w > 0 on entry),
// divided by the largest so that none overflows; false if the previous fit was not finite.
bool Reweight(const SchemeData& data, const Vector7& p, Fitter::Workspace& ws)
{
  const std::size_t n = data.kept.size();
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i)
  {
    if (!(ws.w[i] > 0))
      continue;
    ws.f[i] = Eigen::Map<const Vector7>(&data.rows[8 * i]).dot(p); // ln S_fit
    top = std::max(top, ws.f[i]);
  }
  if (!std::isfinite(top))
    return false;
  for (std::size_t i = 0; i < n; ++i)
    if (ws.w[i] > 0)
      ws.w[i] = std::max(std::exp(2 * (ws.f[i] - top)), std::numeric_limits<double>::min());
  return true;
}

// True when every principal minor of the symmetric d is >= 0 (no negative eigenvalue).
bool PositiveSemiDefinite(const Tensor& d)
{
  const double m01 = d(0, 0) * d(1, 1) - d(0, 1) * d(0, 1);
  const double m02 = d(0, 0) * d(2, 2) - d(0, 2) * d(0, 2);
  const double m12 = d(1, 1) * d(2, 2) - d(1, 2) * d(1, 2);
  return d(0, 0) >= 0 && d(1, 1) >= 0 && d(2, 2) >= 0 && m01 >= 0 && m02 >= 0 && m12 >= 0 &&
    d.determinant() >= 0;
}
} // namespace

bool Fitter::Prepare(const Scheme& scheme, const Options& options, std::string& error)
{
  error.clear();
  this->D.reset();
  this->Volumes = 0;
  if (!CheckOptions(options, error))
    return false;
  const std::size_t count = scheme.bValues.size();
  if (scheme.directions.size() != count)
  {
    error = "the scheme has " + std::to_string(count) + " b-values but " +
      std::to_string(scheme.directions.size()) + " directions (expected one of each per volume)";
    return false;
  }
  auto data = std::make_shared<Data>();
  data->options = options;
  data->volumeCount = static_cast<int>(count);
  std::vector<Eigen::Matrix<double, 1, 7>> rows, weighted;
  for (std::size_t v = 0; v < count; ++v)
  {
    double b = scheme.bValues[v];
    const Vector3 g = scheme.directions[v];
    if (!std::isfinite(b) || b < 0)
    {
      error = "volume " + std::to_string(v) + " has b-value " + Number(b) +
        " (expected a finite value >= 0 s/mm^2)";
      return false;
    }
    Eigen::Matrix<double, 1, 7> row = Eigen::Matrix<double, 1, 7>::Zero();
    row[6] = 1;
    if (b > options.b0Threshold)
    {
      if (!g.allFinite())
      {
        error = "volume " + std::to_string(v) + " (b = " + Number(b) +
          ") has a non-finite gradient direction (expected a finite vector)";
        return false;
      }
      // MRtrix3's rule: a gradient of norm |g| means b |g|^2 along g / |g|.
      const double norm2 = g.squaredNorm();
      if (std::abs(std::sqrt(norm2) - 1) > 1e-6)
        data->scaledByNorm = true;
      b *= norm2;
      if (b > options.b0Threshold)
      {
        const Vector3 u = g / std::sqrt(norm2);
        row << -b * u.x() * u.x(), -b * u.y() * u.y(), -b * u.z() * u.z(),
          -2 * b * u.x() * u.y(), -2 * b * u.x() * u.z(), -2 * b * u.y() * u.z(), 1;
      }
    }
    const bool isB0 = !(b > options.b0Threshold);
    if (!isB0 && options.maximumB > 0 && b > options.maximumB)
    {
      ++data->leftOut;
      continue;
    }
    data->kept.push_back(static_cast<int>(v));
    rows.push_back(row);
    if (isB0)
      ++data->b0Count;
    else
    {
      ++data->weightedCount;
      weighted.push_back(row);
      data->bScale = std::max(data->bScale, b);
      const double rounded = std::round(b);
      if (std::find(data->shells.begin(), data->shells.end(), rounded) == data->shells.end())
        data->shells.push_back(rounded);
    }
  }
  std::sort(data->shells.begin(), data->shells.end());
  const int directionRank = DirectionRank(weighted);
  if (directionRank < 6)
  {
    error = "the scheme has " + std::to_string(data->weightedCount) + " weighted volume(s)" +
      (data->leftOut ? " at or below maximum b " + Number(options.maximumB) : std::string()) +
      " whose directions span " + std::to_string(directionRank) +
      " of the 6 tensor components (expected at least 6 non-collinear, non-coplanar "
      "directions with b > the b0 threshold " + Number(options.b0Threshold) + ")";
    return false;
  }
  const std::size_t n = rows.size();
  if (n < 7)
  {
    error = "the scheme keeps " + std::to_string(n) + " volumes (" +
      std::to_string(data->b0Count) + " with b = 0) for the 7 unknowns S0 and D (expected a "
      "b = 0 volume and at least 6 weighted ones)";
    return false;
  }
  Eigen::MatrixXd design(n, 7);
  for (std::size_t i = 0; i < n; ++i)
  {
    design.row(i) = rows[i];
    design.row(i).head<6>() /= data->bScale;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(design, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sv = svd.singularValues();
  if (!(sv[6] > kRankTolerance * sv[0]))
  {
    error = "the scheme has no b = 0 volume (b <= " + Number(options.b0Threshold) +
      ") and its " + std::to_string(data->weightedCount) +
      " weighted volumes lie on one shell, so S0 and the mean diffusivity cannot be told apart "
      "(expected a b = 0 volume or a second shell)";
    return false;
  }
  const Eigen::MatrixXd pinv =
    svd.matrixV() * sv.cwiseInverse().asDiagonal() * svd.matrixU().transpose();
  data->rows.assign(8 * n, 0.0);
  data->pinv.assign(8 * n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 7; ++k)
    {
      data->rows[8 * i + k] = design(i, k);
      data->pinv[8 * i + k] = pinv(k, i);
    }
  this->D = data;
  this->Volumes = static_cast<int>(count);
  return true;
}

Fitter::Workspace* Fitter::NewWorkspace()
{
  return new Workspace;
}

void Fitter::DeleteWorkspace(Workspace* w)
{
  delete w;
}

void Fitter::Fit(const double* signals, Workspace& ws, Result& out) const
{
  out = Result();
  if (!this->D)
    return;
  const Data& data = *this->D;
  const std::size_t n = data.kept.size();
  ws.Size(n);
  // The log fit uses the volumes with a positive, finite signal (log of 0 is -inf, and a
  // negative signal, e.g. after background subtraction, has no log); S > S0 is fine.
  std::size_t usable = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const double s = signals[data.kept[i]];
    ws.s[i] = s;
    const bool ok = s > 0 && s <= std::numeric_limits<double>::max();
    ws.w[i] = ok ? 1.0 : 0.0;
    ws.y[i] = ok ? std::log(s) : 0.0;
    usable += ok ? 1 : 0;
  }
  if (usable < 7)
    return;
  Vector7 p = Vector7::Zero();
  if (usable == n)
  {
    Eigen::Matrix<double, 8, 1> acc = Eigen::Matrix<double, 8, 1>::Zero();
    for (std::size_t i = 0; i < n; ++i)
      acc += ws.y[i] * Eigen::Map<const Eigen::Matrix<double, 8, 1>>(&data.pinv[8 * i]);
    p = acc.head<7>();
  }
  else if (!SolveWeighted(data, ws, p))
    return;
  const Method method = data.options.method;
  const int reweightings = method == Method::OLS ? 0
    : method == Method::IWLS                     ? data.options.iterations
                                                 : 1;
  for (int r = 0; r < reweightings; ++r)
  {
    Vector7 next;
    if (!Reweight(data, p, ws) || !SolveWeighted(data, ws, next))
      return;
    p = next;
  }
  if (method == Method::NLLS)
  {
    // The same volumes as the log fit: a zero or negative value in a DWI is a dropout or a
    // clipped background, not a measurement to pull the fit towards (unit weights on S).
    for (std::size_t i = 0; i < n; ++i)
      ws.w[i] = ws.s[i] > 0 && ws.s[i] <= std::numeric_limits<double>::max() ? 1.0 : 0.0;
    RefineNonLinear(data, ws, data.options.nllsIterations, p);
  }
  if (!p.allFinite() || !ModelSignals(data, p, ws))
    return;
  const double s0 = std::exp(p[6]);
  if (!(s0 > 0) || !std::isfinite(s0))
    return;
  double sum = 0;
  int fitted = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (ws.w[i] > 0)
    {
      const double e = ws.f[i] - ws.s[i];
      sum += e * e;
      ++fitted;
    }
  const double k = 1.0 / data.bScale;
  Tensor d;
  d << p[0] * k, p[3] * k, p[4] * k, p[3] * k, p[1] * k, p[5] * k, p[4] * k, p[5] * k, p[2] * k;
  out.d = d;
  out.s0 = s0;
  out.residual = std::sqrt(sum / std::max(fitted, 1)) / s0;
  out.status = PositiveSemiDefinite(d) ? Status::Ok : Status::NonPositiveDefinite;
}

bool ModelSignals(const SchemeData& data, const Vector7& p, Fitter::Workspace& ws)
{
  const std::size_t n = data.kept.size();
  for (std::size_t i = 0; i < n; ++i)
  {
    const double e = Eigen::Map<const Vector7>(&data.rows[8 * i]).dot(p);
    if (!(e < 700)) // exp(709) overflows; NaN fails too
      return false;
    ws.f[i] = std::exp(e);
  }
  return true;
}

std::string Fitter::DescribeScheme() const
{
  if (!this->D)
    return "no scheme prepared";
  const Data& data = *this->D;
  std::ostringstream text;
  text << data.kept.size() << " of " << data.volumeCount << " volumes fitted: " << data.b0Count
       << " b = 0 (b <= " << data.options.b0Threshold << "), " << data.weightedCount
       << " weighted on shell(s) b =";
  for (std::size_t i = 0; i < data.shells.size(); ++i)
    text << (i ? ", " : " ") << data.shells[i];
  if (data.leftOut)
    text << "; " << data.leftOut << " above maximum b " << data.options.maximumB << " left out";
  text << (data.scaledByNorm ? "; b scaled by |g|^2 where the gradient norm is not 1"
                             : "; gradient norms 1, b as given");
  return text.str();
}
} // namespace fit
} // namespace dti
