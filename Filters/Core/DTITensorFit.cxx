// DTITensorFit.cxx: the scheme's precomputation (Prepare) and the linear fits (OLS, WLS, IWLS).
//
// Log-linear model: ln S_i = row_i . p with row_i = (-b gx^2, -b gy^2, -b gz^2, -2b gx gy,
// -2b gx gz, -2b gy gz, 1) (tensor columns divided by bScale, see DTITensorFitData.h). OLS on a
// voxel whose signals are all usable is one product with the pseudo-inverse computed here;
// WLS/IWLS (and OLS on a voxel with unusable signals) solve the 7x7 normal equations by
// Cholesky, built as one product with the precomputed outer products row_i row_i^T.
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
// tensor (kPivotTolerance, DTITensorFitData.h, is the same for one voxel's usable volumes).
constexpr double kRankTolerance = 1e-10;

using Row = Eigen::Matrix<double, 1, 7>;

std::string Number(double v)
{
  char text[64];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// Rank of the six quadratic forms of the directions (the tensor part of the design): the
// number of independent (non-collinear, non-coplanar-enough) gradient directions it sees.
int DirectionRank(const std::vector<Row>& rows)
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
  const bool nonLinear = o.method == Method::NLLS || o.method == Method::RESTORE;
  if (o.method != Method::OLS && o.method != Method::WLS && o.method != Method::IWLS &&
    !nonLinear)
    error = "unknown fit method " + std::to_string(static_cast<int>(o.method)) +
      " (expected OLS 0, WLS 1, IWLS 2, NLLS 3 or RESTORE 4)";
  else if (o.method == Method::IWLS && (o.iterations < 1 || o.iterations > 100))
    error = "Iterations is " + std::to_string(o.iterations) + " (expected 1 to 100)";
  else if (nonLinear && (o.nllsIterations < 1 || o.nllsIterations > 10000))
    error = "NLLS iterations is " + std::to_string(o.nllsIterations) + " (expected 1 to 10000)";
  else if (o.method == Method::RESTORE && !(o.noiseSigma > 0 && std::isfinite(o.noiseSigma)))
    error = "RESTORE's noise sigma is " + Number(o.noiseSigma) +
      " (expected the noise's standard deviation, > 0, in the signals' units)";
  else if (!std::isfinite(o.b0Threshold) || o.b0Threshold < 0)
    error = "b0 threshold is " + Number(o.b0Threshold) + " (expected a finite value >= 0 s/mm^2)";
  else if (!std::isfinite(o.maximumB) || o.maximumB < 0)
    error = "maximum b is " + Number(o.maximumB) + " (expected 0 for all shells, or > 0 s/mm^2)";
  return error.empty();
}

// Weights S_fit^2 from the fit p over the usable volumes (0 elsewhere), divided by the
// largest so that none overflows; false if the fit is not finite.
bool Reweight(const SchemeData& data, const Vector7& p, Fitter::Workspace& ws)
{
  Eigen::Matrix<double, 8, 1> p8;
  p8 << p, 0;
  auto logFit = Values(ws.f);
  logFit.noalias() = Rows(data).transpose() * p8;
  const auto ok = Values(ws.ok).array();
  const double top = (ok > 0).select(logFit.array(), -HUGE_VAL).maxCoeff();
  if (!std::isfinite(top))
    return false;
  Values(ws.w).array() =
    ok * (2 * (logFit.array() - top)).exp().max(std::numeric_limits<double>::min());
  return true;
}

// The fit the others start from: OLS (the pseudo-inverse when every volume is usable), or
// for IWLS a WLS weighted by the measured S^2. Reads ws.s, ws.ok, ws.y.
bool FirstFit(const SchemeData& data, Fitter::Workspace& ws, bool allUsable, Vector7& p)
{
  const auto s = Values(ws.s).array();
  const auto ok = Values(ws.ok).array();
  if (data.options.method == Method::IWLS)
  {
    // MRtrix3 dwi2tensor's default: a first WLS weighted by the measured S^2 (divided by the
    // largest), then `iterations` reweightings by the predictions.
    const double top = (ok > 0).select(s, 0.0).maxCoeff();
    Values(ws.w).array() =
      (ok > 0).select((s / top).square().max(std::numeric_limits<double>::min()), 0.0);
    Values(ws.t).array() = Values(ws.w).array() * Values(ws.y).array();
    if (!SolveNormal(data, ws.w.data(), ws.t.data(), p))
      return false;
  }
  else if (allUsable)
  {
    const Eigen::Map<const Eigen::Matrix<double, 8, Eigen::Dynamic>> pinv(
      data.pinv.data(), 8, static_cast<Eigen::Index>(data.kept.size()));
    Eigen::Matrix<double, 8, 1> p8;
    p8.noalias() = pinv * Values(ws.y);
    p = p8.head<7>();
  }
  else
  {
    Values(ws.t).array() = ok * Values(ws.y).array();
    if (!SolveNormal(data, ws.ok.data(), ws.t.data(), p))
      return false;
  }
  return true;
}

// The volumes to fit (b0 and b <= maximumB) and their design rows (unscaled), the weighted
// ones also in `weighted`; b scaled by |g|^2. False with `error` on a NaN b or direction.
bool KeepVolumes(const Scheme& scheme, SchemeData& data, std::vector<Row>& rows,
  std::vector<Row>& weighted, std::string& error)
{
  const std::size_t count = scheme.bValues.size();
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
    Row row = Row::Zero();
    row[6] = 1;
    if (b > data.options.b0Threshold)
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
        data.scaledByNorm = true;
      b *= norm2;
      if (b > data.options.b0Threshold)
      {
        const Vector3 u = g / std::sqrt(norm2);
        row << -b * u.x() * u.x(), -b * u.y() * u.y(), -b * u.z() * u.z(),
          -2 * b * u.x() * u.y(), -2 * b * u.x() * u.z(), -2 * b * u.y() * u.z(), 1;
      }
    }
    const bool isB0 = !(b > data.options.b0Threshold);
    if (!isB0 && data.options.maximumB > 0 && b > data.options.maximumB)
    {
      ++data.leftOut;
      continue;
    }
    data.kept.push_back(static_cast<int>(v));
    rows.push_back(row);
    if (isB0)
      ++data.b0Count;
    else
    {
      ++data.weightedCount;
      weighted.push_back(row);
      data.bScale = std::max(data.bScale, b);
      const double rounded = std::round(b);
      if (std::find(data.shells.begin(), data.shells.end(), rounded) == data.shells.end())
        data.shells.push_back(rounded);
    }
  }
  std::sort(data.shells.begin(), data.shells.end());
  return true;
}

// The scaled design rows, the pseudo-inverse and the outer products of the rows; false when
// the rows cannot separate S0 from the mean diffusivity.
bool Precompute(SchemeData& data, const std::vector<Row>& rows, std::string& error)
{
  const std::size_t n = rows.size();
  Eigen::MatrixXd design(n, 7);
  for (std::size_t i = 0; i < n; ++i)
  {
    design.row(i) = rows[i];
    design.row(i).head<6>() /= data.bScale;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(design, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sv = svd.singularValues();
  if (!(sv[6] > kRankTolerance * sv[0]))
  {
    error = "the scheme has no b = 0 volume (b <= " + Number(data.options.b0Threshold) +
      ") and its " + std::to_string(data.weightedCount) +
      " weighted volumes lie on one shell, so S0 and the mean diffusivity cannot be told apart "
      "(expected a b = 0 volume or a second shell)";
    return false;
  }
  const Eigen::MatrixXd pinv =
    svd.matrixV() * sv.cwiseInverse().asDiagonal() * svd.matrixU().transpose();
  data.rows.assign(8 * n, 0.0);
  data.pinv.assign(8 * n, 0.0);
  data.outer.assign(28 * n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
  {
    for (int k = 0; k < 7; ++k)
    {
      data.rows[8 * i + k] = design(i, k);
      data.pinv[8 * i + k] = pinv(k, i);
    }
    for (int c = 0, e = 0; c < 7; ++c)
      for (int r = c; r < 7; ++r)
        data.outer[28 * i + e++] = design(i, r) * design(i, c);
  }
  return true;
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
  std::vector<Row> rows, weighted;
  if (!KeepVolumes(scheme, *data, rows, weighted, error))
    return false;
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
  if (!Precompute(*data, rows, error))
    return false;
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
  for (std::size_t i = 0; i < n; ++i)
    ws.s[i] = signals[data.kept[i]];
  // The log fit uses the volumes with a positive, finite signal (log of 0 is -inf, and a
  // negative signal, e.g. after background subtraction, has no log); S > S0 is fine. Eigen's
  // vectorized log (1 ulp) is most of OLS's time.
  const auto s = Values(ws.s).array();
  auto ok = Values(ws.ok).array();
  ok = (s > 0 && s <= std::numeric_limits<double>::max()).cast<double>();
  Values(ws.y).array() = (ok > 0).select(s.max(std::numeric_limits<double>::min()).log(), 0.0);
  const std::size_t usable = static_cast<std::size_t>(ok.sum());
  if (usable < 7)
    return;
  const Method method = data.options.method;
  Vector7 p;
  if (!FirstFit(data, ws, usable == n, p))
    return;
  const int reweightings = method == Method::OLS ? 0
    : method == Method::IWLS                     ? data.options.iterations
                                                 : 1;
  for (int r = 0; r < reweightings; ++r)
  {
    Vector7 next;
    if (!Reweight(data, p, ws))
      return;
    Values(ws.t).array() = Values(ws.w).array() * Values(ws.y).array();
    if (!SolveNormal(data, ws.w.data(), ws.t.data(), next))
      return;
    p = next;
  }
  // NLLS: the same volumes as the log fit (a zero or negative value in a DWI is a dropout or a
  // clipped background, not a measurement to pull the fit towards), unit weights on S.
  if (method == Method::NLLS || method == Method::RESTORE)
    RefineNonLinear(data, ws, data.options.nllsIterations, p);
  int fitted = static_cast<int>(usable);
  if (method == Method::RESTORE && !RefineRobust(data, ws, p, fitted))
    return;
  if (!p.allFinite() || !ModelSignals(data, p, ws))
    return;
  const double s0 = std::exp(p[6]);
  if (!(s0 > 0) || !std::isfinite(s0))
    return;
  const double sum = (ok > 0).select((Values(ws.f).array() - s).square(), 0.0).sum();
  const Tensor d = TensorOf(p.data(), data.bScale);
  out.d = d;
  out.s0 = s0;
  out.residual = std::sqrt(sum / static_cast<double>(fitted)) / s0;
  out.status = PositiveSemiDefinite(d) ? Status::Ok : Status::NonPositiveDefinite;
}

bool ModelSignals(const SchemeData& data, const Vector7& p, Fitter::Workspace& ws)
{
  Eigen::Matrix<double, 8, 1> p8;
  p8 << p, 0;
  auto f = Values(ws.f);
  f.noalias() = Rows(data).transpose() * p8;
  if (!(f.maxCoeff() < 700)) // exp(709) overflows; NaN fails too
    return false;
  f.array() = f.array().exp();
  return true;
}

bool SolveNormal(const SchemeData& data, const double* c, const double* r, Vector7& p)
{
  const Eigen::Index n = static_cast<Eigen::Index>(data.kept.size());
  const Eigen::Map<const Eigen::Matrix<double, 28, Eigen::Dynamic>> outer(
    data.outer.data(), 28, n);
  const Eigen::Map<const Eigen::VectorXd> cv(c, n), rv(r, n);
  Eigen::Matrix<double, 28, 1> packed;
  packed.noalias() = outer * cv;
  Eigen::Matrix<double, 8, 1> rhs;
  rhs.noalias() = Rows(data) * rv;
  Matrix7 a;
  for (int col = 0, e = 0; col < 7; ++col)
    for (int row = col; row < 7; ++row)
      a(row, col) = packed[e++];
  return SolveCholesky(a, rhs.head<7>(), kPivotTolerance, p);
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
