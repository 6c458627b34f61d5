// vtkDTINrrdReaderConvert.h: how vtkDTINrrdReader moves Teem's samples into VTK arrays
// (private to the reader): addressing of the file's array, per-voxel copies, rotations of
// vectors and tensors, NaN/Inf accounting, parallel blocks with progress, abort and
// out-of-memory handling.
#pragma once

#include "DTINrrdGeometry.h"
#include "vtkDTIArrayMemory.h"
#include "vtkDTIParallel.h"

#include <vtkAOSDataArrayTemplate.h>
#include <vtkAlgorithm.h>
#include <vtkDataArray.h>
#include <vtkSMPThreadLocal.h>
#include <vtkSMPTools.h>
#include <vtkSmartPointer.h>

#include <teem/nrrd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <new>
#include <utility>
#include <vector>

namespace dtivtk
{
namespace nrrdio
{
namespace nrrdcore = dti::nrrd;

/// The VTK type that holds a Teem sample type without loss (double for anything else).
inline int VtkTypeOf(int nrrdType)
{
  switch (nrrdType)
  {
    case nrrdTypeChar:
      return VTK_SIGNED_CHAR;
    case nrrdTypeUChar:
      return VTK_UNSIGNED_CHAR;
    case nrrdTypeShort:
      return VTK_SHORT;
    case nrrdTypeUShort:
      return VTK_UNSIGNED_SHORT;
    case nrrdTypeInt:
      return VTK_INT;
    case nrrdTypeUInt:
      return VTK_UNSIGNED_INT;
    case nrrdTypeLLong:
      return VTK_LONG_LONG;
    case nrrdTypeULLong:
      return VTK_UNSIGNED_LONG_LONG;
    case nrrdTypeFloat:
      return VTK_FLOAT;
    default:
      return VTK_DOUBLE;
  }
}

// Where sample (voxel p = i + nx (j + ny k), component c) lies in the file's array.
struct Addressing
{
  std::size_t dims[3];
  std::size_t spatialStride[3];
  std::size_t componentStride = 0;
  std::size_t components = 1;

  Addressing(const Nrrd* nrrd, const nrrdcore::Interpretation& g)
  {
    std::vector<std::size_t> stride(nrrd->dim, 1);
    for (unsigned int a = 1; a < nrrd->dim; ++a)
      stride[a] = stride[a - 1] * nrrd->axis[a - 1].size;
    for (int s = 0; s < 3; ++s)
    {
      this->dims[s] = g.dimensions[s];
      this->spatialStride[s] = g.spatialAxes[s] >= 0 ? stride[g.spatialAxes[s]] : 0;
    }
    if (g.componentAxis >= 0)
    {
      this->componentStride = stride[g.componentAxis];
    }
    this->components = g.components;
  }

  std::size_t Points() const { return this->dims[0] * this->dims[1] * this->dims[2]; }

  std::size_t Base(std::size_t p) const
  {
    const std::size_t i = p % this->dims[0];
    const std::size_t j = (p / this->dims[0]) % this->dims[1];
    const std::size_t k = p / (this->dims[0] * this->dims[1]);
    return i * this->spatialStride[0] + j * this->spatialStride[1] + k * this->spatialStride[2];
  }
};

template <typename T>
bool IsFiniteSample(T v)
{
  return std::isfinite(static_cast<double>(v));
}

// The readers' conversion loop (vtkDTIParallel.h's ForBlocks): blocks of about 200000 voxels,
// at most 20, progress from 0.2 (the file read) to 1. Every voxel is a pure function of the
// file, so threads do not matter; an allocation that fails in a worker thread comes back as
// std::bad_alloc, for RequestData to report.
template <typename Work>
bool ForBlocks(vtkAlgorithm* algorithm, std::size_t n, Work&& work)
{
  Blocks blocks = Blocks::Of(static_cast<vtkIdType>(n), 200000);
  blocks.progressFrom = 0.2;
  return dtivtk::ForBlocks(algorithm, static_cast<vtkIdType>(n), blocks, std::forward<Work>(work));
}

using dtivtk::AllocateTuples; // vtkDTIArrayMemory.h: throws std::bad_alloc instead of aborting

// Counts voxels with a NaN or Inf sample per thread.
struct NonFiniteCounter
{
  vtkSMPThreadLocal<vtkIdType> counts;
  NonFiniteCounter()
    : counts(0)
  {
  }
  vtkIdType Total()
  {
    vtkIdType total = 0;
    for (vtkIdType c : this->counts)
      total += c;
    return total;
  }
};

// Copies every component of every voxel in the file's sample type (scalars, lists, DWI).
template <typename T>
vtkSmartPointer<vtkDataArray> CopyComponents(const T* data, const Addressing& at, bool replace,
  unsigned char* flags, NonFiniteCounter& bad, vtkAlgorithm* algorithm)
{
  auto array = vtkSmartPointer<vtkAOSDataArrayTemplate<T>>::New();
  array->SetNumberOfComponents(static_cast<int>(at.components));
  AllocateTuples(array.GetPointer(), static_cast<vtkIdType>(at.Points()));
  T* out = array->GetPointer(0);
  const std::size_t nc = at.components;
  auto work = [&](vtkIdType begin, vtkIdType end) {
    vtkIdType& count = bad.counts.Local();
    for (vtkIdType p = begin; p < end; ++p)
    {
      const std::size_t base = at.Base(static_cast<std::size_t>(p));
      T* voxel = out + static_cast<std::size_t>(p) * nc;
      bool finite = true;
      for (std::size_t c = 0; c < nc; ++c)
      {
        voxel[c] = data[base + c * at.componentStride];
        finite = finite && IsFiniteSample(voxel[c]);
      }
      if (!finite)
      {
        ++count;
        if (replace)
          std::fill(voxel, voxel + nc, T(0));
      }
      if (flags)
        flags[p] = finite ? 0 : 1;
    }
  };
  if (!ForBlocks(algorithm, at.Points(), work))
  {
    return nullptr;
  }
  return array;
}

// Rotated vectors or tensors (and the mask), in float for float and integer files, in double
// for double files. A voxel with a NaN or Inf sample, or whose rotated values leave the output
// type's range, becomes 0 (kept only in replace mode: otherwise the caller drops the output).
template <typename T, typename Out>
bool ConvertOriented(const T* data, const Addressing& at, nrrdcore::Content content,
  const Eigen::Matrix3d& rotation, Out* values, Out* mask, unsigned char* flags,
  NonFiniteCounter& bad, vtkAlgorithm* algorithm)
{
  const bool tensor = nrrdcore::IsTensor(content);
  const int outComponents = tensor ? 9 : 3;
  const std::size_t nc = at.components;
  const double largest = static_cast<double>(std::numeric_limits<Out>::max());
  auto work = [&](vtkIdType begin, vtkIdType end) {
    vtkIdType& count = bad.counts.Local();
    double in[10];
    double out[9];
    for (vtkIdType p = begin; p < end; ++p)
    {
      const std::size_t base = at.Base(static_cast<std::size_t>(p));
      bool finite = true;
      for (std::size_t c = 0; c < nc; ++c)
      {
        in[c] = static_cast<double>(data[base + c * at.componentStride]);
        finite = finite && std::isfinite(in[c]);
      }
      double confidence = 1.0;
      if (finite)
      {
        if (tensor)
        {
          nrrdcore::ConvertTensor(in, content, rotation, out, confidence);
        }
        else
        {
          Eigen::Map<Eigen::Vector3d> rotated(out);
          rotated = rotation * Eigen::Vector3d(in[0], in[1], in[2]);
        }
        // A finite float near its largest value can leave the float range once rotated
        // (found by the fuzzer): such a voxel counts as non-finite too.
        for (int c = 0; c < outComponents; ++c)
          finite = finite && std::abs(out[c]) <= largest;
      }
      if (!finite)
      {
        ++count;
        std::fill(out, out + outComponents, 0.0);
        confidence = 0.0;
      }
      for (int c = 0; c < outComponents; ++c)
        values[outComponents * p + c] = static_cast<Out>(out[c]);
      if (mask)
        mask[p] = static_cast<Out>(confidence);
      if (flags)
        flags[p] = finite ? 0 : 1;
    }
  };
  return ForBlocks(algorithm, at.Points(), work);
}

template <typename Fn>
void DispatchType(int nrrdType, const void* data, Fn&& fn)
{
  switch (nrrdType)
  {
    case nrrdTypeChar:
      fn(static_cast<const signed char*>(data));
      break;
    case nrrdTypeUChar:
      fn(static_cast<const unsigned char*>(data));
      break;
    case nrrdTypeShort:
      fn(static_cast<const short*>(data));
      break;
    case nrrdTypeUShort:
      fn(static_cast<const unsigned short*>(data));
      break;
    case nrrdTypeInt:
      fn(static_cast<const int*>(data));
      break;
    case nrrdTypeUInt:
      fn(static_cast<const unsigned int*>(data));
      break;
    case nrrdTypeLLong:
      fn(static_cast<const long long*>(data));
      break;
    case nrrdTypeULLong:
      fn(static_cast<const unsigned long long*>(data));
      break;
    case nrrdTypeFloat:
      fn(static_cast<const float*>(data));
      break;
    default:
      fn(static_cast<const double*>(data));
      break;
  }
}

} // namespace nrrdio
} // namespace dtivtk
