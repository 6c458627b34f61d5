// DTIStepController.h: the adaptive method's step-size control, on its own.
//
// Step-size control of DOPRI5 (Hairer, Norsett & Wanner, Solving ODEs I, II.4 and IV.2): the PI
// controller h_new = h (1/err)^(0.2 - 0.75 beta) err_old^beta / 0.9, beta = 0.04, err = estimate
// / tolerance; shrink at most 5x, grow at most 10x, no growth right after a rejection. It rejects
// fewer steps than the plain 0.9 (1/err)^(1/5) controller (measured on the ellipse field of
// BenchTracking). The tracker (DTITracker.cxx) keeps the loop: attempt, ask, retry or commit.
#pragma once

#include <algorithm>
#include <cmath>

namespace dti
{
class StepController
{
public:
  /// DOPRI5's err_old = 1e-4 at the start of a fiber's half.
  StepController() : PreviousErrorPowBeta(std::pow(1e-4, -kBeta)) {}

  struct Decision
  {
    bool accept;
    double step; ///< accepted: the next step; rejected: the shorter retry
  };

  /// What to do after an attempt of length `step` whose stages passed, with local error
  /// `error` (mm) against `tolerance` (mm). `canShrink` false accepts whatever the error (the
  /// minimum step, or too many attempts). `rejectedBefore`: this step was already retried.
  Decision Decide(double error, double tolerance, double step, bool canShrink,
    bool rejectedBefore, double minimumStep)
  {
    const double err = error / tolerance;
    const double fac11 = std::pow(err, 0.2 - 0.75 * kBeta);
    if (err > 1.0 && canShrink)
    {
      return { false, std::max(minimumStep, step / std::min(5.0, fac11 / 0.9)) };
    }
    const double fac = std::min(5.0, std::max(0.1, fac11 * this->PreviousErrorPowBeta / 0.9));
    double next = step / fac;
    if (rejectedBefore)
    {
      next = std::min(next, step);
    }
    this->PreviousErrorPowBeta = std::pow(std::max(err, 1e-4), -kBeta);
    return { true, next };
  }

private:
  static constexpr double kBeta = 0.04; ///< weight of the previous error (DOPRI5's default)
  double PreviousErrorPowBeta;          ///< err_old^-beta
};
} // namespace dti
