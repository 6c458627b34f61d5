#include "vtkDTIArrayMemory.h"

#include <vtkAbstractArray.h>

#include <cstdlib>
#include <limits>
#include <new>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace dtivtk
{
namespace
{
#ifdef __linux__
constexpr std::size_t kHeader = 4096; // one page: the values stay page-aligned

std::size_t MappingLength(std::size_t bytes)
{
  return (kHeader + bytes + 4095) & ~static_cast<std::size_t>(4095);
}
#endif
} // namespace

void* GrowMemory(void* values, std::size_t bytes)
{
#ifdef __linux__
  if (bytes > std::numeric_limits<std::size_t>::max() - 2 * kHeader)
    return nullptr;
  const std::size_t length = MappingLength(bytes);
  void* base = MAP_FAILED;
  if (!values)
    base = mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  else
  {
    void* old = static_cast<char*>(values) - kHeader;
    base = mremap(old, *static_cast<std::size_t*>(old), length, MREMAP_MAYMOVE);
  }
  if (base == MAP_FAILED)
    return nullptr;
  madvise(base, length, MADV_HUGEPAGE); // advice only: ignored where THP is off
  *static_cast<std::size_t*>(base) = length;
  return static_cast<char*>(base) + kHeader;
#else
  return std::realloc(values, bytes);
#endif
}

void FreeMemory(void* values)
{
  if (!values)
    return;
#ifdef __linux__
  void* base = static_cast<char*>(values) - kHeader;
  munmap(base, *static_cast<std::size_t*>(base));
#else
  std::free(values);
#endif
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
