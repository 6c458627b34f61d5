// vtkDTISpiralCurlInternals.h: the helpers of vtkDTISpiralCurl.cxx and vtkDTISpiralCurlChecks.cxx
// (not installed): reading tuples fast, output arrays whose allocation failure can be caught,
// huge pages for fresh buffers, carrying point arrays over the curl vertices, and parallel loops
// in blocks that report progress, can be aborted and never let an exception out of a worker
// thread.
#pragma once

#include "DTISpiralCurl.h"
#include "vtkDTIArrayMemory.h"
#include "vtkDTIParallel.h"
#include "vtkDTISpiralCurl.h"

#include <vtkAOSDataArrayTemplate.h>
#include <vtkAbstractArray.h>
#include <vtkCompositeDataIterator.h>
#include <vtkBitArray.h>
#include <vtkDataArray.h>
#include <vtkMath.h>
#include <vtkPointData.h>
#include <vtkSMPTools.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

namespace dtivtk
{
namespace curl
{
// Reads points and tensors without a virtual call per tuple when the array is a plain (AOS)
// double or float array, which is what readers and filters make; other arrays go through
// vtkDataArray::GetTuple.
struct TupleReader
{
  vtkDataArray* array = nullptr;
  const double* doubles = nullptr;
  const float* floats = nullptr;
  int components = 0;

  explicit TupleReader(vtkDataArray* a)
    : array(a)
    , components(a->GetNumberOfComponents())
  {
    if (a->GetNumberOfTuples() > 0)
    {
      if (auto* d = vtkAOSDataArrayTemplate<double>::FastDownCast(a))
        doubles = d->GetPointer(0);
      else if (auto* f = vtkAOSDataArrayTemplate<float>::FastDownCast(a))
        floats = f->GetPointer(0);
    }
  }

  // Tuple i; `buffer` (components values) is used unless the doubles are read in place.
  const double* Read(vtkIdType i, double* buffer) const
  {
    if (doubles)
      return doubles + i * components;
    if (floats)
    {
      const float* f = floats + i * components;
      for (int c = 0; c < components; ++c)
        buffer[c] = f[c];
      return buffer;
    }
    array->GetTuple(i, buffer);
    return buffer;
  }
};

using dtivtk::AllocateTuples; // vtkDTIArrayMemory.h: catchable, huge pages

// Carries one numeric AOS point array over the curl vertices of one fiber: vertex k of the fiber
// is input vertex ids[sources[k].first] or, with weight w > 0, interpolated towards the next
// one, rounded for integer types as vtkDataArray::InterpolateTuple does. Typed loops: the virtual
// per-tuple calls of the generic path cost as much as an eigen-analysis.
using CarryFiberFunction = void (*)(const void* in, void* out, int components,
  const vtkIdType* ids, const dti::curl::Source* sources, vtkIdType start, vtkIdType m);

template <typename T, int Components>
void CarryFiber(const void* in, void* out, int runtimeComponents, const vtkIdType* ids,
  const dti::curl::Source* sources, vtkIdType start, vtkIdType m)
{
  // A fixed component count (the common 1, 3 and 9) unrolls the loops over components.
  const int components = Components > 0 ? Components : runtimeComponents;
  const T* x = static_cast<const T*>(in);
  T* o = static_cast<T*>(out) + start * components;
  for (vtkIdType k = 0; k < m; ++k, o += components)
  {
    const double w = sources[k].weight;
    const T* a = x + ids[sources[k].first] * components;
    if (w > 0.0)
    {
      const T* b = x + ids[sources[k].first + 1] * components;
      for (int c = 0; c < components; ++c)
      {
        vtkMath::RoundDoubleToIntegralIfNecessary(
          static_cast<double>(a[c]) * (1.0 - w) + static_cast<double>(b[c]) * w, o + c);
      }
    }
    else
    {
      for (int c = 0; c < components; ++c)
        o[c] = a[c];
    }
  }
}

template <typename T>
CarryFiberFunction CarryFiberOf(int components)
{
  switch (components)
  {
    case 1:
      return &CarryFiber<T, 1>;
    case 3:
      return &CarryFiber<T, 3>;
    case 9:
      return &CarryFiber<T, 9>;
    default:
      return &CarryFiber<T, 0>;
  }
}

// The typed carry of `in` into `out` (same type), or null when either is not an AOS array of a
// numeric type (those take the generic path).
inline CarryFiberFunction CarryFunctionOf(vtkAbstractArray* in, vtkAbstractArray* out)
{
  if (in->GetArrayType() != vtkAbstractArray::AoSDataArrayTemplate ||
    out->GetArrayType() != vtkAbstractArray::AoSDataArrayTemplate ||
    in->GetDataType() != out->GetDataType() || in->GetNumberOfTuples() == 0 ||
    out->GetNumberOfTuples() == 0)
  {
    return nullptr;
  }
  switch (in->GetDataType())
  {
    vtkTemplateMacro(return CarryFiberOf<VTK_TT>(in->GetNumberOfComponents()));
    default:
      return nullptr;
  }
}

struct Carried
{
  vtkAbstractArray* in = nullptr;
  vtkSmartPointer<vtkAbstractArray> out;
  vtkDataArray* inData = nullptr;  // numeric and parallel-safe, else null
  vtkDataArray* outData = nullptr;
  CarryFiberFunction carry = nullptr; // typed path (AOS arrays), else the virtual tuple calls
  const void* inPointer = nullptr;
  void* outPointer = nullptr;
};

// The output arrays of the carried point arrays of `inPD`, `total` tuples each; anySerial: some
// array takes the generic (serial) path.
inline std::vector<Carried> CarriedArrays(vtkPointData* inPD, vtkIdType total, bool& anySerial)
{
  std::vector<Carried> carried;
  for (int a = 0; a < inPD->GetNumberOfArrays(); ++a)
  {
    Carried k;
    k.in = inPD->GetAbstractArray(a); // an input "Displacement" is replaced by ours, by name
    k.out.TakeReference(k.in->NewInstance());
    k.out->SetName(k.in->GetName());
    k.out->SetNumberOfComponents(k.in->GetNumberOfComponents());
    k.out->CopyComponentNames(k.in);
    AllocateTuples(k.out, total);
    if (vtkDataArray::SafeDownCast(k.in) && !vtkBitArray::SafeDownCast(k.in))
    {
      k.inData = vtkDataArray::SafeDownCast(k.in);
      k.outData = vtkDataArray::SafeDownCast(k.out);
      k.carry = CarryFunctionOf(k.in, k.out);
      if (k.carry)
      {
        k.inPointer = k.in->GetVoidPointer(0);
        k.outPointer = k.out->GetVoidPointer(0);
      }
    }
    anySerial = anySerial || !k.inData;
    carried.push_back(k);
  }
  return carried;
}

// Carries a numeric array that is not AOS (or of another type than its output) over the curl
// vertices of one fiber through vtkDataArray's virtual tuple calls (as CarryFiber does).
inline void CarryGeneric(const Carried& array, const vtkIdType* ids,
  const dti::curl::Source* sources, vtkIdType start, vtkIdType m)
{
  for (vtkIdType k = 0; k < m; ++k)
  {
    const dti::curl::Source& source = sources[k];
    const vtkIdType a = ids[source.first];
    if (source.weight > 0.0)
      array.outData->InterpolateTuple(
        start + k, a, array.inData, ids[source.first + 1], array.inData, source.weight);
    else
      array.outData->SetTuple(start + k, a, array.inData);
  }
}

/// "block 'name' (flat index i)", as ParaView's Multiblock Inspector shows it, for errors.
std::string BlockName(vtkCompositeDataIterator* it);

using dtivtk::GuardedFor; // vtkDTIParallel.h

// Blocks of fibers run one after the other, each in parallel: progress and abort in between.
// Each block is cut into kChunksPerBlock chunks that the threads take in turn (vtkSMPTools'
// default, 4 per thread, left a thread idle for up to a chunk at the end of every block: about
// a tenth of the helix fibers' analysis on 2 threads when measured, a third of that with 64
// chunks). With the fibers' vertex offsets the blocks are cut by vertex count, at least one per
// kVerticesPerBlock vertices (a small fraction of a second of analysis) while each
// keeps kFibersPerBlock fibers to share out: few long fibers report progress and can be
// aborted too (a single fiber is never split: its analysis runs along it).
constexpr vtkIdType kChunksPerBlock = 64;
constexpr vtkIdType kVerticesPerBlock = 250000;
constexpr vtkIdType kFibersPerBlock = 8;
template <typename Work>
bool InBlocks(vtkDTISpiralCurl* self, vtkIdType n, double progressFrom, double progressTo,
  vtkIdType blockCount, Work&& work, const std::vector<vtkIdType>* offsets = nullptr)
{
  vtkIdType blocks = std::max<vtkIdType>(1, std::min<vtkIdType>(blockCount, n / 1000));
  const vtkIdType total = offsets ? offsets->back() : 0;
  if (offsets)
  {
    blocks = std::max(blocks, std::min(total / kVerticesPerBlock, n / kFibersPerBlock));
  }
  // Fiber b * n / blocks, or the first fiber at or after vertex b * total / blocks.
  dtivtk::Blocks split;
  split.count = blocks;
  split.progressFrom = progressFrom;
  split.progressTo = progressTo;
  split.chunksPerBlock = kChunksPerBlock;
  if (offsets)
    split.start = [&](vtkIdType b) -> vtkIdType {
      const vtkIdType vertex = static_cast<vtkIdType>(static_cast<double>(total) * b / blocks);
      return std::lower_bound(offsets->begin(), offsets->end() - 1, vertex) - offsets->begin();
    };
  return dtivtk::ForBlocks(self, n, split, std::forward<Work>(work));
}
} // namespace curl
} // namespace dtivtk
