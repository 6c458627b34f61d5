// DTITrackerSteps.h: how the tracker steps (private to DTITracker.cxx, which includes it once:
// member templates of Tracker<Field>, instantiated there for both fields).
//
// One loop runs every scheme of DTIButcherTableau.h (Attempt), for one fiber half or for the two
// halves of a fiber at once (their samples interleaved by Evaluate2, so that the processor
// overlaps the two dependency chains; the same bits as one after the other,
// TestTrackingTogether.cxx); fixed steps commit or end the half, the adaptive method asks
// StepController (DTIStepController.h) and retries.
#pragma once

#include "DTIButcherTableau.h"
#include "DTITrackerState.h"

#include <algorithm>
#include <cmath>

namespace dti
{
namespace
{
// sum_j w_j k(j) over j < n with w_j != 0, left to right (the form the old per-scheme code had,
// so that the weights' order is the tableau's).
template <class K>
Vector3 WeightedSum(const scheme::Row& row, int n, const K& k)
{
  Vector3 sum = Vector3::Zero();
  bool first = true;
  for (int j = 0; j < n; ++j)
  {
    if (row.weight[j] != 0.0)
    {
      sum = first ? Vector3(row.weight[j] * k(j)) : Vector3(sum + row.weight[j] * k(j));
      first = false;
    }
  }
  return sum;
}

// x + h sum_j a_j k_j for one tableau row: (h / divisor) times the weighted sum; a row with one
// term multiplies h by its weight first (x + (h a) k).
template <class K>
Vector3 Advance(const Vector3& x, double h, const scheme::Row& row, int n, const K& k)
{
  int terms = 0, last = 0;
  for (int j = 0; j < n; ++j)
  {
    if (row.weight[j] != 0.0)
    {
      ++terms;
      last = j;
    }
  }
  const double scale = row.divisor == 1.0 ? h : h / row.divisor;
  if (terms == 1)
  {
    return x + (scale * row.weight[last]) * k(last);
  }
  return x + scale * WeightedSum(row, n, k);
}
} // namespace

template <class Field>
template <int L>
bool Tracker<Field>::EvaluateLanes(
  const Vector3* x, const Vector3* reference, Probe* const* out, Termination& failed) const
{
  if constexpr (L == 1)
  {
    failed = this->Evaluate(x[0], reference[0], *out[0]);
    return failed == Termination::None;
  }
  else
  {
    return this->Evaluate2(x[0], reference[0], *out[0], x[1], reference[1], *out[1]);
  }
}

// One attempt of `Scheme` (DTIButcherTableau.h) for L fibers at once, lane l from half[l]->x
// with step h[l]: the new points, their probes and (embedded schemes) the local error
// estimates. Every stage samples the L lanes together (EvaluateLanes: Evaluate2 for two), with
// the same arithmetic per lane as alone. False when a stage or a new point fails a test; for one
// lane `failed` says which test, for two the caller redoes the step lane by lane.
template <class Field>
template <class Scheme, int L>
bool Tracker<Field>::Attempt(Half* const* half, const double* h, Vector3* x1, Probe* next,
  double* error, Termination& failed) const
{
  constexpr int S = Scheme::kStages;
  Probe stage[L][S]; // k_2 .. k_S (stage[l][i - 1] is k_{i+1})
  Vector3 x[L], reference[L];
  for (int l = 0; l < L; ++l)
  {
    reference[l] = half[l]->k1.dir; // every stage is signed against the step's start
  }
  // Unrolled (S <= 6): every row's weights are then constants and its zero terms vanish; a
  // loop over a runtime row index cost the adaptive method ~10% (measured with BenchTracking).
#pragma GCC unroll 8
  for (int i = 1; i < S; ++i)
  {
    Probe* out[L];
    for (int l = 0; l < L; ++l)
    {
      const auto k = [&](int j) -> const Vector3& {
        return j == 0 ? half[l]->k1.dir : stage[l][j - 1].dir;
      };
      x[l] = Advance(half[l]->x, h[l], Scheme::kA[i], i, k);
      out[l] = &stage[l][i - 1];
    }
    if (!this->EvaluateLanes<L>(x, reference, out, failed))
    {
      return false;
    }
  }
  Probe* out[L];
  for (int l = 0; l < L; ++l)
  {
    const auto k = [&](int j) -> const Vector3& {
      return j == 0 ? half[l]->k1.dir : stage[l][j - 1].dir;
    };
    x1[l] = Advance(half[l]->x, h[l], Scheme::kB, S, k);
    out[l] = &next[l];
  }
  if (!this->EvaluateLanes<L>(x1, reference, out, failed))
  {
    return false;
  }
  if constexpr (Scheme::kEmbedded)
  {
    for (int l = 0; l < L; ++l)
    {
      // k_{S+1} is the new point's direction (first same as last).
      const auto k = [&](int j) -> const Vector3& {
        return j == 0 ? half[l]->k1.dir : j == S ? next[l].dir : stage[l][j - 1].dir;
      };
      error[l] = h[l] * WeightedSum(Scheme::kE, S + 1, k).norm();
    }
  }
  return true;
}

// One step of a fixed-step scheme of length `step` (at most `remaining`), or why the half ends.
template <class Field>
template <class Scheme>
Termination Tracker<Field>::FixedStep(Half& half, double step, double remaining) const
{
  Half* lanes[1] = { &half };
  const double h[1] = { step };
  Vector3 x1[1];
  Probe next[1];
  double error[1];
  Termination failed = Termination::None;
  if (!this->Attempt<Scheme, 1>(lanes, h, x1, next, error, failed))
  {
    return failed;
  }
  this->Commit(half, step, remaining, x1[0], next[0]);
  return Termination::None;
}

// The adaptive method's bookkeeping around StepController (DTIStepController.h) after an
// attempt whose stages passed. Returns true (accepted; half.h is the next step) or false (step is
// the shorter retry).
template <class Field>
bool Tracker<Field>::Control(Half& half, double& step, double remaining, double error,
  bool canShrink, bool& rejectedBefore) const
{
  const TrackingParameters& P = this->P;
  const StepController::Decision d =
    half.controller.Decide(error, P.tolerance, step, canShrink, rejectedBefore, P.minimumStepSize);
  if (!d.accept)
  {
    step = d.step;
    ++half.rejected;
    rejectedBefore = true;
    return false;
  }
  half.errorSum += error;
  half.errorMax = std::max(half.errorMax, error);
  // A step shortened by MaximumLength says nothing about the next one: keep h.
  if (step >= half.h * (1.0 - 1e-12) || step < remaining * (1.0 - 1e-12))
  {
    half.h = std::min(std::max(d.step, P.minimumStepSize), P.maximumStepSize);
  }
  return true;
}

// The adaptive method's step from `step`, attempt number `attempt`: retries with shorter steps
// until the stages pass and the error is within tolerance, or the minimum step is reached.
template <class Field>
Termination Tracker<Field>::AdaptiveStep(
  Half& half, double step, int attempt, bool rejectedBefore, double remaining) const
{
  const TrackingParameters& P = this->P;
  Half* lanes[1] = { &half };
  Vector3 x1[1];
  Probe next[1];
  for (;; ++attempt)
  {
    double error[1] = { 0.0 };
    const double h[1] = { step };
    Termination failed = Termination::None;
    const bool passed =
      this->Attempt<scheme::DormandPrince, 1>(lanes, h, x1, next, error, failed);
    const bool canShrink = step > P.minimumStepSize * (1.0 + 1e-12) && attempt < 200;
    if (!passed)
    {
      if (!canShrink)
        return failed;
      step = std::max(P.minimumStepSize, 0.25 * step);
      ++half.rejected;
      rejectedBefore = true;
      continue;
    }
    if (this->Control(half, step, remaining, error[0], canShrink, rejectedBefore))
      break;
  }
  this->Commit(half, step, remaining, x1[0], next[0]);
  return Termination::None;
}

// An accepted step: move, count, record.
template <class Field>
void Tracker<Field>::Commit(
  Half& half, double step, double remaining, const Vector3& x1, const Probe& next) const
{
  half.t = step >= remaining ? this->P.maximumLength : half.t + step;
  half.length = half.t;
  if (half.walk)
  {
    half.walk->Add(this->AsStored(half.x), this->AsStored(x1));
  }
  half.x = x1;
  ++half.steps;
  this->Record(half.x, half.t, next, *half.out);
  half.k1 = next;
}

// One accepted step of any method, or why the half ends.
template <class Field>
Termination Tracker<Field>::Step(Half& half) const
{
  const TrackingParameters& P = this->P;
  if (half.walk && half.walk->Excluded())
  {
    return Termination::ExcludeRegion; // the fiber is rejected: no use tracing on
  }
  const double remaining = P.maximumLength - half.t;
  if (remaining <= 1e-12 * std::max(1.0, P.maximumLength))
  {
    return Termination::MaximumLength;
  }
  if (half.steps >= P.maximumSteps)
  {
    return Termination::MaximumSteps;
  }
  const double step = std::min(half.h, remaining); // the last may end at MaximumLength
  switch (P.integrator)
  {
    case Integrator::Euler:
      return this->FixedStep<scheme::Euler>(half, step, remaining);
    case Integrator::RungeKutta2:
      return this->FixedStep<scheme::Midpoint>(half, step, remaining);
    case Integrator::RungeKutta4:
      return this->FixedStep<scheme::RungeKutta4>(half, step, remaining);
    case Integrator::RungeKutta45:
      break;
  }
  return this->AdaptiveStep(half, step, 0, false, remaining);
}

template <class Field>
Termination Tracker<Field>::TraceHalf(Half& half) const
{
  for (;;)
  {
    const Termination reason = this->Step(half);
    if (reason != Termination::None)
    {
      return reason;
    }
  }
}

// Both halves, one step of each at once, while both take full steps (h < remaining); the rest
// per half. Fixed steps: at the first step that fails for either half, both halves stop here
// (ends a, b stay None) and TraceHalf finishes each alone, redoing that step exactly. Adaptive:
// a half whose attempt is rejected continues that step alone (AdaptiveStep from the shorter
// retry, as it would alone); if a stage fails, both redo the step alone; a half that ends
// there stops the pair (its end is set).
template <class Field>
template <class Scheme>
void Tracker<Field>::TraceHalvesTogether(Half& a, Half& b, Termination& endA, Termination& endB) const
{
  const TrackingParameters& P = this->P;
  const double lengthSlack = 1e-12 * std::max(1.0, P.maximumLength);
  Half* lanes[2] = { &a, &b };
  Vector3 x1[2];
  Probe next[2];
  for (;;)
  {
    if (a.walk && a.walk->Excluded())
    {
      return; // Step ends both halves
    }
    // Step's own tests, in its order, and full steps only.
    const double remaining[2] = { P.maximumLength - a.t, P.maximumLength - b.t };
    if (!(remaining[0] > lengthSlack) || !(remaining[1] > lengthSlack) ||
      a.steps >= P.maximumSteps || b.steps >= P.maximumSteps || !(a.h < remaining[0]) ||
      !(b.h < remaining[1]))
    {
      return;
    }
    const double h[2] = { a.h, b.h };
    double error[2] = { 0.0, 0.0 };
    Termination unused = Termination::None;
    const bool passed = this->Attempt<Scheme, 2>(lanes, h, x1, next, error, unused);
    if constexpr (!Scheme::kEmbedded)
    {
      if (!passed)
        return;
      this->Commit(a, h[0], remaining[0], x1[0], next[0]);
      this->Commit(b, h[1], remaining[1], x1[1], next[1]);
    }
    else
    {
      if (!passed)
      {
        endA = this->AdaptiveStep(a, a.h, 0, false, remaining[0]);
        endB = this->AdaptiveStep(b, b.h, 0, false, remaining[1]);
        if (endA != Termination::None || endB != Termination::None)
          return;
        continue;
      }
      for (int lane = 0; lane < 2; ++lane)
      {
        Half& half = *lanes[lane];
        double step = half.h;
        const bool canShrink = step > P.minimumStepSize * (1.0 + 1e-12);
        bool rejectedBefore = false;
        if (this->Control(half, step, remaining[lane], error[lane], canShrink, rejectedBefore))
          this->Commit(half, step, remaining[lane], x1[lane], next[lane]);
        else
          (lane == 0 ? endA : endB) = this->AdaptiveStep(half, step, 1, true, remaining[lane]);
      }
      if (endA != Termination::None || endB != Termination::None)
        return;
    }
  }
}
// Both halves of a fiber: together while they can (TraceHalvesTogether, for the scheme in use),
// then each alone to its end.
template <class Field>
void Tracker<Field>::TraceBoth(
  Half& back, Half& front, Termination& backEnd, Termination& frontEnd) const
{
  Termination endBack = Termination::None, endFront = Termination::None;
  switch (this->P.integrator)
  {
    case Integrator::Euler:
      this->TraceHalvesTogether<scheme::Euler>(back, front, endBack, endFront);
      break;
    case Integrator::RungeKutta2:
      this->TraceHalvesTogether<scheme::Midpoint>(back, front, endBack, endFront);
      break;
    case Integrator::RungeKutta4:
      this->TraceHalvesTogether<scheme::RungeKutta4>(back, front, endBack, endFront);
      break;
    case Integrator::RungeKutta45:
      this->TraceHalvesTogether<scheme::DormandPrince>(back, front, endBack, endFront);
      break;
  }
  backEnd = endBack != Termination::None ? endBack : this->TraceHalf(back);
  frontEnd = endFront != Termination::None ? endFront : this->TraceHalf(front);
}
} // namespace dti
