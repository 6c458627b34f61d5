// DTITensor.h: the symmetric 3x3 diffusion tensor and the component orders users meet.
//
// Part of the VTK-free numerical core (Eigen only). Every order below describes how the six
// independent entries of a symmetric tensor D are laid out in memory:
//
//   Vtk9   : 9 values, row-major  Dxx Dxy Dxz  Dyx Dyy Dyz  Dzx Dzy Dzz
//            (a non-symmetric input is symmetrized as (D + D^T) / 2 on read)
//   Vtk6   : XX YY ZZ XY YZ XZ      (vtkMath::TensorFromSymmetricTensor)
//   Nrrd6  : xx xy xz yy yz zz      (NRRD 3D-symmetric-matrix; the 3D-masked-symmetric-matrix
//                                    kind puts a confidence value before these six)
//   Mrtrix6: xx yy zz xy xz yz      (MRtrix3 dwi2tensor)
//   Dipy6  : xx xy yy xz yz zz      (DIPY / NIfTI lower-triangular)
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace dti
{
using Tensor = Eigen::Matrix3d;
using Vector3 = Eigen::Vector3d;

enum class ComponentOrder
{
  Vtk9,
  Vtk6,
  Nrrd6,
  Mrtrix6,
  Dipy6
};

/// Number of values one tensor occupies in the given order (9 or 6).
constexpr int ComponentCount(ComponentOrder order)
{
  return order == ComponentOrder::Vtk9 ? 9 : 6;
}

/// The symmetric entry made from the two off-diagonal copies a, b of a 9-component tensor: a
/// itself when the copies are equal (bit-exact round trips), else 0.5 a + 0.5 b (which cannot
/// overflow where (a + b) / 2 would); NaN propagates. Branch-free: copies that differ in their
/// last bits here and there (products computed in another order) cost no mispredictions.
inline double MeanOfCopies(double a, double b)
{
  const double mean = 0.5 * a + 0.5 * b;
  std::uint64_t x, m;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&m, &mean, sizeof m);
  const std::uint64_t keep = std::uint64_t(0) - static_cast<std::uint64_t>(a == b);
  const std::uint64_t r = (x & keep) | (m & ~keep);
  double out;
  std::memcpy(&out, &r, sizeof out);
  return out;
}

/// Reads one tensor from `values` laid out in `order`. The result is exactly symmetric.
Tensor ReadTensor(const double* values, ComponentOrder order);

/// Writes the tensor `d` into `values` in `order` (ComponentCount(order) values). For the
/// 6-component orders only the upper triangle of `d` is read.
void WriteTensor(const Tensor& d, ComponentOrder order, double* values);

/// True when every entry of `d` is finite (no NaN, no Inf).
bool IsFinite(const Tensor& d);
} // namespace dti
