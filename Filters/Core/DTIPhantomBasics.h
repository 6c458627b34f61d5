// DTIPhantomBasics.h: the small pieces the phantom's patterns share (private to DTIPhantom.cxx
// and DTIPhantomBrain.cxx): box geometry, normalized coordinates, tensors from frames.
#pragma once

#include "DTIPhantom.h"
#include "DTITensor.h"

#include <Eigen/Geometry> // cross()

#include <algorithm>
#include <cmath>

namespace dti
{
namespace phantom
{
namespace detail
{
constexpr double kPi = 3.14159265358979323846;
/// Normalized coordinates far outside the box are capped here (BrainLike), which changes nothing
/// (no bundle reaches that far) and keeps every product finite.
constexpr double kMaxNormalized = 1e3;

/// Unit vector along v (v must be finite and non-zero); scaled first so that neither tiny nor
/// huge components underflow or overflow.
inline Vector3 Normalized(const Vector3& v)
{
  const double m = v.cwiseAbs().maxCoeff();
  if (!(m > 0.0) || !std::isfinite(m))
  {
    return Vector3::Zero();
  }
  const Vector3 s = v / m;
  return s / s.norm();
}

/// Box geometry of sanitized parameters: voxel-centre extents E = (n - 1) s (signed) per axis.
struct Geometry
{
  Vector3 extent;    ///< (n - 1) s per axis, mm (signed like the spacing)
  Vector3 spacing;   ///< mm
  double radius;     ///< R: half the smaller of the non-degenerate x and y extents (0 if none)
  double axisRadius; ///< r0: half the xy diagonal of a voxel (Circles/Helix isotropic core)
};

/// Normalized coordinates u, v, w: 0 at the first voxel centre, 1 at the last, 0.5 along an
/// axis with a single voxel (or zero spacing). Not clamped: outside the box they leave [0, 1].
inline Vector3 Normalized01(const Geometry& g, const Vector3& x)
{
  Vector3 u;
  for (int a = 0; a < 3; ++a)
  {
    const double e = g.extent[a];
    if (e == 0.0)
    {
      u[a] = 0.5;
    }
    else
    {
      const double minimum = -0.5 * e;
      u[a] = (x[a] - minimum) / e;
      if (!std::isfinite(u[a]))
      {
        u[a] = (x[a] > 0.0) == (e > 0.0) ? kMaxNormalized : -kMaxNormalized;
      }
    }
  }
  return u;
}

/// D = sum_k lambda_k e_k e_k^T, built entry by entry so that it is exactly symmetric.
inline Tensor FromFrame(const Vector3& e1, const Vector3& e2, const Vector3& e3, const Vector3& lambda)
{
  const Vector3* e[3] = { &e1, &e2, &e3 };
  Tensor d;
  for (int i = 0; i < 3; ++i)
  {
    for (int j = i; j < 3; ++j)
    {
      double sum = 0.0;
      for (int k = 0; k < 3; ++k)
      {
        sum += lambda[k] * ((*e[k])[i] * (*e[k])[j]);
      }
      d(i, j) = sum;
      d(j, i) = sum;
    }
  }
  return d;
}

inline Vector3 BundleLambda(const Parameters& p)
{
  return Vector3(p.bundleEigenvalues[0], p.bundleEigenvalues[1], p.bundleEigenvalues[2]);
}

/// A unit vector perpendicular to unit e1: `reference` made perpendicular to e1 (Gram-Schmidt);
/// if that is (nearly) parallel to e1, the coordinate axis along which e1 has its smallest
/// magnitude component (the first on ties) instead.
inline Vector3 Perpendicular(const Vector3& e1, const Vector3& reference)
{
  Vector3 r = reference - reference.dot(e1) * e1;
  if (r.norm() > 1e-6)
  {
    return Normalized(r);
  }
  int k = 0;
  for (int a = 1; a < 3; ++a)
  {
    if (std::abs(e1[a]) < std::abs(e1[k]))
    {
      k = a;
    }
  }
  const Vector3 axis = Vector3::Unit(k);
  return Normalized(axis - axis.dot(e1) * e1);
}


/// The brain-like pattern at x (DTIPhantomBrain.cxx): the weighted mean of the bundles' tensors
/// there, how many bundles reach x, and e1 of the single bundle where only one does.
struct BrainSample
{
  Tensor d = Tensor::Zero();
  int count = 0;           ///< bundles with positive weight
  Vector3 direction = Vector3::Zero(); ///< e1 of the single bundle when count == 1
};
BrainSample BrainAt(const Parameters& p, const Geometry& g, const Vector3& x);
} // namespace detail
} // namespace phantom
} // namespace dti
