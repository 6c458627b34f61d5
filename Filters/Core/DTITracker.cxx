// DTITracker.cxx: the integrators and stopping tests of DTITracker.h, instantiated for the two
// fields of DTITensorField.h.
#include "DTITracker.h"

#include "DTIMeasures.h"

#include "DTIPrincipalDirection.h"
#include "DTITensorField.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace dti
{
const char* TerminationName(Termination reason)
{
  switch (reason)
  {
    case Termination::Seed:
      return "Seed";
    case Termination::LowAnisotropy:
      return "LowAnisotropy";
    case Termination::HighCurvature:
      return "HighCurvature";
    case Termination::MaximumLength:
      return "MaximumLength";
    case Termination::MaximumSteps:
      return "MaximumSteps";
    case Termination::LeftVolume:
      return "LeftVolume";
    case Termination::LeftMask:
      return "LeftMask";
    case Termination::InvalidTensor:
      return "InvalidTensor";
    case Termination::UndefinedDirection:
      return "UndefinedDirection";
    case Termination::None:
      break;
  }
  return "None";
}

void FiberBuffer::Clear()
{
  this->Truncate(0);
  this->forward.Truncate(0);
}

void FiberColumns::Truncate(std::size_t n)
{
  this->points.resize(std::min(this->points.size(), 3 * n));
  this->arcLength.resize(std::min(this->arcLength.size(), n));
  this->tensors.resize(std::min(this->tensors.size(), 6 * n));
  this->fa.resize(std::min(this->fa.size(), n));
}

namespace
{
// Reverses the order of the blocks of `width` values in [first, last) blocks of v.
void ReverseBlocks(std::vector<double>& v, std::size_t first, std::size_t last, int width)
{
  if (v.size() < last * width)
  {
    return;
  }
  for (std::size_t a = first, b = last; a + 1 < b; ++a, --b)
  {
    std::swap_ranges(v.begin() + a * width, v.begin() + (a + 1) * width, v.begin() + (b - 1) * width);
  }
}

// Dormand-Prince 5(4) tableau (Dormand & Prince 1980); the 7th stage is the new point.
constexpr double kA21 = 1.0 / 5.0;
constexpr double kA31 = 3.0 / 40.0, kA32 = 9.0 / 40.0;
constexpr double kA41 = 44.0 / 45.0, kA42 = -56.0 / 15.0, kA43 = 32.0 / 9.0;
constexpr double kA51 = 19372.0 / 6561.0, kA52 = -25360.0 / 2187.0, kA53 = 64448.0 / 6561.0,
                 kA54 = -212.0 / 729.0;
constexpr double kA61 = 9017.0 / 3168.0, kA62 = -355.0 / 33.0, kA63 = 46732.0 / 5247.0,
                 kA64 = 49.0 / 176.0, kA65 = -5103.0 / 18656.0;
constexpr double kB1 = 35.0 / 384.0, kB3 = 500.0 / 1113.0, kB4 = 125.0 / 192.0,
                 kB5 = -2187.0 / 6784.0, kB6 = 11.0 / 84.0;
// Fifth- minus fourth-order weights: the local error estimate.
// The PI step-size controller's weight of the previous error (DOPRI5's default).
constexpr double kBeta = 0.04;
constexpr double kE1 = 71.0 / 57600.0, kE3 = -71.0 / 16695.0, kE4 = 71.0 / 1920.0,
                 kE5 = -17253.0 / 339200.0, kE6 = 22.0 / 525.0, kE7 = -1.0 / 40.0;
} // namespace

template <class Field>
struct Tracker<Field>::Probe
{
  double t[6];
  Vector3 dir = Vector3::UnitX();
  double fa = 0.0;
};

// One half of a fiber: where it is, its last probe, what it has done, where its points go.
template <class Field>
struct Tracker<Field>::Half
{
  Vector3 x = Vector3::Zero();
  Probe k1;
  double h = 0.0;          ///< the next step (the adaptive method changes it)
  double t = 0.0;          ///< arc length so far
  FiberColumns* out = nullptr;
  double previousErrorPowBeta = 0.0; ///< err_old^-beta of the adaptive method's PI controller
  double length = 0.0;
  long steps = 0;
  long rejected = 0;
  double errorSum = 0.0;
  double errorMax = 0.0;
};

template <class Field>
Tracker<Field>::Tracker(const Field& field, const TrackingParameters& parameters)
  : F(field)
  , P(parameters)
{
  // The measures' rule for rounding (DTIMeasures.h) is the floor of the user's tolerance: an
  // eigenvalue of -1e-20 next to 1e-3 is a zero, not an invalid tensor, even at tolerance 0.
  this->P.negativeTolerance =
    std::max(parameters.negativeTolerance, kEigenvalueZeroUlps * DBL_EPSILON);
  const double angle = std::min(std::max(parameters.maximumAngle, 0.0), 90.0);
  this->CosMaximumAngle = angle >= 90.0 ? -1.0 : std::cos(angle * (3.14159265358979323846 / 180.0));
}

namespace
{
Termination SampleTermination(SampleStatus status)
{
  switch (status)
  {
    case SampleStatus::Ok:
      break;
    case SampleStatus::Outside:
      return Termination::LeftVolume;
    case SampleStatus::Invalid:
      return Termination::InvalidTensor;
    case SampleStatus::OutsideMask:
      return Termination::LeftMask;
  }
  return Termination::None;
}
} // namespace

template <class Field>
Termination Tracker<Field>::Classify(
  const PrincipalDirection& pd, const Vector3& reference, Probe& out) const
{
  if (!pd.finite ||
    pd.l3 < -this->P.negativeTolerance * std::max(std::abs(pd.l1), std::abs(pd.l3)))
  {
    return Termination::InvalidTensor;
  }
  const double measure = this->P.measure == AnisotropyMeasure::FA ? pd.fa : pd.cl;
  if (!(measure >= this->P.threshold))
  {
    return Termination::LowAnisotropy;
  }
  if (!pd.e1Defined)
  {
    return Termination::UndefinedDirection;
  }
  out.fa = pd.fa;
  const double c = pd.e1.dot(reference);
  out.dir = c < 0.0 ? Vector3(-pd.e1) : pd.e1;
  if (!(std::abs(c) >= this->CosMaximumAngle))
  {
    return Termination::HighCurvature;
  }
  return Termination::None;
}

template <class Field>
Termination Tracker<Field>::Evaluate(const Vector3& x, const Vector3& reference, Probe& out) const
{
  const Termination sampled = SampleTermination(this->F.Sample(x, out.t));
  if (sampled != Termination::None)
  {
    return sampled;
  }
  PrincipalDirection pd;
  ComputePrincipalDirection(out.t, pd);
  return this->Classify(pd, reference, out);
}

template <class Field>
bool Tracker<Field>::Evaluate2(const Vector3& xa, const Vector3& ra, Probe& a, const Vector3& xb,
  const Vector3& rb, Probe& b) const
{
  SampleStatus sa, sb;
  this->F.Sample2(xa, a.t, sa, xb, b.t, sb);
  if (sa != SampleStatus::Ok || sb != SampleStatus::Ok)
  {
    return false;
  }
  PrincipalDirection pa, pb;
  ComputePrincipalDirections2(a.t, b.t, pa, pb);
  const Termination fa = this->Classify(pa, ra, a);
  const Termination fb = this->Classify(pb, rb, b);
  return fa == Termination::None && fb == Termination::None;
}

template <class Field>
void Tracker<Field>::Record(const Vector3& x, double arc, const Probe& p, FiberColumns& b) const
{
  b.points.push_back(x[0]);
  b.points.push_back(x[1]);
  b.points.push_back(x[2]);
  b.arcLength.push_back(arc);
  if (this->P.recordTensors)
  {
    b.tensors.insert(b.tensors.end(), p.t, p.t + 6);
  }
  if (this->P.recordFA)
  {
    b.fa.push_back(p.fa);
  }
}

// One step of a fixed-step method from half.x, half.k1 with step half.h (caller: h < the
// remaining length). Returns false, with the failed test, if a stage or the new point fails.
template <class Field>
bool Tracker<Field>::FixedStep(const Half& half, Vector3& x1, Probe& next, Termination& failed) const
{
  const Vector3& x = half.x;
  const Vector3& d1 = half.k1.dir;
  const double step = half.h;
  Probe k2, k3, k4;
  failed = Termination::None;
  switch (this->P.integrator)
  {
    case Integrator::Euler:
      x1 = x + step * d1;
      failed = this->Evaluate(x1, d1, next);
      break;
    case Integrator::RungeKutta2:
      if ((failed = this->Evaluate(x + (0.5 * step) * d1, d1, k2)) != Termination::None)
        break;
      x1 = x + step * k2.dir;
      failed = this->Evaluate(x1, d1, next);
      break;
    default:
      if ((failed = this->Evaluate(x + (0.5 * step) * d1, d1, k2)) != Termination::None)
        break;
      if ((failed = this->Evaluate(x + (0.5 * step) * k2.dir, d1, k3)) != Termination::None)
        break;
      if ((failed = this->Evaluate(x + step * k3.dir, d1, k4)) != Termination::None)
        break;
      x1 = x + (step / 6.0) * (d1 + 2.0 * (k2.dir + k3.dir) + k4.dir);
      failed = this->Evaluate(x1, d1, next);
      break;
  }
  return failed == Termination::None;
}

// FixedStep of two halves at once, stage by stage through Evaluate2 (the same arithmetic per
// half). False if any stage of either half fails: the caller then redoes the step per half.
template <class Field>
bool Tracker<Field>::FixedStep2(const Half& a, const Half& b, Vector3& x1a, Probe& na,
  Vector3& x1b, Probe& nb) const
{
  const Vector3 &xa = a.x, &xb = b.x;
  const Vector3 &da = a.k1.dir, &db = b.k1.dir;
  const double ha = a.h, hb = b.h;
  Probe a2, a3, a4, b2, b3, b4;
  switch (this->P.integrator)
  {
    case Integrator::Euler:
      x1a = xa + ha * da;
      x1b = xb + hb * db;
      return this->Evaluate2(x1a, da, na, x1b, db, nb);
    case Integrator::RungeKutta2:
      if (!this->Evaluate2(xa + (0.5 * ha) * da, da, a2, xb + (0.5 * hb) * db, db, b2))
        return false;
      x1a = xa + ha * a2.dir;
      x1b = xb + hb * b2.dir;
      return this->Evaluate2(x1a, da, na, x1b, db, nb);
    default:
      if (!this->Evaluate2(xa + (0.5 * ha) * da, da, a2, xb + (0.5 * hb) * db, db, b2))
        return false;
      if (!this->Evaluate2(xa + (0.5 * ha) * a2.dir, da, a3, xb + (0.5 * hb) * b2.dir, db, b3))
        return false;
      if (!this->Evaluate2(xa + ha * a3.dir, da, a4, xb + hb * b3.dir, db, b4))
        return false;
      x1a = xa + (ha / 6.0) * (da + 2.0 * (a2.dir + a3.dir) + a4.dir);
      x1b = xb + (hb / 6.0) * (db + 2.0 * (b2.dir + b3.dir) + b4.dir);
      return this->Evaluate2(x1a, da, na, x1b, db, nb);
  }
}

// One Dormand-Prince attempt of length `step` from half.x: the new point, its probe and the
// local error estimate (the distance between the 5th- and the embedded 4th-order solutions).
template <class Field>
Termination Tracker<Field>::DormandPrince(
  const Half& half, double step, Vector3& x1, Probe& next, double& error) const
{
  const Vector3& x = half.x;
  const Vector3& d1 = half.k1.dir;
  Probe k2, k3, k4, k5, k6;
  Termination failed = this->Evaluate(x + (step * kA21) * d1, d1, k2);
  if (failed == Termination::None)
    failed = this->Evaluate(x + step * (kA31 * d1 + kA32 * k2.dir), d1, k3);
  if (failed == Termination::None)
    failed = this->Evaluate(x + step * (kA41 * d1 + kA42 * k2.dir + kA43 * k3.dir), d1, k4);
  if (failed == Termination::None)
    failed = this->Evaluate(
      x + step * (kA51 * d1 + kA52 * k2.dir + kA53 * k3.dir + kA54 * k4.dir), d1, k5);
  if (failed == Termination::None)
    failed = this->Evaluate(x +
        step * (kA61 * d1 + kA62 * k2.dir + kA63 * k3.dir + kA64 * k4.dir + kA65 * k5.dir),
      d1, k6);
  if (failed == Termination::None)
  {
    x1 = x + step * (kB1 * d1 + kB3 * k3.dir + kB4 * k4.dir + kB5 * k5.dir + kB6 * k6.dir);
    failed = this->Evaluate(x1, d1, next);
  }
  if (failed == Termination::None)
  {
    error = step *
      (kE1 * d1 + kE3 * k3.dir + kE4 * k4.dir + kE5 * k5.dir + kE6 * k6.dir + kE7 * next.dir)
        .norm();
  }
  return failed;
}

// DormandPrince of two halves at once (Evaluate2: the same arithmetic per half). False if a
// stage of either half fails.
template <class Field>
bool Tracker<Field>::DormandPrince2(const Half& a, const Half& b, Vector3& x1a, Probe& na,
  double& ea, Vector3& x1b, Probe& nb, double& eb) const
{
  const Vector3 &xa = a.x, &xb = b.x;
  const Vector3 &da = a.k1.dir, &db = b.k1.dir;
  const double ha = a.h, hb = b.h;
  Probe a2, a3, a4, a5, a6, b2, b3, b4, b5, b6;
  if (!this->Evaluate2(xa + (ha * kA21) * da, da, a2, xb + (hb * kA21) * db, db, b2))
    return false;
  if (!this->Evaluate2(xa + ha * (kA31 * da + kA32 * a2.dir), da, a3,
        xb + hb * (kA31 * db + kA32 * b2.dir), db, b3))
    return false;
  if (!this->Evaluate2(xa + ha * (kA41 * da + kA42 * a2.dir + kA43 * a3.dir), da, a4,
        xb + hb * (kA41 * db + kA42 * b2.dir + kA43 * b3.dir), db, b4))
    return false;
  if (!this->Evaluate2(
        xa + ha * (kA51 * da + kA52 * a2.dir + kA53 * a3.dir + kA54 * a4.dir), da, a5,
        xb + hb * (kA51 * db + kA52 * b2.dir + kA53 * b3.dir + kA54 * b4.dir), db, b5))
    return false;
  if (!this->Evaluate2(xa +
          ha * (kA61 * da + kA62 * a2.dir + kA63 * a3.dir + kA64 * a4.dir + kA65 * a5.dir),
        da, a6,
        xb + hb * (kA61 * db + kA62 * b2.dir + kA63 * b3.dir + kA64 * b4.dir + kA65 * b5.dir),
        db, b6))
    return false;
  x1a = xa + ha * (kB1 * da + kB3 * a3.dir + kB4 * a4.dir + kB5 * a5.dir + kB6 * a6.dir);
  x1b = xb + hb * (kB1 * db + kB3 * b3.dir + kB4 * b4.dir + kB5 * b5.dir + kB6 * b6.dir);
  if (!this->Evaluate2(x1a, da, na, x1b, db, nb))
    return false;
  ea = ha *
    (kE1 * da + kE3 * a3.dir + kE4 * a4.dir + kE5 * a5.dir + kE6 * a6.dir + kE7 * na.dir).norm();
  eb = hb *
    (kE1 * db + kE3 * b3.dir + kE4 * b4.dir + kE5 * b5.dir + kE6 * b6.dir + kE7 * nb.dir).norm();
  return true;
}

// The step-size controller after an attempt whose stages passed. Step-size control of DOPRI5
// (Hairer, Norsett & Wanner, Solving ODEs I, II.4 and IV.2): the PI controller
// h_new = h (1/err)^(0.2 - 0.75 beta) err_old^beta / 0.9, beta = 0.04, err = estimate /
// tolerance; shrink at most 5x, grow at most 10x, no growth right after a rejection. It
// rejects fewer steps than the plain 0.9 (1/err)^(1/5) controller (measured on the ellipse
// field of BenchTracking). Returns true (accepted; half.h is the next step) or false (step is
// the shorter retry).
template <class Field>
bool Tracker<Field>::Control(Half& half, double& step, double remaining, double error,
  bool canShrink, bool& rejectedBefore) const
{
  const TrackingParameters& P = this->P;
  const double err = error / P.tolerance;
  const double fac11 = std::pow(err, 0.2 - 0.75 * kBeta);
  if (err > 1.0 && canShrink)
  {
    step = std::max(P.minimumStepSize, step / std::min(5.0, fac11 / 0.9));
    ++half.rejected;
    rejectedBefore = true;
    return false;
  }
  half.errorSum += error;
  half.errorMax = std::max(half.errorMax, error);
  const double fac = std::min(5.0, std::max(0.1, fac11 * half.previousErrorPowBeta / 0.9));
  double nextStep = step / fac;
  if (rejectedBefore)
    nextStep = std::min(nextStep, step);
  half.previousErrorPowBeta = std::pow(std::max(err, 1e-4), -kBeta);
  // A step shortened by MaximumLength says nothing about the next one: keep h.
  if (step >= half.h * (1.0 - 1e-12) || step < remaining * (1.0 - 1e-12))
  {
    half.h = std::min(std::max(nextStep, P.minimumStepSize), P.maximumStepSize);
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
  Vector3 x1;
  Probe next;
  Termination failed = Termination::None;
  for (;; ++attempt)
  {
    double error = 0.0;
    failed = this->DormandPrince(half, step, x1, next, error);
    const bool canShrink = step > P.minimumStepSize * (1.0 + 1e-12) && attempt < 200;
    if (failed != Termination::None)
    {
      if (!canShrink)
        return failed;
      step = std::max(P.minimumStepSize, 0.25 * step);
      ++half.rejected;
      rejectedBefore = true;
      continue;
    }
    if (this->Control(half, step, remaining, error, canShrink, rejectedBefore))
      break;
  }
  this->Commit(half, step, remaining, x1, next);
  return Termination::None;
}

// An accepted step: move, count, record.
template <class Field>
void Tracker<Field>::Commit(
  Half& half, double step, double remaining, const Vector3& x1, const Probe& next) const
{
  half.t = step >= remaining ? this->P.maximumLength : half.t + step;
  half.length = half.t;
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
  const double remaining = P.maximumLength - half.t;
  if (remaining <= 1e-12 * std::max(1.0, P.maximumLength))
  {
    return Termination::MaximumLength;
  }
  if (half.steps >= P.maximumSteps)
  {
    return Termination::MaximumSteps;
  }
  const double step = std::min(half.h, remaining);
  if (P.integrator == Integrator::RungeKutta45)
  {
    return this->AdaptiveStep(half, step, 0, false, remaining);
  }
  Vector3 x1;
  Probe next;
  Termination failed;
  const double full = half.h;
  half.h = step; // the last step may be shortened to end at MaximumLength
  this->FixedStep(half, x1, next, failed);
  half.h = full;
  if (failed != Termination::None)
  {
    return failed;
  }
  this->Commit(half, step, remaining, x1, next);
  return Termination::None;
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
void Tracker<Field>::TraceHalvesTogether(Half& a, Half& b, Termination& endA, Termination& endB) const
{
  const TrackingParameters& P = this->P;
  const double lengthSlack = 1e-12 * std::max(1.0, P.maximumLength);
  const bool adaptive = P.integrator == Integrator::RungeKutta45;
  Vector3 xa, xb;
  Probe na, nb;
  for (;;)
  {
    // Step's own tests, in its order, and full steps only.
    const double remainingA = P.maximumLength - a.t, remainingB = P.maximumLength - b.t;
    if (!(remainingA > lengthSlack) || !(remainingB > lengthSlack) ||
      a.steps >= P.maximumSteps || b.steps >= P.maximumSteps || !(a.h < remainingA) ||
      !(b.h < remainingB))
    {
      return;
    }
    if (!adaptive)
    {
      if (!this->FixedStep2(a, b, xa, na, xb, nb))
        return;
      this->Commit(a, a.h, remainingA, xa, na);
      this->Commit(b, b.h, remainingB, xb, nb);
      continue;
    }
    double ea = 0.0, eb = 0.0;
    if (!this->DormandPrince2(a, b, xa, na, ea, xb, nb, eb))
    {
      endA = this->AdaptiveStep(a, a.h, 0, false, remainingA);
      endB = this->AdaptiveStep(b, b.h, 0, false, remainingB);
      if (endA != Termination::None || endB != Termination::None)
        return;
      continue;
    }
    for (int lane = 0; lane < 2; ++lane)
    {
      Half& half = lane == 0 ? a : b;
      double step = half.h;
      const double remaining = lane == 0 ? remainingA : remainingB;
      const bool canShrink = step > P.minimumStepSize * (1.0 + 1e-12);
      bool rejectedBefore = false;
      if (this->Control(half, step, remaining, lane == 0 ? ea : eb, canShrink, rejectedBefore))
      {
        this->Commit(half, step, remaining, lane == 0 ? xa : xb, lane == 0 ? na : nb);
      }
      else
      {
        (lane == 0 ? endA : endB) = this->AdaptiveStep(half, step, 1, true, remaining);
      }
    }
    if (endA != Termination::None || endB != Termination::None)
      return;
  }
}

template <class Field>
FiberResult Tracker<Field>::Track(const Vector3& seed, FiberBuffer& buffer) const
{
  FiberResult r;
  Probe s;
  // The seed has no previous direction: any sign passes the angle test.
  Termination seedTest = this->Evaluate(seed, Vector3::UnitX(), s);
  if (seedTest == Termination::HighCurvature)
  {
    seedTest = Termination::None;
  }
  if (seedTest != Termination::None)
  {
    r.rejection = seedTest;
    return r;
  }
  // The seed's own e1, with the sign convention of DTIEigenSystem (largest component > 0).
  {
    int k = 0;
    for (int a = 1; a < 3; ++a)
    {
      if (std::abs(s.dir[a]) > std::abs(s.dir[k]))
        k = a;
    }
    if (s.dir[k] < 0.0)
      s.dir = -s.dir;
  }
  const std::size_t first = buffer.PointCount();
  Half back, front;
  for (Half* half : { &back, &front })
  {
    half->x = seed;
    half->k1 = s;
    half->h = this->P.stepSize;
    if (this->P.integrator == Integrator::RungeKutta45)
    {
      half->h = std::min(std::max(half->h, this->P.minimumStepSize), this->P.maximumStepSize);
      half->previousErrorPowBeta = std::pow(1e-4, -kBeta); // DOPRI5's err_old = 1e-4 at the start
    }
  }
  back.k1.dir = -s.dir;
  back.out = &buffer;
  // With both halves, they are traced together (TraceHalvesTogether): the forward half goes to
  // buffer.forward first and follows the backward half when that is complete.
  const bool together = this->P.backward && this->P.forward;
  buffer.forward.Truncate(0);
  front.out = together ? &buffer.forward : &buffer;
  this->Record(seed, 0.0, s, buffer);
  if (together)
  {
    Termination endBack = Termination::None, endFront = Termination::None;
    this->TraceHalvesTogether(back, front, endBack, endFront);
    r.startReason = endBack != Termination::None ? endBack : this->TraceHalf(back);
    r.endReason = endFront != Termination::None ? endFront : this->TraceHalf(front);
  }
  else if (this->P.backward)
  {
    r.startReason = this->TraceHalf(back);
  }
  if (this->P.backward)
  {
    const std::size_t last = buffer.PointCount();
    ReverseBlocks(buffer.points, first, last, 3);
    ReverseBlocks(buffer.arcLength, first, last, 1);
    ReverseBlocks(buffer.tensors, first, last, 6);
    ReverseBlocks(buffer.fa, first, last, 1);
    for (std::size_t i = first; i < last; ++i)
    {
      buffer.arcLength[i] = back.length - buffer.arcLength[i];
    }
  }
  if (this->P.forward)
  {
    const std::size_t start = buffer.PointCount();
    if (together)
    {
      const FiberColumns& f = buffer.forward;
      buffer.points.insert(buffer.points.end(), f.points.begin(), f.points.end());
      buffer.arcLength.insert(buffer.arcLength.end(), f.arcLength.begin(), f.arcLength.end());
      buffer.tensors.insert(buffer.tensors.end(), f.tensors.begin(), f.tensors.end());
      buffer.fa.insert(buffer.fa.end(), f.fa.begin(), f.fa.end());
    }
    else
    {
      r.endReason = this->TraceHalf(front);
    }
    for (std::size_t i = start; i < buffer.PointCount(); ++i)
    {
      buffer.arcLength[i] += back.length;
    }
  }
  r.firstPoint = first;
  r.pointCount = buffer.PointCount() - first;
  r.length = back.length + front.length;
  r.steps = back.steps + front.steps;
  r.rejectedSteps = back.rejected + front.rejected;
  r.errorSum = back.errorSum + front.errorSum;
  r.errorMax = std::max(back.errorMax, front.errorMax);
  if (r.pointCount < 2 || r.length < this->P.minimumLength)
  {
    buffer.Truncate(first);
    r.tooShort = true;
    r.pointCount = 0;
    return r;
  }
  r.kept = true;
  return r;
}

template class Tracker<TensorGrid>;
template class Tracker<AnalyticTensorField>;
} // namespace dti
