// DTITracker.cxx: the integrators and stopping tests of DTITracker.h, instantiated for the two
// fields of DTITensorField.h.
#include "DTITracker.h"

#include "DTIPrincipalDirection.h"
#include "DTITensorField.h"

#include <algorithm>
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
}

void FiberBuffer::Truncate(std::size_t n)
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

template <class Field>
struct Tracker<Field>::Half
{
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
  const double angle = std::min(std::max(parameters.maximumAngle, 0.0), 90.0);
  this->CosMaximumAngle = angle >= 90.0 ? -1.0 : std::cos(angle * (3.14159265358979323846 / 180.0));
}

template <class Field>
Termination Tracker<Field>::Evaluate(const Vector3& x, const Vector3& reference, Probe& out) const
{
  switch (this->F.Sample(x, out.t))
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
  PrincipalDirection pd;
  ComputePrincipalDirection(out.t, pd);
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
void Tracker<Field>::Record(const Vector3& x, double arc, const Probe& p, FiberBuffer& b) const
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

template <class Field>
Termination Tracker<Field>::TraceHalf(const Vector3& seed, const Probe& seedProbe, double sign,
  FiberBuffer& buffer, Half& half) const
{
  const TrackingParameters& P = this->P;
  Vector3 x = seed;
  Probe k1 = seedProbe;
  k1.dir = sign * seedProbe.dir;
  Probe k2, k3, k4, k5, k6, next;
  double t = 0.0;
  double h = P.stepSize;
  const bool adaptive = P.integrator == Integrator::RungeKutta45;
  if (adaptive)
  {
    h = std::min(std::max(h, P.minimumStepSize), P.maximumStepSize);
  }
  const double lengthSlack = 1e-12 * std::max(1.0, P.maximumLength);
  for (;;)
  {
    const double remaining = P.maximumLength - t;
    if (remaining <= lengthSlack)
    {
      return Termination::MaximumLength;
    }
    if (half.steps >= P.maximumSteps)
    {
      return Termination::MaximumSteps;
    }
    const Vector3& d1 = k1.dir;
    Vector3 x1 = x;
    double step = std::min(h, remaining);
    Termination failed = Termination::None;
    switch (P.integrator)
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
      case Integrator::RungeKutta4:
        if ((failed = this->Evaluate(x + (0.5 * step) * d1, d1, k2)) != Termination::None)
          break;
        if ((failed = this->Evaluate(x + (0.5 * step) * k2.dir, d1, k3)) != Termination::None)
          break;
        if ((failed = this->Evaluate(x + step * k3.dir, d1, k4)) != Termination::None)
          break;
        x1 = x + (step / 6.0) * (d1 + 2.0 * (k2.dir + k3.dir) + k4.dir);
        failed = this->Evaluate(x1, d1, next);
        break;
      case Integrator::RungeKutta45:
      {
        // Retry with shorter steps until the stages pass and the error is within tolerance,
        // or the minimum step is reached.
        for (int attempt = 0;; ++attempt)
        {
          failed = this->Evaluate(x + (step * kA21) * d1, d1, k2);
          if (failed == Termination::None)
            failed = this->Evaluate(x + step * (kA31 * d1 + kA32 * k2.dir), d1, k3);
          if (failed == Termination::None)
            failed = this->Evaluate(
              x + step * (kA41 * d1 + kA42 * k2.dir + kA43 * k3.dir), d1, k4);
          if (failed == Termination::None)
            failed = this->Evaluate(
              x + step * (kA51 * d1 + kA52 * k2.dir + kA53 * k3.dir + kA54 * k4.dir), d1, k5);
          if (failed == Termination::None)
            failed = this->Evaluate(x +
                step * (kA61 * d1 + kA62 * k2.dir + kA63 * k3.dir + kA64 * k4.dir +
                         kA65 * k5.dir),
              d1, k6);
          if (failed == Termination::None)
          {
            x1 = x +
              step * (kB1 * d1 + kB3 * k3.dir + kB4 * k4.dir + kB5 * k5.dir + kB6 * k6.dir);
            failed = this->Evaluate(x1, d1, next);
          }
          const bool canShrink = step > P.minimumStepSize * (1.0 + 1e-12) && attempt < 200;
          if (failed != Termination::None)
          {
            if (!canShrink)
              break;
            step = std::max(P.minimumStepSize, 0.25 * step);
            ++half.rejected;
            continue;
          }
          const double error = step *
            (kE1 * d1 + kE3 * k3.dir + kE4 * k4.dir + kE5 * k5.dir + kE6 * k6.dir +
              kE7 * next.dir)
              .norm();
          // Standard controller: factor 0.9 (tol / err)^(1/5), limited to [0.2, 5].
          const double factor = error > 0.0
            ? std::min(5.0, std::max(0.2, 0.9 * std::pow(P.tolerance / error, 0.2)))
            : 5.0;
          if (error > P.tolerance && canShrink)
          {
            step = std::max(P.minimumStepSize, step * std::min(factor, 0.9));
            ++half.rejected;
            continue;
          }
          half.errorSum += error;
          half.errorMax = std::max(half.errorMax, error);
          // A step shortened by MaximumLength says nothing about the next one: keep h.
          if (step >= h * (1.0 - 1e-12) || step < remaining * (1.0 - 1e-12))
          {
            h = std::min(std::max(step * factor, P.minimumStepSize), P.maximumStepSize);
          }
          break;
        }
        break;
      }
    }
    if (failed != Termination::None)
    {
      return failed;
    }
    t = step >= remaining ? P.maximumLength : t + step;
    half.length = t;
    x = x1;
    ++half.steps;
    this->Record(x, t, next, buffer);
    k1 = next;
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
  this->Record(seed, 0.0, s, buffer);
  if (this->P.backward)
  {
    r.startReason = this->TraceHalf(seed, s, -1.0, buffer, back);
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
    r.endReason = this->TraceHalf(seed, s, 1.0, buffer, front);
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
