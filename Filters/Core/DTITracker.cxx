// DTITracker.cxx: the stopping tests and the fiber loop of DTITracker.h (the steps are in
// DTITrackerSteps.h, the schemes in DTIButcherTableau.h), instantiated for the two fields of
// DTITensorField.h.
#include "DTITracker.h"

#include "DTIFloatBits.h"
#include "DTIMeasures.h"
#include "DTIPrincipalDirection.h"
#include "DTIRegion.h"
#include "DTITensorField.h"
#include "DTITrackerState.h" // Tracker<Field>::Probe and Half
#include "DTITrackerSteps.h" // the schemes run: Attempt, the steps, both halves together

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
    case Termination::ExcludeRegion:
      return "ExcludeRegion";
    case Termination::MissedRegion:
      return "MissedRegion";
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

// The backward half, traced from the seed outwards into [first, end), turned around so that the
// fiber starts at its far end; its arc lengths then count from there.
void ReverseBackHalf(FiberColumns& b, std::size_t first, double backLength)
{
  const std::size_t last = b.PointCount();
  ReverseBlocks(b.points, first, last, 3);
  ReverseBlocks(b.arcLength, first, last, 1);
  ReverseBlocks(b.tensors, first, last, 6);
  ReverseBlocks(b.fa, first, last, 1);
  for (std::size_t i = first; i < last; ++i)
  {
    b.arcLength[i] = backLength - b.arcLength[i];
  }
}

void AppendColumns(const FiberColumns& from, FiberColumns& to)
{
  to.points.insert(to.points.end(), from.points.begin(), from.points.end());
  to.arcLength.insert(to.arcLength.end(), from.arcLength.begin(), from.arcLength.end());
  to.tensors.insert(to.tensors.end(), from.tensors.begin(), from.tensors.end());
  to.fa.insert(to.fa.end(), from.fa.begin(), from.fa.end());
}

} // namespace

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
  bits::ApplySignConvention(s.dir);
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
    }
  }
  back.k1.dir = -s.dir;
  back.out = &buffer;
  const bool withRegions = this->P.regions && !this->P.regions->Empty();
  static const RegionSet noRegions;
  RegionWalk walk(withRegions ? *this->P.regions : noRegions);
  if (withRegions)
  {
    walk.Start(this->AsStored(seed));
    back.walk = front.walk = &walk;
  }
  // With both halves, they are traced together (TraceHalvesTogether): the forward half goes to
  // buffer.forward first and follows the backward half when that is complete.
  const bool together = this->P.backward && this->P.forward;
  buffer.forward.Truncate(0);
  front.out = together ? &buffer.forward : &buffer;
  this->Record(seed, 0.0, s, buffer);
  if (together)
  {
    this->TraceBoth(back, front, r.startReason, r.endReason);
  }
  else if (this->P.backward)
  {
    r.startReason = this->TraceHalf(back);
  }
  if (this->P.backward)
  {
    ReverseBackHalf(buffer, first, back.length);
  }
  if (this->P.forward)
  {
    const std::size_t start = buffer.PointCount();
    if (together)
    {
      AppendColumns(buffer.forward, buffer);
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
  if (withRegions && walk.Excluded())
  {
    buffer.Truncate(first);
    r.rejection = Termination::ExcludeRegion;
    r.pointCount = 0;
    return r;
  }
  if (r.pointCount < 2 || r.length < this->P.minimumLength)
  {
    buffer.Truncate(first);
    r.tooShort = true;
    r.pointCount = 0;
    return r;
  }
  r.kept = !withRegions || this->Regions(r, buffer, &walk);
  return r;
}

template <class Field>
Vector3 Tracker<Field>::AsStored(const Vector3& x) const
{
  return this->P.regionsOnFloatPoints ? Vector3(x.cast<float>().template cast<double>()) : x;
}

// The include and end regions, once the fiber is complete: false (and the fiber removed from
// the buffer) when it missed one.
template <class Field>
bool Tracker<Field>::Regions(FiberResult& r, FiberBuffer& buffer, const RegionWalk* walk) const
{
  const double* p = buffer.points.data() + 3 * r.firstPoint;
  const Vector3 first(p[0], p[1], p[2]);
  p += 3 * (r.pointCount - 1);
  const Vector3 last(p[0], p[1], p[2]);
  if (walk->Accepts(this->AsStored(first), this->AsStored(last)))
  {
    return true;
  }
  buffer.Truncate(r.firstPoint);
  r.rejection = Termination::MissedRegion;
  r.pointCount = 0;
  return false;
}

template class Tracker<TensorGrid>;
template class Tracker<AnalyticTensorField>;
} // namespace dti
