#include "vtkDTIFiberOutput.h"

#include "vtkDTIArrayMemory.h"
#include "vtkDTIMemoryBudget.h"
#include "vtkDTITensorArrays.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <type_traits>

namespace dtivtk
{

FiberOutput::FiberOutput(const FiberOutputOptions& options)
  : Options(options)
{
}

double FiberOutput::Bytes() const
{
  const double size = this->Options.doublePrecision ? sizeof(double) : sizeof(float);
  const double perPoint = size *
      (3 + (this->Options.tensors ? 6 : 0) + (this->Options.fa ? 1 : 0) +
        (this->Options.arcLength ? 1 : 0)) +
    sizeof(std::int32_t);
  const double perFiber = 3 * sizeof(vtkIdType) + sizeof(double) + 2;
  return perPoint * static_cast<double>(this->PointCount()) + perFiber * this->FiberCount();
}

template <class T>
bool FiberOutput::Grow(PointColumns<T>& c, std::size_t n)
{
  const FiberOutputOptions& o = this->Options;
  bool ok = c.points.Reserve(3 * n) && (!o.tensors || c.tensors.Reserve(6 * n)) &&
    (!o.fa || c.fa.Reserve(n)) && (!o.arcLength || c.arc.Reserve(n));
  if (ok)
  {
    c.points.Resize(3 * n);
    c.tensors.Resize(o.tensors ? 6 * n : 0);
    c.fa.Resize(o.fa ? n : 0);
    c.arc.Resize(o.arcLength ? n : 0);
  }
  return ok;
}

template <class T>
void FiberOutput::Copy(PointColumns<T>& c, const FiberRecord& record, std::size_t at)
{
  const dti::FiberBuffer& b = *record.buffer;
  const std::size_t from = record.result.firstPoint, n = record.result.pointCount;
  // Converting copies: double to T rounds to nearest once; double to double is exact.
  std::copy_n(b.points.data() + 3 * from, 3 * n, c.points.Data() + 3 * at);
  if (this->Options.tensors)
    std::copy_n(b.tensors.data() + 6 * from, 6 * n, c.tensors.Data() + 6 * at);
  if (this->Options.fa)
    std::copy_n(b.fa.data() + from, n, c.fa.Data() + at);
  if (this->Options.arcLength)
    std::copy_n(b.arcLength.data() + from, n, c.arc.Data() + at);
}

bool FiberOutput::AppendBlock(
  vtkIdType first, const std::vector<FiberRecord>& records, std::string& why)
{
  const vtkIdType before = this->PointCount();
  const double bytesBefore = this->Bytes();
  if (this->StartBudget < 0.0) // what the execution may allocate in all, before the output
    this->StartBudget = static_cast<double>(MemoryBudget());
  vtkIdType total = before;
  this->Destination.assign(records.size(), std::numeric_limits<std::size_t>::max());
  for (std::size_t i = 0; i < records.size(); ++i)
  {
    const dti::FiberResult& r = records[i].result;
    this->steps += r.steps;
    this->retried += r.rejectedSteps;
    if (!r.kept)
    {
      if (r.tooShort)
        ++this->shortFibers;
      else
        ++this->rejected[std::min<int>(static_cast<int>(r.rejection), dti::kTerminationCount)];
      continue;
    }
    this->Destination[i] = static_cast<std::size_t>(total);
    total += static_cast<vtkIdType>(r.pointCount);
    this->Offsets.push_back(total);
    this->SeedIds.push_back(first + static_cast<vtkIdType>(i));
    this->Lengths.push_back(r.length);
    this->Reasons.push_back(static_cast<unsigned char>(r.startReason));
    this->Reasons.push_back(static_cast<unsigned char>(r.endReason));
    this->keptSteps += r.steps;
    this->errorSum += r.errorSum;
    this->errorMax = std::max(this->errorMax, r.errorMax);
  }
  if (total == before)
    return true;
  // The growth of this block (with the columns' x1.5 slack) against the memory left now.
  // and the whole output against the budget at the start: the budget forced by
  // DTIFIBERS_MEMORY_LIMIT_MB does not shrink as the output grows, so checking only the growth
  // let a 200 MiB budget grow a 1.2 GB output.
  const double growth = 1.5 * (this->Bytes() - bytesBefore);
  if (this->Bytes() > this->StartBudget)
  {
    why = "the fibers' output (" + std::to_string(total) + " points so far, " +
      FormatBytes(this->Bytes()) + ") outgrew the memory budget of " +
      FormatBytes(this->StartBudget) + " (80% of the free memory or of the address-space "
      "limit; the environment variable DTIFIBERS_MEMORY_LIMIT_MB changes it); lower "
      "MaximumLength or the number of seeds";
    return false;
  }
  if (!FitsMemoryBudget(growth,
        "The fibers' output (" + std::to_string(total) + " points so far, " +
          FormatBytes(this->Bytes()) + ")",
        why))
    return false;
  const bool grown = this->Options.doublePrecision
    ? this->Grow(this->Double, static_cast<std::size_t>(total))
    : this->Grow(this->Single, static_cast<std::size_t>(total));
  if (!grown)
  {
    why = "out of memory while growing the fibers' output to " + std::to_string(total) +
      " points (" + FormatBytes(this->Bytes()) + ")";
    return false;
  }
  vtkSMPTools::For(0, static_cast<vtkIdType>(records.size()), [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType i = b; i < e; ++i)
    {
      const std::size_t at = this->Destination[static_cast<std::size_t>(i)];
      if (at == std::numeric_limits<std::size_t>::max())
        continue;
      if (this->Options.doublePrecision)
        this->Copy(this->Double, records[static_cast<std::size_t>(i)], at);
      else
        this->Copy(this->Single, records[static_cast<std::size_t>(i)], at);
    }
  });
  return true;
}

bool FiberOutput::ReserveFor(vtkIdType points)
{
  const std::size_t n = static_cast<std::size_t>(std::max<vtkIdType>(points, 0));
  const std::size_t size = static_cast<std::size_t>(this->PointCount());
  auto reserve = [&](auto& c) {
    const FiberOutputOptions& o = this->Options;
    bool ok = c.points.Reserve(3 * n) && (!o.tensors || c.tensors.Reserve(6 * n)) &&
      (!o.fa || c.fa.Reserve(n)) && (!o.arcLength || c.arc.Reserve(n));
    return ok && size <= n;
  };
  return this->Options.doublePrecision ? reserve(this->Double) : reserve(this->Single);
}

void FiberOutput::Tensor(vtkIdType i, double t[6]) const
{
  for (int c = 0; c < 6; ++c)
    t[c] = this->Options.doublePrecision ? this->Double.tensors.Data()[6 * i + c]
                                         : this->Single.tensors.Data()[6 * i + c];
}

namespace
{
template <class T>
using ArrayOf = typename std::conditional<std::is_same<T, float>::value, vtkFloatArray,
  vtkDoubleArray>::type;

// A VTK array that takes ownership of the column's memory (no copy).
template <class T>
vtkSmartPointer<ArrayOf<T>> Adopt(Column<T>& column, const char* name, int components)
{
  auto a = vtkSmartPointer<ArrayOf<T>>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  const vtkIdType size = static_cast<vtkIdType>(column.Size());
  if (T* values = column.Release())
    AdoptMemory(a, values, size);
  return a;
}

// Offsets and connectivity 0 .. n - 1, in 32 bits while they fit.
template <class IdArray>
void SetLines(vtkPolyData* output, const std::vector<vtkIdType>& offsets)
{
  using Id = typename IdArray::ValueType;
  vtkNew<IdArray> o, c;
  o->SetNumberOfTuples(static_cast<vtkIdType>(offsets.size()));
  std::transform(offsets.begin(), offsets.end(), o->GetPointer(0),
    [](vtkIdType v) { return static_cast<Id>(v); });
  const vtkIdType n = offsets.back();
  AllocateTuples(c, n); // huge pages; std::bad_alloc instead of VTK's abort
  Id* ids = c->GetPointer(0);
  vtkSMPTools::For(0, n, [ids](vtkIdType b, vtkIdType e) {
    for (vtkIdType i = b; i < e; ++i)
      ids[i] = static_cast<Id>(i);
  });
  vtkNew<vtkCellArray> lines;
  lines->SetData(o, c);
  output->SetLines(lines);
}
} // namespace

template <class T>
void FiberOutput::MoveColumns(PointColumns<T>& c, vtkPolyData* output, bool keepTensors)
{
  vtkNew<vtkPoints> points;
  points->SetData(Adopt(c.points, "Points", 3));
  output->SetPoints(points);
  vtkPointData* pd = output->GetPointData();
  if (this->Options.tensors && keepTensors)
    pd->SetTensors(Adopt(c.tensors, kTensors, 6));
  FreeMemory(c.tensors.Release()); // dropped: only the eigen outputs needed them
  if (this->Options.arcLength)
    pd->AddArray(Adopt(c.arc, kArcLength, 1));
  if (this->Options.fa)
  {
    pd->AddArray(Adopt(c.fa, kFA, 1));
    pd->SetActiveScalars(kFA);
  }
}

void FiberOutput::MoveTo(vtkPolyData* output, bool keepTensors)
{
  if (this->Options.doublePrecision)
    this->MoveColumns(this->Double, output, keepTensors);
  else
    this->MoveColumns(this->Single, output, keepTensors);
  if (this->Offsets.back() <= std::numeric_limits<std::int32_t>::max())
    SetLines<vtkTypeInt32Array>(output, this->Offsets);
  else
    SetLines<vtkTypeInt64Array>(output, this->Offsets);

  const vtkIdType fibers = this->FiberCount();
  vtkCellData* cd = output->GetCellData();
  vtkNew<vtkIdTypeArray> fiberId, seedId;
  fiberId->SetName(kFiberId);
  fiberId->SetNumberOfTuples(fibers);
  std::iota(fiberId->GetPointer(0), fiberId->GetPointer(0) + fibers, vtkIdType(0));
  seedId->SetName(kSeedId);
  seedId->SetNumberOfTuples(fibers);
  std::copy(this->SeedIds.begin(), this->SeedIds.end(), seedId->GetPointer(0));
  vtkNew<vtkDoubleArray> length;
  length->SetName(kLength);
  length->SetNumberOfTuples(fibers);
  std::copy(this->Lengths.begin(), this->Lengths.end(), length->GetPointer(0));
  vtkNew<vtkUnsignedCharArray> reasons;
  reasons->SetName(kTerminationReason);
  reasons->SetNumberOfComponents(2);
  reasons->SetComponentName(0, "Start");
  reasons->SetComponentName(1, "End");
  reasons->SetNumberOfTuples(fibers);
  std::copy(this->Reasons.begin(), this->Reasons.end(), reasons->GetPointer(0));
  cd->AddArray(fiberId);
  cd->AddArray(seedId);
  cd->AddArray(length);
  cd->AddArray(reasons);
  this->Offsets.assign(1, 0);
  std::vector<vtkIdType>().swap(this->SeedIds);
  std::vector<double>().swap(this->Lengths);
  std::vector<unsigned char>().swap(this->Reasons);
}
} // namespace dtivtk
