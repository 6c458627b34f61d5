// TrackingTestFields.h: fields with known fibers for the tracking tests and benchmark (grids
// sampled from the analytic phantoms, the analytic phantoms themselves, small hand-made grids).
#pragma once

#include "DTIPhantom.h"
#include "DTITensorField.h"
#include "DTITracker.h"

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <string>

namespace dtitest
{
using dti::Tensor;
using dti::Vector3;

constexpr double kPi = 3.14159265358979323846;

/// The circle field of the tracking targets: l = (1.7, 0.3, 0.3) e-3 mm^2/s.
inline dti::phantom::Parameters CircleParameters(std::array<int, 3> dims = { { 64, 64, 8 } },
  std::array<double, 3> spacing = { { 1.0, 1.0, 1.0 } })
{
  dti::phantom::Parameters p;
  p.pattern = dti::phantom::Pattern::Circles;
  p.dimensions = dims;
  p.spacing = spacing;
  p.bundleEigenvalues = { { 1.7e-3, 0.3e-3, 0.3e-3 } };
  return p;
}

/// The phantom sampled on its grid (identity direction matrix), every voxel classified.
inline dti::TensorGrid GridOf(const dti::phantom::Parameters& p, double scale = 1.0)
{
  dti::TensorGrid grid;
  std::string why;
  grid.SetGeometry(p.dimensions, dti::phantom::Origin(p), p.spacing,
    { { 1, 0, 0, 0, 1, 0, 0, 0, 1 } }, why);
  const auto& n = p.dimensions;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        grid.SetTensor(grid.VoxelId(i, j, k), scale * dti::phantom::VoxelTensor(p, i, j, k));
  grid.ClassifyVoxels(0, grid.VoxelCount());
  grid.FinishValidity();
  return grid;
}

/// The phantom's closed-form field on the box of its voxel centres.
inline dti::AnalyticTensorField AnalyticOf(const dti::phantom::Parameters& p)
{
  dti::AnalyticTensorField f;
  f.tensor = [p](const Vector3& x) { return dti::phantom::TensorAt(p, x); };
  const std::array<double, 3> o = dti::phantom::Origin(p);
  for (int a = 0; a < 3; ++a)
  {
    const double end = o[a] + (p.dimensions[a] - 1) * p.spacing[a];
    f.lower[a] = std::min(o[a], end);
    f.upper[a] = std::max(o[a], end);
  }
  return f;
}

/// A prolate tensor with eigenvalues (l1, l2, l2) along unit e1.
inline Tensor Prolate(const Vector3& e1, double l1 = 1.7e-3, double l2 = 0.3e-3)
{
  return l2 * Tensor::Identity() + (l1 - l2) * e1 * e1.transpose();
}

/// Distance from x to the circle of radius r around the z axis in the plane z = z0.
inline double CircleDistance(const Vector3& x, double r, double z0)
{
  return std::hypot(std::hypot(x.x(), x.y()) - r, x.z() - z0);
}

inline Vector3 PointOf(const dti::FiberBuffer& b, std::size_t i)
{
  return Vector3(b.points[3 * i], b.points[3 * i + 1], b.points[3 * i + 2]);
}
} // namespace dtitest
