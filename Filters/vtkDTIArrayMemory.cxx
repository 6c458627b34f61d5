#include "vtkDTIArrayMemory.h"

#include "DTIMemory.h"

#include <vtkAbstractArray.h>

#include <cstddef>
#include <limits>
#include <new>

namespace dtivtk
{
void* GrowMemory(void* values, std::size_t bytes)
{
  return dti::GrowMemory(values, bytes);
}

void FreeMemory(void* values)
{
  dti::FreeMemory(values);
}

void AdoptMemory(vtkAbstractArray* array, void* values, vtkIdType count)
{
  array->SetVoidArray(values, count, 0, vtkAbstractArray::VTK_DATA_ARRAY_USER_DEFINED);
  array->SetArrayFreeFunction(FreeMemory);
}

void AllocateTuples(vtkAbstractArray* array, vtkIdType tuples)
{
  const vtkIdType values = tuples * array->GetNumberOfComponents();
  if (array->GetArrayType() != vtkAbstractArray::AoSDataArrayTemplate || values <= 0)
  {
    array->SetNumberOfTuples(tuples);
    return;
  }
  const std::size_t size = static_cast<std::size_t>(array->GetDataTypeSize());
  if (static_cast<std::size_t>(values) > std::numeric_limits<std::size_t>::max() / size)
    throw std::bad_alloc();
  void* memory = GrowMemory(nullptr, static_cast<std::size_t>(values) * size);
  if (!memory)
    throw std::bad_alloc();
  AdoptMemory(array, memory, values);
}
} // namespace dtivtk
