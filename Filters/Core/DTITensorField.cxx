// DTITensorField.cxx: geometry, storage and validity of TensorGrid (see DTITensorField.h).
#include "DTITensorField.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace dti
{
namespace
{
std::string Text(double x) // %g: 1e-120, not -0.000000
{
  std::ostringstream text;
  text << x;
  return text.str();
}
} // namespace

bool TensorGrid::SetGeometry(const std::array<int, 3>& dims, const std::array<double, 3>& origin,
  const std::array<double, 3>& spacing, const std::array<double, 9>& direction, std::string& why,
  bool allocateTensors)
{
  for (int a = 0; a < 3; ++a)
  {
    if (dims[a] < 1)
    {
      why = "dimension " + std::to_string(a) + " is " + std::to_string(dims[a]) +
        ": expected at least 1 voxel along every axis";
      return false;
    }
    // Beyond 1e+-100 the products of three spacings (the determinant, the inverse) overflow.
    if (!(std::abs(spacing[a]) >= 1e-100 && std::abs(spacing[a]) <= 1e100))
    {
      why = "spacing " + std::to_string(a) + " is " + Text(spacing[a]) +
        ": expected a finite, non-zero voxel size between 1e-100 and 1e100 (mm)";
      return false;
    }
    if (!std::isfinite(origin[a]))
    {
      why = "the origin is not finite";
      return false;
    }
  }
  Eigen::Matrix3d r;
  for (int i = 0; i < 9; ++i)
  {
    if (!std::isfinite(direction[i]))
    {
      why = "the direction matrix is not finite";
      return false;
    }
    r(i / 3, i % 3) = direction[i];
  }
  // Singular (or nearly): the direction matrix alone, relative to the product of its column
  // lengths (the spacing is checked above, so the message names the right culprit).
  const double volume = r.col(0).norm() * r.col(1).norm() * r.col(2).norm();
  if (!(std::abs(r.determinant()) > 1e-12 * volume))
  {
    why = "the direction matrix is singular: expected three independent axis directions";
    return false;
  }
  const Eigen::Matrix3d m = r * Eigen::Vector3d(spacing[0], spacing[1], spacing[2]).asDiagonal();
  const std::size_t count =
    static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(dims[1]) * dims[2];
  this->Dims = dims;
  this->Spacings = spacing;
  this->Origin = Vector3(origin[0], origin[1], origin[2]);
  this->IndexToWorldMatrix = m;
  this->WorldToIndexMatrix = m.inverse();
  constexpr double slack = 1e-9; // relative, voxels: seeds on the boundary are inside
  for (int a = 0; a < 3; ++a)
  {
    this->CellDims[a] = std::max(dims[a] - 1, 1);
    const double top = static_cast<double>(dims[a] - 1);
    this->IndexTop[a] = top;
    this->MaximumBase[a] = std::max(dims[a] - 2, 0);
    this->IndexLower[a] = dims[a] == 1 ? -(0.5 + slack) : -slack * top;
    this->IndexUpper[a] = dims[a] == 1 ? 0.5 + slack : top * (1.0 + slack);
  }
  this->Stride = { { dims[0] > 1 ? 1u : 0u, dims[1] > 1 ? static_cast<std::size_t>(dims[0]) : 0u,
    dims[2] > 1 ? static_cast<std::size_t>(dims[0]) * dims[1] : 0u } };
  this->Tensors.reset();
  if (allocateTensors)
  {
    this->Tensors.reset(static_cast<double*>(GrowMemory(nullptr, 6 * count * sizeof(double))));
    if (!this->Tensors)
    {
      why = "no memory for the " + std::to_string(count) + " voxels' tensors";
      return false;
    }
#ifndef __linux__
    std::fill_n(this->Tensors.get(), 6 * count, 0.0); // zero, as on Linux
#endif
  }
  this->Data = this->Tensors.get();
  this->Width = 6;
  this->Count = count;
  this->VoxelOk.assign(count, 1);
  this->CellOk.assign(static_cast<std::size_t>(this->CellDims[0]) * this->CellDims[1] *
      this->CellDims[2],
    1);
  this->MaskValues.clear();
  return true;
}

void TensorGrid::SetTensor(std::size_t voxel, const Tensor& d)
{
  double* t = this->Tensors.get() + 6 * voxel;
  t[0] = d(0, 0);
  t[1] = d(1, 1);
  t[2] = d(2, 2);
  t[3] = 0.5 * (d(0, 1) + d(1, 0));
  t[4] = 0.5 * (d(1, 2) + d(2, 1));
  t[5] = 0.5 * (d(0, 2) + d(2, 0));
}

void TensorGrid::BorrowTensors(const double* values, int components)
{
  this->Tensors.reset();
  this->Data = values;
  this->Width = components == 9 ? 9 : 6;
}

void TensorGrid::ClassifyVoxels(std::size_t begin, std::size_t end)
{
  for (std::size_t v = begin; v < end; ++v)
  {
    bool finite = true;
    for (int k = 0; k < 6; ++k)
      finite = finite && std::isfinite(this->Component(v, k));
    this->VoxelOk[v] = finite ? 1 : 0;
  }
}

namespace
{
// Weight of corner c (bit a set: the upper voxel along axis a) at fractions f.
double CornerWeight(int c, const double f[3])
{
  double w = 1.0;
  for (int a = 0; a < 3; ++a)
    w *= (c >> a) & 1 ? f[a] : 1.0 - f[a];
  return w;
}
} // namespace

bool TensorGrid::WeightedCornersValid(const int base[3], const double f[3]) const
{
  for (int c = 0; c < 8; ++c)
  {
    const int i = base[0] + ((c & 1) && this->Stride[0] ? 1 : 0);
    const int j = base[1] + ((c & 2) && this->Stride[1] ? 1 : 0);
    const int k = base[2] + ((c & 4) && this->Stride[2] ? 1 : 0);
    if (CornerWeight(c, f) > 0.0 && !this->VoxelOk[this->VoxelId(i, j, k)])
      return false;
  }
  return true;
}

void TensorGrid::InterpolatePartial(const Location& at, double t[6]) const
{
  // The slow path of a cell with an invalid (NaN or Inf) corner of zero weight: that corner is
  // left out (0 x NaN would be NaN). Summed in the fast path's order, so that a point whose
  // cell could be either gives the same value up to rounding of the zero terms (exactly: they
  // add 0).
  const std::size_t width = static_cast<std::size_t>(this->Width);
  const std::size_t stride[3] = { width * this->Stride[0], width * this->Stride[1],
    width * this->Stride[2] };
  double w[8];
  const double* corner[8];
  for (int c = 0; c < 8; ++c)
  {
    w[c] = CornerWeight(c, at.f);
    corner[c] = at.p + ((c & 1) ? stride[0] : 0) + ((c & 2) ? stride[1] : 0) +
      ((c & 4) ? stride[2] : 0);
  }
  for (int c = 0; c < 6; ++c)
  {
    const int at9 = ComponentOf<9>(c);
    const int index = this->Width == 9 ? at9 : c;
    double v[8];
    for (int k = 0; k < 8; ++k)
      v[k] = w[k] > 0.0 ? w[k] * corner[k][index] : 0.0;
    t[c] = ((v[0] + v[1]) + (v[2] + v[3])) + ((v[4] + v[5]) + (v[6] + v[7]));
  }
}

std::size_t TensorGrid::FinishValidity()
{
  std::size_t invalid = 0;
  for (unsigned char ok : this->VoxelOk)
  {
    invalid += ok ? 0 : 1;
  }
  const int d[3] = { this->Dims[0] > 1 ? 1 : 0, this->Dims[1] > 1 ? 1 : 0,
    this->Dims[2] > 1 ? 1 : 0 };
  std::size_t cell = 0;
  for (int k = 0; k < this->CellDims[2]; ++k)
  {
    for (int j = 0; j < this->CellDims[1]; ++j)
    {
      for (int i = 0; i < this->CellDims[0]; ++i, ++cell)
      {
        unsigned char ok = 1;
        if (invalid > 0)
        {
          for (int c = 0; c < 8; ++c)
          {
            ok &= this->VoxelOk[this->VoxelId(
              i + (c & 1) * d[0], j + ((c >> 1) & 1) * d[1], k + ((c >> 2) & 1) * d[2])];
          }
        }
        this->CellOk[cell] = ok;
      }
    }
  }
  return invalid;
}

double TensorGrid::MinimumSpacing() const
{
  return std::min(std::min(std::abs(this->Spacings[0]), std::abs(this->Spacings[1])),
    std::abs(this->Spacings[2]));
}
} // namespace dti
