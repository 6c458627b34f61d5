// vtkDTIRecycledArrays.h: the arrays a filter made for its previous output, kept so that its next
// execution can write into their memory instead of new memory, when nobody else holds them any
// more.
//
// Why: on a first touch, new memory costs a page fault and the kernel's zeroing of the page (on
// the project's VM ~9 GB/s even with huge pages: the 200 MB that a spiral curl of a million
// resampled vertices writes cost ~20 ms of CPU, a sixth of the execution). Before RequestData
// the executive releases the previous output's arrays (vtkDataObject::PrepareForNewData); the
// filter's own references (Keep) then hold their memory. An array is taken again only if this
// list holds the one reference left to it (vtkObject reference count 1): then no other object,
// no downstream filter, representation or Python variable, can see its contents change. In the
// GUI a representation still holds the previous output while the filter runs, so there nothing
// is taken and new arrays are made, as without this class; the kept arrays are the current
// output's own, so keeping them costs no memory while the output lives.
#pragma once

#include <vtkAbstractArray.h>
#include <vtkSmartPointer.h>

#include <vector>

namespace dtivtk
{
class RecycledArrays
{
public:
  /// An array of the same class as `like` with `components` components and `tuples` tuples:
  /// a kept one nobody else holds (its old values still in it, to be overwritten; name and
  /// information cleared; none with component names is taken), else a new instance. The kept array is no
  /// longer kept (Keep it again once it is in the output).
  vtkSmartPointer<vtkAbstractArray> Take(vtkAbstractArray* like, int components, vtkIdType tuples);

  /// Keeps one reference to `array` (a new array of this filter's output; not an input's),
  /// until the next Take that matches it or Forget.
  void Keep(vtkAbstractArray* array);

  /// Drops every kept array.
  void Forget() { this->Kept.clear(); }

private:
  std::vector<vtkSmartPointer<vtkAbstractArray>> Kept;
};
} // namespace dtivtk
