// DTIPhantom.h: analytic tensor fields, the plugin's embedded default data.
//
// Each pattern is a closed-form tensor field D(x) on a box centred at the origin; the exact
// formulas are documented in docs/phantom.md and tested in Testing/Cxx/TestPhantom.cxx.
// Coordinates: the image has dims (nx, ny, nz) and spacing (sx, sy, sz) in mm, origin
// -((n - 1) s) / 2 per axis so that the box is centred at 0. Normalized coordinates
// u, v, w in [0, 1] run along x (left to right), y (bottom to top) and z (back to front).
// Diffusivities are in mm^2/s (around 1e-3).
#pragma once

#include "DTITensor.h"

#include <array>
#include <cstdint>

namespace dti
{
namespace phantom
{
enum class Pattern
{
  LinearToPlanar = 0,    ///< paper Fig. 4(a): bottom to top cl 1 -> 0, cp 0 -> 1, cs = 0
  LinearToSpherical = 1, ///< paper Fig. 4(b): bottom to top cl 1 -> 0, cs 0 -> 1, cp = 0
  RotatingPlane = 2,     ///< paper Fig. 4(c): cp = 1, the plane turns left to right
  Circles = 3,           ///< e1 along concentric circles around the z axis
  Helix = 4,             ///< e1 along coaxial helices around the z axis
  ObliqueBundle = 5,     ///< a straight bundle along a fixed oblique direction
  Crossing = 6,          ///< two straight bundles crossing at 90 degrees
  BrainLike = 7          ///< dense union of curved and straight bundles (performance work)
};

constexpr int kPatternCount = 8;

struct Parameters
{
  Pattern pattern = Pattern::LinearToPlanar;
  std::array<int, 3> dimensions{ { 32, 32, 8 } };
  std::array<double, 3> spacing{ { 2.0, 2.0, 2.0 } }; ///< mm
  double trace = 2.1e-3;                 ///< l1 + l2 + l3 in mm^2/s (MD = 0.7e-3)
  /// Eigenvalues of the bundle tensor for the fiber patterns (Circles ... BrainLike), mm^2/s.
  std::array<double, 3> bundleEigenvalues{ { 1.7e-3, 0.5e-3, 0.3e-3 } };
  /// Fig. 4 patterns: cl never drops below this, so that e1 stays defined (0 = the paper exactly).
  double minimumLinearity = 0.0;
  double helixPitch = 40.0;               ///< mm per turn of the Helix pattern
  std::array<double, 3> bundleDirection{ { 1.0, 2.0, 3.0 } }; ///< ObliqueBundle axis (normalized)
  bool background = false;                ///< isotropic tensor outside the pattern's support
  double backgroundDiffusivity = 0.7e-3;  ///< mm^2/s, the background tensor is this times I
  double noiseLevel = 0.0;  ///< std. deviation of the added symmetric noise, relative to MD
  std::uint64_t noiseSeed = 0;
};

/// Image origin (mm) of the centred box.
std::array<double, 3> Origin(const Parameters& p);

/// The noise-free tensor at world point x (mm). Outside the box the formulas extend.
Tensor TensorAt(const Parameters& p, const Vector3& x);

/// The tensor stored at voxel (i, j, k): TensorAt of the voxel's position plus the
/// deterministic noise of that voxel (a function of noiseSeed and the voxel index only, so the
/// result does not depend on evaluation order or thread count).
Tensor VoxelTensor(const Parameters& p, int i, int j, int k);

/// The analytic fiber direction (unit e1, sign arbitrary) at x, or zero where the pattern
/// defines none (isotropic background, planar regions with cl = 0, crossings, axis of
/// Circles/Helix). Used by accuracy tests of tracking.
Vector3 ExactDirection(const Parameters& p, const Vector3& x);
} // namespace phantom
} // namespace dti
