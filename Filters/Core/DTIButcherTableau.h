// DTIButcherTableau.h: the tracker's integration schemes, each defined once, as data.
//
// An explicit Runge-Kutta scheme is its Butcher tableau. From x with step h and the direction
// k_1 at x, stage i (2..s) samples the field at x + h sum_{j<i} a_ij k_j and gives k_i; the new
// point is x + h sum_j b_j k_j. An embedded pair (Dormand-Prince 5(4)) also estimates the local
// error, h |sum_j e_j k_j|, where k_{s+1} is the direction at the new point (first same as last:
// it is the next step's k_1, so the estimate costs no extra sample). The tracker runs every
// scheme with one loop (DTITracker.cxx, Tracker::Attempt) over one or two fibers at once.
//
// Rows are integer-like weights over a divisor where the coefficients are simple fractions
// (RK4's 1/6 and 1/3 are then exact: h/6 is one rounding), plain coefficients otherwise. How a row
// is applied, in DTITracker.cxx: (h / divisor) times the weighted sum of the k_j with non-zero
// weights, left to right; a row with one term multiplies h by its weight first.
#pragma once

namespace dti
{
namespace scheme
{
/// A row of a tableau: coefficient j is weight[j] / divisor. Unused entries are 0.
struct Row
{
  double weight[7];
  double divisor;
};

/// Forward Euler: one sample a step (order 1).
struct Euler
{
  static constexpr int kStages = 1;
  static constexpr bool kEmbedded = false;
  static constexpr Row kA[1] = { { { 0 }, 1.0 } };
  static constexpr Row kB = { { 1 }, 1.0 };
  static constexpr Row kE = { { 0 }, 1.0 };
};

/// The midpoint method (order 2).
struct Midpoint
{
  static constexpr int kStages = 2;
  static constexpr bool kEmbedded = false;
  static constexpr Row kA[2] = { { { 0 }, 1.0 }, { { 0.5 }, 1.0 } };
  static constexpr Row kB = { { 0, 1 }, 1.0 };
  static constexpr Row kE = { { 0 }, 1.0 };
};

/// The classical Runge-Kutta method (order 4).
struct RungeKutta4
{
  static constexpr int kStages = 4;
  static constexpr bool kEmbedded = false;
  static constexpr Row kA[4] = { { { 0 }, 1.0 }, { { 0.5 }, 1.0 }, { { 0, 0.5 }, 1.0 },
    { { 0, 0, 1 }, 1.0 } };
  static constexpr Row kB = { { 1, 2, 2, 1 }, 6.0 };
  static constexpr Row kE = { { 0 }, 1.0 };
};

/// Dormand & Prince 5(4) (Dormand & Prince 1980; Hairer, Norsett & Wanner, Solving ODEs I,
/// II.5): 6 stages, the new point is the 7th (first same as last); e = b5 - b4.
struct DormandPrince
{
  static constexpr int kStages = 6;
  static constexpr bool kEmbedded = true;
  static constexpr Row kA[6] = {
    { { 0 }, 1.0 },
    { { 1.0 / 5.0 }, 1.0 },
    { { 3.0 / 40.0, 9.0 / 40.0 }, 1.0 },
    { { 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0 }, 1.0 },
    { { 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0 }, 1.0 },
    { { 9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0 },
      1.0 },
  };
  static constexpr Row kB = { { 35.0 / 384.0, 0, 500.0 / 1113.0, 125.0 / 192.0,
                                -2187.0 / 6784.0, 11.0 / 84.0 },
    1.0 };
  static constexpr Row kE = { { 71.0 / 57600.0, 0, -71.0 / 16695.0, 71.0 / 1920.0,
                                -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0 },
    1.0 };
};
} // namespace scheme
} // namespace dti
