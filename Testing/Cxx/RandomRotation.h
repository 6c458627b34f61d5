// RandomRotation.h: uniformly distributed random rotations in long double, shared by the eigen
// tests and the eigen-solver benchmark (ground truth: D = R diag(l) R^T built from them).
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <random>

namespace dtitest
{
/// A rotation matrix from a uniformly random unit quaternion (normalized Gaussian 4-vector).
inline Eigen::Matrix<long double, 3, 3> RandomRotation(std::mt19937_64& rng)
{
  using LD = long double;
  std::normal_distribution<double> n(0.0, 1.0);
  LD q[4];
  LD norm = 0;
  do
  {
    norm = 0;
    for (LD& c : q)
    {
      c = n(rng);
      norm += c * c;
    }
  } while (norm < 1e-6L);
  norm = std::sqrt(norm);
  for (LD& c : q)
  {
    c /= norm;
  }
  const LD w = q[0], x = q[1], y = q[2], z = q[3];
  Eigen::Matrix<LD, 3, 3> r;
  r << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y), //
    2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),    //
    2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return r;
}
} // namespace dtitest
