// DTIFloatBits.h: exact power-of-two scaling, exponents, finiteness and the eigenvector sign
// convention, shared by the full eigen-analysis (DTIEigenSystem.cxx) and its warm-started form
// along fibers (DTIEigenWarmStart.cxx): both must scale a tensor by the same exact power
// of two and fix signs the same way, so that they give the same frames.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace dti
{
namespace bits
{
using Vector3 = Eigen::Vector3d;

// 2^e for -1022 <= e <= 1023, built from its bits.
inline double PowerOfTwo(int e)
{
  const std::uint64_t bits = static_cast<std::uint64_t>(e + 1023) << 52;
  double r;
  std::memcpy(&r, &bits, sizeof r);
  return r;
}

// x * 2^e, exact whenever the result is a normal number.
inline double ScaleByPowerOfTwo(double x, int e)
{
  if (e >= -1000 && e <= 1000)
  {
    return x * PowerOfTwo(e);
  }
  return std::ldexp(x, e); // rare: extreme entries; handles subnormal / overflow correctly
}

// The exponent e with m * 2^-e in [0.5, 1), for finite m > 0.
inline int ExponentOf(double m)
{
  std::uint64_t bits;
  std::memcpy(&bits, &m, sizeof bits);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  if (biased != 0)
  {
    return biased - 1022;
  }
  int e = 0;
  std::frexp(m, &e); // subnormal
  return e;
}

// True when x is finite (exponent bits not all ones); immune to -ffinite-math-only.
inline bool FiniteBits(double x)
{
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return (bits & 0x7ff0000000000000ULL) != 0x7ff0000000000000ULL;
}

// Flips v so that its component of largest magnitude (the first one on ties) is positive.
// Branch-free: the signs of eigenvectors are random, so branches here would mispredict.
inline void ApplySignConvention(Vector3& v)
{
  double c = v[0];
  double best = std::abs(v[0]);
  const double a1 = std::abs(v[1]);
  c = a1 > best ? v[1] : c;
  best = a1 > best ? a1 : best;
  c = std::abs(v[2]) > best ? v[2] : c;
  v *= std::copysign(1.0, c); // c != 0 for a unit vector
}
// Largest |entry| of the upper triangle of the 3x3 matrix d (the part the analysis uses).
template <typename Matrix>
inline double MaxAbsUpperTriangle(const Matrix& d)
{
  double m = std::abs(d(0, 0));
  m = std::max(m, std::abs(d(0, 1)));
  m = std::max(m, std::abs(d(0, 2)));
  m = std::max(m, std::abs(d(1, 1)));
  m = std::max(m, std::abs(d(1, 2)));
  m = std::max(m, std::abs(d(2, 2)));
  return m;
}

// The upper triangle of d mirrored into a symmetric matrix and multiplied by 2^-e (exact
// whenever the results are normal numbers).
template <typename Matrix>
inline Eigen::Matrix3d ScaledSymmetric(const Matrix& d, int e)
{
  Eigen::Matrix3d s;
  s(0, 0) = ScaleByPowerOfTwo(d(0, 0), -e);
  s(1, 1) = ScaleByPowerOfTwo(d(1, 1), -e);
  s(2, 2) = ScaleByPowerOfTwo(d(2, 2), -e);
  s(0, 1) = s(1, 0) = ScaleByPowerOfTwo(d(0, 1), -e);
  s(0, 2) = s(2, 0) = ScaleByPowerOfTwo(d(0, 2), -e);
  s(1, 2) = s(2, 1) = ScaleByPowerOfTwo(d(1, 2), -e);
  return s;
}
} // namespace bits
} // namespace dti
