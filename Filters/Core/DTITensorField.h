// DTITensorField.h: continuous tensor fields for the tracker (paper section 2: trilinear
// interpolation of the tensor components).
//
// Two fields share one interface, so that the tracker (DTITracker.h) is tested on both:
//   SampleStatus Sample(const Vector3& x, double t[6]) const;   // t: XX YY ZZ XY YZ XZ
//  - TensorGrid: tensors on an image grid, copied once into contiguous storage (6 doubles per
//    voxel), with origin, spacing and a 3x3 direction matrix (world = origin + R diag(s) ijk,
//    as vtkImageData in VTK 9.2). The tensors are taken to be in world coordinates.
//  - AnalyticTensorField: a closed-form field (tests, benchmarks) on an axis-aligned box: it
//    separates the integration error from the interpolation error.
//
// Domain of a grid: index coordinates in [0, n - 1] along every axis with n >= 2 (the box of the
// voxel centres: trilinear interpolation is defined there and nowhere else), and within half a
// voxel of the single layer along an axis with n = 1 (a one-voxel-thick image is a slab). A
// relative slack of 1e-9 voxel absorbs rounding, so seeds on the boundary and on voxel corners
// are inside.
//
// Validity: a voxel is invalid when an entry is NaN or Inf. A point samples as Invalid (the
// tracker stops there) when an invalid voxel carries interpolation weight at it; corners of
// zero weight are left out of the sum, so a point on a voxel face or centre gives the same
// answer whichever of the cells sharing it floor() picks, and NaN never enters a fiber.
// Non-positive-definite tensors are judged on the interpolated tensor, by the tracker
// (DTITracker.h, NegativeEigenvalueTolerance): identical physics gives identical fibers, and a
// seed moved by 1e-9 mm gives the same decision. Zero tensors are valid (FA 0: the anisotropy
// test stops on them).
// Mask: optional byte per voxel; a point is outside the mask when its nearest voxel is 0.
#pragma once

#include "DTIMemory.h"
#include "DTITensor.h"

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace dti
{
enum class SampleStatus : std::uint8_t
{
  Ok = 0,
  Outside = 1,     ///< outside the domain
  Invalid = 2,     ///< the interpolation touches an invalid voxel
  OutsideMask = 3  ///< the nearest voxel is outside the mask
};

class TensorGrid
{
public:
  /// Sets the geometry; `direction` is row-major 3x3 (columns are the world directions of the
  /// i, j, k axes). Returns false with a reason when a dimension is < 1, a spacing is zero or
  /// not finite, or the direction matrix is singular or not finite. Allocates the tensors
  /// (zero; not with allocateTensors false, for BorrowTensors), the validity flags (valid) and
  /// no mask.
  bool SetGeometry(const std::array<int, 3>& dims, const std::array<double, 3>& origin,
    const std::array<double, 3>& spacing, const std::array<double, 9>& direction,
    std::string& why, bool allocateTensors = true);

  std::size_t VoxelCount() const { return this->Count; }
  const std::array<int, 3>& Dimensions() const { return this->Dims; }
  const std::array<double, 3>& Spacing() const { return this->Spacings; }
  std::size_t VoxelId(int i, int j, int k) const
  {
    return static_cast<std::size_t>(i) +
      static_cast<std::size_t>(this->Dims[0]) *
      (static_cast<std::size_t>(j) + static_cast<std::size_t>(this->Dims[1]) * k);
  }

  /// Six values per voxel, XX YY ZZ XY YZ XZ, in VTK point order (i fastest), held by the grid.
  void SetTensor(std::size_t voxel, const Tensor& d);

  /// Instead of a copy: reads the tensors where they are, `components` doubles per voxel in VTK
  /// point order, 6 (XX YY ZZ XY YZ XZ) or 9 (row-major, exactly symmetric: the caller checks,
  /// so that the values are bit for bit those SetTensor would store). `values` must outlive the
  /// grid's use; the grid's own tensors are freed. Saves 48 bytes a voxel and the copy.
  void BorrowTensors(const double* values, int components);
  /// The logical component k (XX YY ZZ XY YZ XZ) of voxel v.
  double Component(std::size_t v, int k) const
  {
    return this->Width == 9 ? this->Data[9 * v + ComponentOf<9>(k)]
                            : this->Data[6 * v + ComponentOf<6>(k)];
  }

  /// Marks the non-finite voxels of [begin, end) (thread-safe for disjoint ranges); then call
  /// FinishValidity once. Voxels start valid, so a grid that is never classified is all valid.
  void ClassifyVoxels(std::size_t begin, std::size_t end);
  /// Derives the per-cell flags from the per-voxel ones; returns the number of invalid voxels.
  std::size_t FinishValidity();
  bool VoxelValid(std::size_t voxel) const { return this->VoxelOk[voxel] != 0; }

  /// Optional mask, one byte per voxel (non-zero = inside). Empty = no mask.
  std::vector<unsigned char>& Mask() { return this->MaskValues; }
  bool HasMask() const { return !this->MaskValues.empty(); }

  Vector3 IndexToWorld(const Vector3& ijk) const { return this->Origin + this->IndexToWorldMatrix * ijk; }
  Vector3 WorldToIndex(const Vector3& x) const { return this->WorldToIndexMatrix * (x - this->Origin); }
  /// Smallest spacing (mm): the voxel size that step sizes given in voxels are multiplied by.
  double MinimumSpacing() const;

  /// Trilinear interpolation of the six components at world point x.
  inline SampleStatus Sample(const Vector3& x, double t[6]) const;
  /// Sample at two points, their dependency chains interleaved (the same results as two calls).
  inline void Sample2(const Vector3& xa, double ta[6], SampleStatus& sa, const Vector3& xb,
    double tb[6], SampleStatus& sb) const;

private:
  struct Location
  {
    const double* p; ///< the cell's first corner
    double f[3];     ///< fractions in the cell
    bool partial;    ///< the cell has an invalid corner, of zero weight here: leave it out
  };
  bool WeightedCornersValid(const int base[3], const double f[3]) const;
  void InterpolatePartial(const Location& at, double t[6]) const;
  inline SampleStatus Locate(const Vector3& x, Location& at) const;
  inline void Interpolate(const Location& at, double t[6]) const;
  template <int W>
  inline void InterpolateAs(const Location& at, double t[6]) const;
  /// Where logical component k (XX YY ZZ XY YZ XZ) is among a voxel's W values.
  template <int W>
  static constexpr int ComponentOf(int k)
  {
    return W == 9 ? (k == 0 ? 0 : k == 1 ? 4 : k == 2 ? 8 : k == 3 ? 1 : k == 4 ? 5 : 2) : k;
  }

  std::array<int, 3> Dims{ { 0, 0, 0 } };
  std::array<double, 3> Spacings{ { 1, 1, 1 } };
  Vector3 Origin = Vector3::Zero();
  Eigen::Matrix3d IndexToWorldMatrix = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d WorldToIndexMatrix = Eigen::Matrix3d::Identity();
  std::array<int, 3> CellDims{ { 0, 0, 0 } };
  // Domain of Sample in index coordinates (see the header comment), per axis.
  std::array<double, 3> IndexLower{ { 0, 0, 0 } }, IndexUpper{ { 0, 0, 0 } };
  std::array<double, 3> IndexTop{ { 0, 0, 0 } }; ///< n - 1 (0 along one-voxel axes)
  std::array<int, 3> MaximumBase{ { 0, 0, 0 } }; ///< n - 2 (0 along one-voxel axes)
  std::array<std::size_t, 3> Stride{ { 0, 0, 0 } }; ///< 0 along one-voxel axes
  /// The grid's own tensors (6 a voxel), unless borrowed: a DTIMemory block (huge pages, zero
  /// until written: a std::vector's zeroing and 4 KiB first touches took half of a helix run
  /// when measured).
  std::unique_ptr<double, MemoryDeleter> Tensors;
  const double* Data = nullptr; ///< the tensors read: Tensors.data() or borrowed values
  int Width = 6;                ///< doubles a voxel in Data: 6, or 9 when borrowed row-major
  std::size_t Count = 0;        ///< voxels
  std::vector<unsigned char> VoxelOk;
  std::vector<unsigned char> CellOk;
  std::vector<unsigned char> MaskValues;
};

/// A closed-form field on the box [lower, upper]; `mask` (optional) says which points are in.
struct AnalyticTensorField
{
  std::function<Tensor(const Vector3&)> tensor;
  Vector3 lower = Vector3::Constant(-1e300);
  Vector3 upper = Vector3::Constant(1e300);
  std::function<bool(const Vector3&)> mask;

  SampleStatus Sample(const Vector3& x, double t[6]) const
  {
    for (int a = 0; a < 3; ++a)
    {
      if (!(x[a] >= this->lower[a] && x[a] <= this->upper[a]))
      {
        return SampleStatus::Outside;
      }
    }
    if (this->mask && !this->mask(x))
    {
      return SampleStatus::OutsideMask;
    }
    const Tensor d = this->tensor(x);
    t[0] = d(0, 0);
    t[1] = d(1, 1);
    t[2] = d(2, 2);
    t[3] = 0.5 * (d(0, 1) + d(1, 0));
    t[4] = 0.5 * (d(1, 2) + d(2, 1));
    t[5] = 0.5 * (d(0, 2) + d(2, 0));
    return SampleStatus::Ok;
  }

  void Sample2(const Vector3& xa, double ta[6], SampleStatus& sa, const Vector3& xb,
    double tb[6], SampleStatus& sb) const
  {
    sa = this->Sample(xa, ta);
    sb = this->Sample(xb, tb);
  }
};

inline SampleStatus TensorGrid::Locate(const Vector3& x, Location& at) const
{
  // Per-axis bounds precomputed by SetGeometry (one code path: an axis with n = 1 has top 0,
  // so its clamped coordinate, base and fraction are 0).
  const Vector3 ijk = this->WorldToIndexMatrix * (x - this->Origin);
  int base[3];
  for (int a = 0; a < 3; ++a)
  {
    const double u = ijk[a];
    if (!(u >= this->IndexLower[a] && u <= this->IndexUpper[a]))
    {
      return SampleStatus::Outside; // also NaN positions
    }
    const double c = std::min(std::max(u, 0.0), this->IndexTop[a]);
    const int b = std::min(static_cast<int>(c), this->MaximumBase[a]);
    base[a] = b;
    at.f[a] = c - b;
  }
  const std::size_t cell = static_cast<std::size_t>(base[0]) +
    static_cast<std::size_t>(this->CellDims[0]) *
      (static_cast<std::size_t>(base[1]) + static_cast<std::size_t>(this->CellDims[1]) * base[2]);
  at.partial = !this->CellOk[cell];
  if (at.partial && !this->WeightedCornersValid(base, at.f))
  {
    return SampleStatus::Invalid;
  }
  if (!this->MaskValues.empty() &&
    !this->MaskValues[this->VoxelId(base[0] + (at.f[0] >= 0.5 ? 1 : 0),
      base[1] + (at.f[1] >= 0.5 ? 1 : 0), base[2] + (at.f[2] >= 0.5 ? 1 : 0))])
  {
    return SampleStatus::OutsideMask;
  }
  at.p = this->Data + static_cast<std::size_t>(this->Width) * this->VoxelId(base[0], base[1], base[2]);
  return SampleStatus::Ok;
}

inline void TensorGrid::Interpolate(const Location& at, double t[6]) const
{
  if (at.partial)
  {
    this->InterpolatePartial(at, t);
    return;
  }
  if (this->Width == 9)
    this->InterpolateAs<9>(at, t);
  else
    this->InterpolateAs<6>(at, t);
}

template <int W>
inline void TensorGrid::InterpolateAs(const Location& at, double t[6]) const
{
  // Component c of the six (XX YY ZZ XY YZ XZ) is value Of<W>(c) of a voxel's W.
  const double* p = at.p;
  const std::size_t si = W * this->Stride[0], sj = W * this->Stride[1], sk = W * this->Stride[2];
  const double fx = at.f[0], fy = at.f[1], fz = at.f[2];
  const double gx = 1.0 - fx, gy = 1.0 - fy, gz = 1.0 - fz;
  const double w000 = gx * gy * gz, w100 = fx * gy * gz, w010 = gx * fy * gz, w110 = fx * fy * gz;
  const double w001 = gx * gy * fz, w101 = fx * gy * fz, w011 = gx * fy * fz, w111 = fx * fy * fz;
  const double* p000 = p;
  const double* p100 = p + si;
  const double* p010 = p + sj;
  const double* p110 = p + si + sj;
  const double* p001 = p + sk;
  const double* p101 = p + si + sk;
  const double* p011 = p + sj + sk;
  const double* p111 = p + si + sj + sk;
  for (int k = 0; k < 6; ++k)
  {
    const int c = ComponentOf<W>(k);
    // Summed as a tree: three dependent additions instead of seven on the critical path.
    t[k] = ((w000 * p000[c] + w100 * p100[c]) + (w010 * p010[c] + w110 * p110[c])) +
      ((w001 * p001[c] + w101 * p101[c]) + (w011 * p011[c] + w111 * p111[c]));
  }
}

inline SampleStatus TensorGrid::Sample(const Vector3& x, double t[6]) const
{
  Location at;
  const SampleStatus status = this->Locate(x, at);
  if (status == SampleStatus::Ok)
  {
    this->Interpolate(at, t);
  }
  return status;
}

inline void TensorGrid::Sample2(const Vector3& xa, double ta[6], SampleStatus& sa,
  const Vector3& xb, double tb[6], SampleStatus& sb) const
{
  Location a, b;
  sa = this->Locate(xa, a);
  sb = this->Locate(xb, b);
  if (sa == SampleStatus::Ok)
  {
    this->Interpolate(a, ta);
  }
  if (sb == SampleStatus::Ok)
  {
    this->Interpolate(b, tb);
  }
}
} // namespace dti
