// vtkDTINiftiReaderValues.h: how vtkDTINiftiReader moves a NIfTI file's values into VTK arrays
// (private to the reader, one translation unit): the plan made from the header, the tensors
// rotated into the output space with their Mask, the scalars in the file's type, NaN/Inf
// accounting, the memory a read needs. Parallel blocks, progress and abort are
// vtkDTINrrdReaderConvert.h's ForBlocks, shared with the NRRD reader.
#pragma once

#include "DTINifti.h"
#include "DTINiftiTensors.h"
#include "vtkDTIArrayMemory.h"
#include "vtkDTINrrdReaderConvert.h" // ForBlocks, NonFiniteCounter
#include "vtkDTITensorArrays.h"

#include <vtkAOSDataArrayTemplate.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>

// Everything decided from the header, before the values are read.
struct vtkDTINiftiReaderPlan
{
  dti::nifti::Header header;
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  dti::nifti::MatrixSource source = dti::nifti::MatrixSource::PixDim;
  std::string matrixWarning;
  dti::nifti::LayoutChoice choice;
  dti::nifti::EigenSetPaths eigen;
  Eigen::Matrix3d valueRotation = Eigen::Matrix3d::Identity(); ///< D_out = Q D Q^T
  double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 }, direction[9] = { 0 };
  int dims[3] = { 1, 1, 1 };
  std::uint64_t voxels = 0, perVoxel = 0;
  bool compressed = false;

  bool IsTensor() const { return this->choice.layout != dti::nifti::Layout::NotTensor; }
};

namespace dtivtk
{
namespace niftiio
{
namespace nii = dti::nifti;
using dtivtk::nrrdio::ForBlocks;
using dtivtk::nrrdio::NonFiniteCounter;
using Plan = vtkDTINiftiReaderPlan;

// Writes Q d Q^T of voxel p into values[9 p ...], its Mask (0 for an all-zero d) and flag;
// a non-finite tensor (in the file or once rotated into T) is zeroed and counted.
template<class T>
inline void StoreTensor(const dti::Tensor& d, const Eigen::Matrix3d& q, vtkIdType p, T* values,
  T* mask, unsigned char* flags, vtkIdType& bad)
{
  const dti::Tensor out = q * d * q.transpose();
  T* o = values + 9 * p;
  bool finite = d.allFinite();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
    {
      o[3 * r + c] = static_cast<T>(out(r, c));
      finite = finite && std::isfinite(o[3 * r + c]);
    }
  if (!finite)
  {
    ++bad;
    std::fill(o, o + 9, T(0));
  }
  if (flags)
    flags[p] = finite ? 0 : 1;
  mask[p] = finite && !(d.array() == 0).all() ? T(1) : T(0);
}

// The tensors of a dtifit eigen set (D = sum L_i v_i v_i^T per voxel).
template<class T>
bool ConvertEigenSet(const Plan& plan, const nii::Image* v[3], const nii::Image* l[3], T* values,
  T* mask, unsigned char* flags, NonFiniteCounter& bad, vtkAlgorithm* algorithm)
{
  return ForBlocks(algorithm, plan.voxels,
    [&](vtkIdType begin, vtkIdType end)
    {
      vtkIdType& badHere = bad.counts.Local();
      for (vtkIdType p = begin; p < end; ++p)
        StoreTensor(nii::EigenSetTensor(v, l, static_cast<std::uint64_t>(p)), plan.valueRotation, p,
          values, mask, flags, badHere);
    });
}

// The tensors of a 6- or 9-value file stored as `Stored`: the values read in the file's own
// type (RawAs, inline: no per-value type switch), scaled when scl_slope says so, in the
// layout's order (DTITensor.h's ReadTensor).
template<class T, class Stored>
bool ConvertFile(const Plan& plan, const nii::Image& file, T* values, T* mask, unsigned char* flags,
  NonFiniteCounter& bad, vtkAlgorithm* algorithm)
{
  const nii::LayoutInfo& info = nii::InfoOf(plan.choice.layout);
  const bool scaled = file.HasScaling();
  const double slope = file.Slope(), inter = file.Intercept();
  return ForBlocks(algorithm, plan.voxels,
    [&](vtkIdType begin, vtkIdType end)
    {
      vtkIdType& badHere = bad.counts.Local();
      double raw[9];
      for (vtkIdType p = begin; p < end; ++p)
      {
        const std::uint64_t voxel = static_cast<std::uint64_t>(p);
        for (int c = 0; c < info.values; ++c)
        {
          const double x = static_cast<double>(file.RawAs<Stored>(voxel, c));
          raw[c] = scaled ? x * slope + inter : x;
        }
        StoreTensor(
          dti::ReadTensor(raw, info.order), plan.valueRotation, p, values, mask, flags, badHere);
      }
    });
}

// Copies every volume of the file as a component of `values` (file type T, or the scaled
// values in T); non-finite voxels counted, and zeroed and flagged when `flags`.
template<class T, class Stored>
bool CopyScalars(const Plan& plan, const nii::Image& file, bool scaled, T* values,
  unsigned char* flags, NonFiniteCounter& bad, vtkAlgorithm* algorithm)
{
  const std::uint64_t n = plan.perVoxel;
  return ForBlocks(algorithm, plan.voxels,
    [&](vtkIdType begin, vtkIdType end)
    {
      vtkIdType& badHere = bad.counts.Local();
      for (vtkIdType p = begin; p < end; ++p)
      {
        T* o = values + n * static_cast<std::uint64_t>(p);
        bool finite = true;
        for (std::uint64_t c = 0; c < n; ++c)
        {
          o[c] = scaled ? static_cast<T>(file.Value(static_cast<std::uint64_t>(p), c))
                        : static_cast<T>(file.RawAs<Stored>(static_cast<std::uint64_t>(p), c));
          finite = finite && std::isfinite(static_cast<double>(o[c]));
        }
        if (!finite)
        {
          ++badHere;
          if (flags)
            std::fill(o, o + n, T(0));
        }
        if (flags)
          flags[p] = finite ? 0 : 1;
      }
    });
}

template<class Work>
void DispatchStored(int datatype, Work&& work)
{
  switch (datatype)
  {
    case nii::UInt8:
      work(static_cast<unsigned char*>(nullptr));
      break;
    case nii::Int8:
      work(static_cast<signed char*>(nullptr));
      break;
    case nii::Int16:
      work(static_cast<std::int16_t*>(nullptr));
      break;
    case nii::UInt16:
      work(static_cast<std::uint16_t*>(nullptr));
      break;
    case nii::Int32:
      work(static_cast<std::int32_t*>(nullptr));
      break;
    case nii::UInt32:
      work(static_cast<std::uint32_t*>(nullptr));
      break;
    case nii::Int64:
      work(static_cast<long long*>(nullptr));
      break;
    case nii::UInt64:
      work(static_cast<unsigned long long*>(nullptr));
      break;
    case nii::Float32:
      work(static_cast<float*>(nullptr));
      break;
    default:
      work(static_cast<double*>(nullptr));
      break;
  }
}

inline bool WideType(int datatype)
{
  return nii::BytesPerValue(datatype) >= 4 && datatype != nii::Float32;
}

// The scalars in the file's type (vtkAOSDataArrayTemplate<Stored>) or, when scaled, in float
// (double for 32/64-bit integer and float64 files).
inline vtkSmartPointer<vtkDataArray> ReadScalars(const Plan& plan, const nii::Image& file,
  unsigned char* flags, NonFiniteCounter& bad, vtkAlgorithm* algorithm, bool& completed)
{
  vtkSmartPointer<vtkDataArray> result;
  const bool scaled = file.HasScaling();
  DispatchStored(plan.header.datatype,
    [&](auto* tag)
    {
      using Stored = std::remove_pointer_t<decltype(tag)>;
      auto fill = [&](auto array)
      {
        using T = typename std::remove_pointer_t<decltype(array.GetPointer())>::ValueType;
        array->SetNumberOfComponents(static_cast<int>(plan.perVoxel));
        dtivtk::AllocateTuples(array.GetPointer(), static_cast<vtkIdType>(plan.voxels));
        completed =
          CopyScalars<T, Stored>(plan, file, scaled, array->GetPointer(0), flags, bad, algorithm);
        result = array;
      };
      if (!scaled)
        fill(vtkSmartPointer<vtkAOSDataArrayTemplate<Stored>>::New());
      else if (WideType(plan.header.datatype))
        fill(vtkSmartPointer<vtkAOSDataArrayTemplate<double>>::New());
      else
        fill(vtkSmartPointer<vtkAOSDataArrayTemplate<float>>::New());
    });
  result->SetName("ImageScalars");
  return result;
}

// The values a read holds at its peak: the output arrays, the NonFiniteSample flags, and for
// .nii.gz the decompressed values (a .nii is mapped: its pages belong to the page cache). A
// dtifit set: the _V1 file is what the plan measured, with its five siblings 4 times as many
// values (3 + 3 + 3 + 1 + 1 + 1 against 3).
inline double PeakBytes(const Plan& plan, bool replace)
{
  const int fileBytes = nii::BytesPerValue(plan.header.datatype);
  const double voxels = static_cast<double>(plan.voxels);
  const double values = voxels * static_cast<double>(plan.perVoxel) * fileBytes *
    (plan.choice.layout == nii::Layout::EigenSet ? 4 : 1);
  const bool wide =
    plan.header.datatype == nii::Float64 || (!plan.IsTensor() && WideType(plan.header.datatype));
  const double output = plan.IsTensor()
    ? voxels * 10.0 * (plan.header.datatype == nii::Float64 ? 8 : 4)
    : voxels * static_cast<double>(plan.perVoxel) * std::max(wide ? 8 : 4, fileBytes);
  return output + (replace ? voxels : 0) + (plan.compressed ? values : 0);
}

// The tensors ("Tensors", "Mask") or the scalars of the files into `image`; false when the user
// aborted; throws std::bad_alloc when an array cannot be allocated.
inline bool FillArrays(const Plan& plan, const nii::Image& file,
  const std::unique_ptr<nii::Image> (&v)[3], const std::unique_ptr<nii::Image> (&l)[3],
  unsigned char* flags, NonFiniteCounter& bad, vtkAlgorithm* algorithm, vtkImageData* image)
{
  const vtkIdType points = static_cast<vtkIdType>(plan.voxels);
  bool completed = true;
  if (!plan.IsTensor())
  {
    image->GetPointData()->SetScalars(ReadScalars(plan, file, flags, bad, algorithm, completed));
    return completed;
  }
  const nii::Image* vectors[3] = { v[0].get(), v[1].get(), v[2].get() };
  const nii::Image* values[3] = { l[0].get(), l[1].get(), l[2].get() };
  auto convert = [&](auto tensors, auto mask)
  {
    tensors->SetName(dtivtk::kTensors);
    tensors->SetNumberOfComponents(9);
    dtivtk::AllocateTuples(tensors.GetPointer(), points);
    mask->SetName("Mask");
    dtivtk::AllocateTuples(mask.GetPointer(), points);
    using T = typename std::remove_pointer_t<decltype(tensors.GetPointer())>::ValueType;
    T* out = tensors->GetPointer(0);
    T* confidence = mask->GetPointer(0);
    if (plan.choice.layout == nii::Layout::EigenSet)
      completed = ConvertEigenSet(plan, vectors, values, out, confidence, flags, bad, algorithm);
    else
      DispatchStored(plan.header.datatype,
        [&](auto* tag)
        {
          using Stored = std::remove_pointer_t<decltype(tag)>;
          completed = ConvertFile<T, Stored>(plan, file, out, confidence, flags, bad, algorithm);
        });
    image->GetPointData()->SetTensors(tensors);
    image->GetPointData()->AddArray(mask);
  };
  if (plan.header.datatype == nii::Float64)
    convert(vtkSmartPointer<vtkDoubleArray>::New(), vtkSmartPointer<vtkDoubleArray>::New());
  else
    convert(vtkSmartPointer<vtkFloatArray>::New(), vtkSmartPointer<vtkFloatArray>::New());
  return completed;
}
} // namespace niftiio
} // namespace dtivtk
