// DTIPhantomNoise.cxx: the phantom's noise (DTIPhantomNoise.h).
#include "DTIPhantomNoise.h"

#include "DTIRandom.h"

#include <cmath>

namespace dti
{
namespace phantom
{
// Noise: a counter-based generator. Only integer operations, IEEE basic operations (+ - * /,
// sqrt) and exact scalings are used, and contraction into fused multiply-adds is disabled, so
// that the values are identical on every platform with IEEE doubles.

// No contraction of a * b + c into a fused multiply-add in the noise functions below (GCC
// contracts by default on targets with FMA, e.g. -march=haswell or aarch64, which would change
// the last bits): GCC through push_options/optimize up to the pop_options after them, clang
// through the block-scoped pragma DTI_NO_CONTRACTION at the top of each of them, MSVC through
// fp_contract(off) (its default since Visual Studio 2022 anyway).
#if defined(__clang__)
#define DTI_NO_CONTRACTION _Pragma("clang fp contract(off)")
#elif defined(__GNUC__)
#define DTI_NO_CONTRACTION
#pragma GCC push_options
#pragma GCC optimize("fp-contract=off")
#elif defined(_MSC_VER)
#define DTI_NO_CONTRACTION
#pragma fp_contract(off)
#else
#define DTI_NO_CONTRACTION
#endif

namespace
{
using dti::SplitMix64; // DTIRandom.h

/// Uniform in [-1, 1), multiples of 2^-52, from 53 bits of the hash of (key, counter).
double UniformSigned(std::uint64_t key, std::uint64_t counter)
{
  DTI_NO_CONTRACTION
  const std::uint64_t h = SplitMix64(key ^ SplitMix64(counter));
  return static_cast<double>(h >> 11) * 0x1p-52 - 1.0;
}

/// Natural logarithm of s in (0, 1) from basic operations: s = m 2^e, m in [sqrt(1/2), sqrt 2),
/// log m = 2 atanh(t), t = (m - 1) / (m + 1), |t| < 0.172, series to t^23.
double PortableLog(double s)
{
  DTI_NO_CONTRACTION
  int e = 0;
  double m = std::frexp(s, &e); // exact, m in [0.5, 1)
  if (m < 0.70710678118654752440)
  {
    m *= 2.0; // exact
    e -= 1;
  }
  const double t = (m - 1.0) / (m + 1.0);
  const double t2 = t * t;
  double series = 1.0 / 23.0;
  for (int k = 21; k >= 1; k -= 2)
  {
    series = series * t2;
    series = series + 1.0 / k;
  }
  const double logM = 2.0 * t * series;
  // ln 2 split as in fdlibm: a high part with trailing zero bits (e ln2Hi is exact) and a
  // correction.
  const double ln2Hi = 6.93147180369123816490e-01;
  const double ln2Lo = 1.90821492927058770002e-10;
  const double de = static_cast<double>(e);
  const double a = de * ln2Hi;
  const double b = de * ln2Lo;
  return (a + b) + logM;
}

/// Six independent standard normal deviates for one voxel (Marsaglia's polar method on the
/// counter-based uniforms; pair j uses counters 2 (64 j + attempt) and that + 1).
void StandardNormals(std::uint64_t seed, std::uint64_t voxel, double out[6])
{
  DTI_NO_CONTRACTION
  const std::uint64_t key = SplitMix64(SplitMix64(seed) ^ voxel);
  for (int j = 0; j < 3; ++j)
  {
    out[2 * j] = 0.0;
    out[2 * j + 1] = 0.0;
    for (std::uint64_t attempt = 0; attempt < 64; ++attempt)
    {
      const std::uint64_t counter = 2 * (64 * static_cast<std::uint64_t>(j) + attempt);
      const double x = UniformSigned(key, counter);
      const double y = UniformSigned(key, counter + 1);
      const double xx = x * x;
      const double yy = y * y;
      const double s = xx + yy;
      if (s >= 1.0 || s == 0.0)
      {
        continue;
      }
      const double l = PortableLog(s);
      const double ratio = (-2.0 * l) / s;
      const double f = std::sqrt(ratio);
      out[2 * j] = x * f;
      out[2 * j + 1] = y * f;
      break;
    }
  }
}

} // namespace

Tensor NoiseTensor(std::uint64_t seed, std::uint64_t voxel, double sigma)
{
  DTI_NO_CONTRACTION
  double z[6];
  StandardNormals(seed, voxel, z);
  const double off = sigma * 0.70710678118654752440;
  Tensor n;
  n(0, 0) = sigma * z[0];
  n(1, 1) = sigma * z[1];
  n(2, 2) = sigma * z[2];
  n(0, 1) = n(1, 0) = off * z[3];
  n(0, 2) = n(2, 0) = off * z[4];
  n(1, 2) = n(2, 1) = off * z[5];
  return n;
}

Tensor AddNoise(const Tensor& d, const Tensor& n)
{
  DTI_NO_CONTRACTION
  Tensor r;
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      r(i, j) = d(i, j) + n(i, j);
    }
  }
  return r;
}

#if !defined(__clang__) && defined(__GNUC__)
#pragma GCC pop_options
#endif
#undef DTI_NO_CONTRACTION
} // namespace phantom
} // namespace dti
