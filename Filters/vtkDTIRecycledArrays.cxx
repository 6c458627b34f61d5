#include "vtkDTIRecycledArrays.h"

#include <vtkAOSDataArrayTemplate.h>
#include <vtkBuffer.h>
#include <vtkDataArray.h>
#include <vtkInformation.h>

#include <algorithm>
#include <cstring>

namespace dtivtk
{
namespace
{
// The storage of an AOS array (a protected member: reached through a pointer to member formed
// in a derived class, which C++ allows).
template <typename T>
struct BufferOf : vtkAOSDataArrayTemplate<T>
{
  static vtkBuffer<T>* Get(vtkAOSDataArrayTemplate<T>* a) { return a->*(&BufferOf::Buffer); }
};

template <typename T>
bool SoleBuffer(vtkAbstractArray* a)
{
  auto* aos = vtkAOSDataArrayTemplate<T>::FastDownCast(a);
  return aos && BufferOf<T>::Get(aos)->GetReferenceCount() == 1;
}

// True when `a` (held by the caller's one reference) is seen by nobody else: neither the array
// object nor its memory, which vtkAOSDataArrayTemplate::ShallowCopy shares between arrays (as
// vtkCellArray::SetData does when it converts id arrays to its storage type).
bool NobodyElseHolds(vtkAbstractArray* a)
{
  if (a->GetReferenceCount() != 1)
  {
    return false;
  }
  switch (a->GetDataType())
  {
    vtkTemplateMacro(return SoleBuffer<VTK_TT>(a));
    default:
      return false;
  }
}
} // namespace

vtkSmartPointer<vtkAbstractArray> RecycledArrays::Take(
  vtkAbstractArray* like, int components, vtkIdType tuples)
{
  for (auto it = this->Kept.begin(); it != this->Kept.end(); ++it)
  {
    vtkAbstractArray* kept = *it;
    // Only plain (AOS) arrays, whose SetNumberOfTuples keeps the buffer when the size is the
    // same; only one nobody else holds (the list's own reference is the last).
    if (kept->GetArrayType() != vtkAbstractArray::AoSDataArrayTemplate ||
      !NobodyElseHolds(kept) || std::strcmp(kept->GetClassName(), like->GetClassName()) != 0 ||
      kept->GetNumberOfComponents() != components || kept->HasAComponentName())
    {
      continue;
    }
    vtkSmartPointer<vtkAbstractArray> array = kept;
    this->Kept.erase(it);
    array->SetName(nullptr);
    if (array->HasInformation())
    {
      array->GetInformation()->Clear(); // e.g. cached ranges of the old values
    }
    if (auto* data = vtkDataArray::SafeDownCast(array))
    {
      data->SetLookupTable(nullptr);
    }
    array->SetNumberOfTuples(tuples);
    // New values follow: lookups and cached ranges must not serve the old ones.
    array->DataChanged();
    array->Modified();
    return array;
  }
  vtkSmartPointer<vtkAbstractArray> array;
  array.TakeReference(like->NewInstance());
  array->SetNumberOfComponents(components);
  array->SetNumberOfTuples(tuples);
  return array;
}

void RecycledArrays::Keep(vtkAbstractArray* array)
{
  if (array && std::find(this->Kept.begin(), this->Kept.end(), array) == this->Kept.end())
  {
    this->Kept.emplace_back(array);
  }
}
} // namespace dtivtk
