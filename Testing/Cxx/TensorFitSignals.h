// TensorFitSignals.h: synthetic diffusion-weighted signals for the tensor fit's tests
// (TestTensorFit.cxx, TestTensorFitBatch.cxx), evaluated from S0 exp(-b g^T D g) here,
// independently of the fitter.
#pragma once

#include "DTITensorFit.h"

#include <Eigen/Geometry>

#include <cmath>
#include <vector>

namespace
{
// n directions spread over a half sphere (Fibonacci lattice), unit length.
inline std::vector<dti::Vector3> Directions(int n)
{
  std::vector<dti::Vector3> g;
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i)
  {
    const double z = 1 - (i + 0.5) / n; // (0, 1]: one hemisphere
    const double r = std::sqrt(1 - z * z);
    g.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return g;
}

// b0Count b = 0 volumes, then every shell with the same n directions.
inline dti::fit::Scheme MakeScheme(int b0Count, int n, std::vector<double> shells)
{
  dti::fit::Scheme s;
  for (int i = 0; i < b0Count; ++i)
  {
    s.bValues.push_back(0);
    s.directions.push_back(dti::Vector3::Zero());
  }
  for (double b : shells)
    for (const dti::Vector3& g : Directions(n))
    {
      s.bValues.push_back(b);
      s.directions.push_back(g);
    }
  return s;
}

// The noise-free signals; a b at or below `b0` counts as 0 (as the fitter is told).
inline std::vector<double> Signals(
  const dti::fit::Scheme& s, const dti::Tensor& d, double s0, double b0 = 10)
{
  std::vector<double> out;
  for (std::size_t i = 0; i < s.bValues.size(); ++i)
  {
    const double b = s.bValues[i] <= b0 ? 0 : s.bValues[i];
    if (b == 0)
    {
      out.push_back(s0); // whatever the direction (a b = 0 volume's may be NaN)
      continue;
    }
    const dti::Vector3 g = s.directions[i];
    const double norm2 = g.squaredNorm();
    const dti::Vector3 u =
      norm2 > 0 ? dti::Vector3(g / std::sqrt(norm2)) : dti::Vector3::UnitX();
    out.push_back(s0 * std::exp(-b * norm2 * u.dot(d * u)));
  }
  return out;
}

inline dti::Tensor Rotated(const dti::Vector3& lambda, const dti::Vector3& axis, double angle)
{
  const Eigen::Matrix3d r = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  return r * lambda.asDiagonal() * r.transpose();
}
} // namespace
