// vtkDTIFiberSelectionCopy.cxx: parallel copies of tuple runs (vtkDTIFiberSelectionCopy.h).
#include "vtkDTIFiberSelectionCopy.h"

#include "vtkDTIArrayMemory.h"

#include <vtkAbstractArray.h>
#include <vtkDataArray.h>
#include <vtkDataSetAttributes.h>
#include <vtkInformation.h>
#include <vtkSMPTools.h>

#include <algorithm>
#include <cstring>

namespace dtivtk
{
namespace selection
{
namespace
{
// Runs cut into pieces of at most 256k tuples, so that one long run spreads over the threads
// (and so does the first touch of the new memory, which costs as much as the copy).
std::vector<TupleRun> Pieces(const std::vector<TupleRun>& runs)
{
  constexpr vtkIdType piece = 1 << 18;
  std::vector<TupleRun> pieces;
  for (const TupleRun& run : runs)
  {
    for (vtkIdType done = 0; done < run.count; done += piece)
    {
      pieces.push_back({ run.source + done, run.target + done, std::min(piece, run.count - done) });
    }
  }
  return pieces;
}
} // namespace

void AppendRun(std::vector<TupleRun>& runs, vtkIdType start, vtkIdType count)
{
  if (count <= 0)
  {
    return;
  }
  if (!runs.empty() && runs.back().source + runs.back().count == start)
  {
    runs.back().count += count;
    return;
  }
  const vtkIdType target = runs.empty() ? 0 : runs.back().target + runs.back().count;
  runs.push_back({ start, target, count });
}

vtkIdType TotalOf(const std::vector<TupleRun>& runs)
{
  return runs.empty() ? 0 : runs.back().target + runs.back().count;
}

vtkAbstractArray* NewCopyByRuns(vtkAbstractArray* source, const std::vector<TupleRun>& runs)
{
  vtkAbstractArray* target = source->NewInstance();
  target->SetName(source->GetName());
  target->SetNumberOfComponents(source->GetNumberOfComponents());
  target->CopyComponentNames(source);
  if (source->HasInformation())
  {
    target->CopyInformation(source->GetInformation(), /*deep=*/1);
  }
  const bool plain = source->HasStandardMemoryLayout() && vtkDataArray::SafeDownCast(source);
  if (!plain)
  {
    target->SetNumberOfTuples(TotalOf(runs));
  }
  else
  {
    try
    {
      dtivtk::AllocateTuples(target, TotalOf(runs)); // huge pages; std::bad_alloc when short
    }
    catch (...)
    {
      target->Delete();
      throw;
    }
  }
  if (plain)
  {
    // Plain memory (AOS numbers): memcpy the pieces in parallel.
    const std::size_t tupleBytes =
      static_cast<std::size_t>(source->GetDataTypeSize()) * source->GetNumberOfComponents();
    const char* from = static_cast<const char*>(source->GetVoidPointer(0));
    char* to = static_cast<char*>(target->GetVoidPointer(0));
    const std::vector<TupleRun> pieces = Pieces(runs);
    vtkSMPTools::For(0, static_cast<vtkIdType>(pieces.size()), [&](vtkIdType b, vtkIdType e) {
      for (vtkIdType p = b; p < e; ++p)
      {
        const TupleRun& r = pieces[p];
        std::memcpy(to + r.target * tupleBytes, from + r.source * tupleBytes, r.count * tupleBytes);
      }
    });
  }
  else
  {
    for (const TupleRun& r : runs) // strings, variants, implicit arrays: one run at a time
    {
      target->InsertTuples(r.target, r.count, r.source, source);
    }
  }
  return target;
}

void CopyAttributesByRuns(
  vtkDataSetAttributes* in, vtkDataSetAttributes* out, const std::vector<TupleRun>& runs)
{
  for (int i = 0; i < in->GetNumberOfArrays(); ++i)
  {
    vtkAbstractArray* source = in->GetAbstractArray(i);
    vtkAbstractArray* target = NewCopyByRuns(source, runs);
    const int index = out->AddArray(target);
    target->Delete();
    for (int attribute = 0; attribute < vtkDataSetAttributes::NUM_ATTRIBUTES; ++attribute)
    {
      if (in->GetAbstractAttribute(attribute) == source)
      {
        out->SetActiveAttribute(index, attribute);
      }
    }
  }
}
} // namespace selection
} // namespace dtivtk
