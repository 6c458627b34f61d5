// vtkDTIFiberSelectionCopy.h: copies runs of tuples (consecutive source ids to consecutive
// target ids) of every array of a point or cell data into a new one, in parallel where the
// arrays are plain memory (private to vtkDTIFiberSelection).
#pragma once

#include <vtkType.h>

#include <vector>

class vtkAbstractArray;
class vtkDataSetAttributes;

namespace dtivtk
{
namespace selection
{
/// Source tuples [source, source + count) go to target tuples [target, target + count).
struct TupleRun
{
  vtkIdType source = 0;
  vtkIdType target = 0;
  vtkIdType count = 0;
};

/// Appends source tuples [start, start + count) after the runs so far (merged with the last
/// run when they continue it).
void AppendRun(std::vector<TupleRun>& runs, vtkIdType start, vtkIdType count);

/// The number of target tuples the runs fill.
vtkIdType TotalOf(const std::vector<TupleRun>& runs);

/// A new array of the same class, name, components, component names and information as
/// `source`, with TotalOf(runs) tuples copied by the runs. Throws std::bad_alloc when the
/// memory is not there (vtkDTIArrayMemory.h), after deleting what it made.
vtkAbstractArray* NewCopyByRuns(vtkAbstractArray* source, const std::vector<TupleRun>& runs);

/// Every array of `in` copied into `out` by the runs, with the same active attributes.
void CopyAttributesByRuns(
  vtkDataSetAttributes* in, vtkDataSetAttributes* out, const std::vector<TupleRun>& runs);
} // namespace selection
} // namespace dtivtk
