// DTITrackerState.h: the tracker's state per fiber half (private to DTITracker.cxx and
// DTITrackerSteps.h).
#pragma once

#include "DTIRegion.h"
#include "DTIStepController.h"
#include "DTITracker.h"

namespace dti
{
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
  StepController controller; ///< the adaptive method's
  double length = 0.0;
  long steps = 0;
  long rejected = 0;
  double errorSum = 0.0;
  double errorMax = 0.0;
  RegionWalk* walk = nullptr; ///< the fiber's (both halves share it), or null: no regions
};
} // namespace dti
