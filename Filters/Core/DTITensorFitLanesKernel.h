// DTITensorFitLanesKernel.h: the batched fit of DTITensorFitLanes.h, included by
// DTITensorFitLanesAvx2.cxx (built for AVX2 and FMA). Everything is in an unnamed namespace.
// The lanes are GCC / Clang vector-extension values (kLanes doubles, one AVX2 register), so
// every lane runs the same instructions and nothing branches on a lane's values; a lane that
// fails is marked and finished by the one-voxel fit.
#pragma once

#include "DTITensorFitLanes.h"

#include <cfloat>
#include <cstdint>

#include <immintrin.h>

// Lane values passed by value between this file's own (internal, mostly inlined) functions:
// the ABI note on 64-byte vectors does not concern them.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace dti
{
namespace fit
{
namespace
{
constexpr int L = kLanes;
static_assert(kLanes == 4, "the lanes are one AVX2 register (four doubles)");
typedef double Lanes __attribute__((vector_size(8 * kLanes)));
typedef std::uint64_t LaneBits __attribute__((vector_size(8 * kLanes)));
typedef std::int64_t LaneMask __attribute__((vector_size(8 * kLanes)));
// Loads and stores straight from the double arrays of the scratch (no copy through memory).
typedef double LanesInMemory __attribute__((vector_size(8 * kLanes), aligned(8), may_alias));

inline Lanes Load(const double* p)
{
  return *reinterpret_cast<const LanesInMemory*>(p);
}

inline void Store(double* p, Lanes x)
{
  *reinterpret_cast<LanesInMemory*>(p) = x;
}

inline Lanes Broadcast(double x)
{
  return Lanes{} + x;
}

inline Lanes Sqrt(Lanes x)
{
  return (Lanes)_mm256_sqrt_pd((__m256d)x);
}

inline Lanes Max(Lanes a, Lanes b)
{
  return a > b ? a : b;
}

// fdlibm's constants (e_log.c, e_exp.c; Sun Microsystems, freely redistributable).
constexpr double kLn2Hi = 6.93147180369123816490e-01; // low 21 bits 0: k * kLn2Hi is exact
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kLog2e = 1.44269504088896338700e+00;
constexpr double kRoundShift = 6755399441055744.0; // 1.5 * 2^52: x + it rounds x to an integer

// ln x for positive, finite x >= DBL_MIN, as fdlibm's e_log.c (< 1 ulp) without its branches:
// x = 2^k m with m in [sqrt(2)/2, sqrt(2)), then ln m = 2 atanh(f / (2 + f)), f = m - 1.
inline Lanes Log(Lanes x)
{
  const LaneBits u = (LaneBits)x;
  LaneBits high = (u >> 32) + (0x3ff00000 - 0x3fe6a09e);
  // k as a double without an int64 conversion (AVX2 has none): (2^52 + e) - 2^52.
  const Lanes k = (Lanes)(high >> 20 | 0x4330000000000000ull) - (4503599627370496.0 + 1023.0);
  high = (high & 0x000fffff) + 0x3fe6a09e;
  const Lanes m = (Lanes)(high << 32 | (u & 0xffffffffull));
  const Lanes f = m - 1.0, half = 0.5 * f * f, s = f / (2.0 + f), z = s * s, w = z * z;
  const Lanes t1 = w * (3.999999999940941908e-01 +
                         w * (2.222219843214978396e-01 + w * 1.531383769920937332e-01));
  const Lanes t2 = z * (6.666666666666735130e-01 +
                         w * (2.857142874366239149e-01 +
                               w * (1.818357216161805012e-01 + w * 1.479819860511658591e-01)));
  return s * (half + t1 + t2) + k * kLn2Lo - half + f + k * kLn2Hi;
}

// e^x as fdlibm's e_exp.c (< 1 ulp) without its branches, x clamped to [-708, 709] (the
// normal range: callers need no value below DBL_MIN and check for overflow before).
inline Lanes Exp(Lanes x)
{
  x = x < -708.0 ? Broadcast(-708.0) : x;
  x = x > 709.0 ? Broadcast(709.0) : x;
  const Lanes shifted = x * kLog2e + kRoundShift;
  const Lanes k = shifted - kRoundShift;
  const Lanes hi = x - k * kLn2Hi, lo = k * kLn2Lo, r = hi - lo, z = r * r;
  const Lanes c = r -
    z * (1.66666666666666019037e-01 +
          z * (-2.77777777770155933842e-03 +
                z * (6.61375632143793436117e-05 +
                      z * (-1.65339022054652515390e-06 + z * 4.13813679705723846039e-08))));
  const Lanes y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi);
  // 2^k: k (the low bits of `shifted`, two's complement) added to the exponent field.
  const LaneBits k2 = ((LaneBits)shifted - (LaneBits)Broadcast(kRoundShift)) << 52;
  return (Lanes)((LaneBits)y + k2);
}

// Index of (row, col), col <= row, in the 28 packed entries (lower triangle by columns).
constexpr int Packed(int row, int col)
{
  return col * 7 - col * (col - 1) / 2 + (row - col);
}

// out[e] = sum_i m[i * width + e] x_i for e < count (count a multiple of 4), x_i the lanes at
// x + i * L: four entries at a time so that their sums stay in registers.
inline void Accumulate(const double* m, int width, int count, const double* x, int n, Lanes* out)
{
  for (int e0 = 0; e0 < count; e0 += 4)
  {
    Lanes a0 = {}, a1 = {}, a2 = {}, a3 = {};
    for (int i = 0; i < n; ++i)
    {
      const double* row = m + i * width + e0;
      const Lanes xi = Load(x + i * L);
      a0 += row[0] * xi;
      a1 += row[1] * xi;
      a2 += row[2] * xi;
      a3 += row[3] * xi;
    }
    out[e0] = a0, out[e0 + 1] = a1, out[e0 + 2] = a2, out[e0 + 3] = a3;
  }
}

// Solves sum_i w_i row_i row_i^T p = sum_i t_i row_i per lane by Cholesky (as SolveCholesky
// of DTITensorFitData.h); lanes whose pivot falls below the tolerance are marked failed.
void SolveNormalLanes(const LaneScheme& sc, const double* w, const double* t, Lanes* p,
  LaneMask& failed)
{
  Lanes a[28], b[8], inverse[7], y[7];
  Accumulate(sc.outer, 28, 28, w, sc.n, a);
  Accumulate(sc.rows, 8, 8, t, sc.n, b);
  Lanes largest = a[Packed(0, 0)];
  for (int j = 1; j < 7; ++j)
    largest = Max(a[Packed(j, j)], largest);
  failed |= ~(largest > 0.0);
  // a is overwritten by its factor l, column by column.
  for (int j = 0; j < 7; ++j)
  {
    Lanes d = a[Packed(j, j)];
    for (int k = 0; k < j; ++k)
      d -= a[Packed(j, k)] * a[Packed(j, k)];
    const LaneMask bad = ~(d > sc.pivotTolerance * largest);
    failed |= bad;
    const Lanes root = Sqrt(bad ? Broadcast(1.0) : d);
    a[Packed(j, j)] = root;
    inverse[j] = 1.0 / root;
    for (int i = j + 1; i < 7; ++i)
    {
      Lanes x = a[Packed(i, j)];
      for (int k = 0; k < j; ++k)
        x -= a[Packed(i, k)] * a[Packed(j, k)];
      a[Packed(i, j)] = x * inverse[j];
    }
  }
  for (int i = 0; i < 7; ++i)
  {
    Lanes x = b[i];
    for (int k = 0; k < i; ++k)
      x -= a[Packed(i, k)] * y[k];
    y[i] = x * inverse[i];
  }
  for (int i = 6; i >= 0; --i)
  {
    Lanes x = y[i];
    for (int k = i + 1; k < 7; ++k)
      x -= a[Packed(k, i)] * p[k];
    p[i] = x * inverse[i];
    failed |= ~(p[i] - p[i] == 0.0); // NaN or inf
  }
}

// The log of the model, rows . p, per volume into f; their largest per lane into top.
void LogModel(const LaneScheme& sc, const Lanes* p, double* f, Lanes& top)
{
  top = Broadcast(-DBL_MAX);
  for (int i = 0; i < sc.n; ++i)
  {
    const double* row = sc.rows + 8 * i;
    Lanes x = row[0] * p[0];
    for (int k = 1; k < 7; ++k)
      x += row[k] * p[k];
    Store(f + i * L, x);
    top = Max(x, top);
  }
}

// Reads the signals, marks lanes with an unusable one (<= 0, NaN, inf), takes the logs; the
// largest signal per lane into top.
void ReadSignals(const LaneScheme& sc, const double* const* signals, LaneScratch& ws,
  LaneMask& failed, Lanes& top)
{
  top = Broadcast(0.0);
  for (int i = 0; i < sc.n; ++i)
  {
    const int k = sc.kept[i];
    Lanes x = { signals[0][k], signals[1][k], signals[2][k], signals[3][k] };
    Store(ws.s + i * L, x);
    const LaneMask usable = (x > 0.0) & (x <= DBL_MAX);
    failed |= ~usable;
    top = Max(x, top);
    x = x < DBL_MIN ? Broadcast(DBL_MIN) : x;
    Store(ws.y + i * L, Log(usable ? x : Broadcast(1.0)));
  }
}

// Weights w (floored at DBL_MIN) and w times the log signal, then the weighted solve.
template <typename Weight>
void WeightedFit(const LaneScheme& sc, LaneScratch& ws, Weight weight, Lanes* p, LaneMask& failed)
{
  for (int i = 0; i < sc.n; ++i)
  {
    const Lanes w = Max(weight(i), Broadcast(DBL_MIN));
    Store(ws.w + i * L, w);
    Store(ws.t + i * L, w * Load(ws.y + i * L));
  }
  SolveNormalLanes(sc, ws.w, ws.t, p, failed);
}

// S0 and the residual of the fit p; lanes whose model or S0 is out of range fail.
void Finish(const LaneScheme& sc, LaneScratch& ws, LaneResults& out, const Lanes* p,
  LaneMask& failed)
{
  Lanes top, sum = {};
  LogModel(sc, p, ws.f, top);
  for (int i = 0; i < sc.n; ++i)
  {
    const Lanes e = Exp(Load(ws.f + i * L)) - Load(ws.s + i * L);
    sum += e * e;
  }
  // exp(709) overflows (NaN fails too); S0 outside [e^-700, e^700]: the one-voxel fit says.
  failed |= ~((top < 700.0) & (p[6] < 700.0) & (p[6] > -700.0));
  const Lanes s0 = Exp(p[6]);
  const Lanes residual = Sqrt(sum / static_cast<double>(sc.n)) / s0;
  for (int k = 0; k < 7; ++k)
    Store(out.p[k], p[k]);
  Store(out.s0, s0);
  Store(out.residual, residual);
  for (int v = 0; v < L; ++v)
    out.done[v] = failed[v] == 0 ? 1 : 0;
}

void FitLanes(const LaneScheme& sc, const double* const* signals, LaneScratch& ws,
  LaneResults& out)
{
  LaneMask failed = {};
  Lanes top, p[8];
  ReadSignals(sc, signals, ws, failed, top);
  if (sc.method == 2)
  {
    // IWLS (MRtrix3 dwi2tensor): first weighted by the measured S^2, divided by the largest.
    WeightedFit(sc, ws,
      [&](int i) {
        const Lanes r = Load(ws.s + i * L) / top;
        return r * r;
      },
      p, failed);
  }
  else
  {
    Accumulate(sc.pinv, 8, 8, ws.y, sc.n, p); // OLS by the pseudo-inverse
  }
  const int reweightings = sc.method == 0 ? 0 : sc.method == 2 ? sc.iterations : 1;
  for (int r = 0; r < reweightings; ++r)
  {
    // Weights S_fit^2 of the last fit, divided by the largest.
    LogModel(sc, p, ws.f, top);
    WeightedFit(sc, ws, [&](int i) { return Exp(2.0 * (Load(ws.f + i * L) - top)); }, p, failed);
  }
  Finish(sc, ws, out, p, failed);
}
} // namespace
} // namespace fit
} // namespace dti
