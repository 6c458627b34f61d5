// vtkDTIArrayMemory.h: the memory of the plugin's large output arrays, in one place.
//
// Two reasons not to let VTK allocate it:
// - VTK's own allocation (SetNumberOfTuples) prints "Unable to allocate" and calls abort() when
//   memory runs out in Debian's build of ParaView, which nothing can catch: a user's unsaved work
//   is lost with it. Memory from here fails with std::bad_alloc (AllocateTuples) or nullptr
//   (GrowMemory), which the filters turn into an error message.
// - Fresh memory is expensive to touch for the first time with 4 KiB pages, and outputs are the
//   one large block of fresh memory a filter writes: the blocks are those of the core's
//   DTIMemory.h (huge pages, grown without a copy); FreeMemory is the VTK array's free function.
#pragma once

#include <vtkType.h>

#include <cstddef>

class vtkAbstractArray;

namespace dtivtk
{
/// A block of at least `bytes` holding the first bytes of `values` (null: a new block), or
/// null when the memory is not there (then `values` is untouched and still valid).
void* GrowMemory(void* values, std::size_t bytes);

/// Frees a block of GrowMemory (null is allowed).
void FreeMemory(void* values);

/// Gives a numeric (AOS) `array` `tuples` tuples of memory from GrowMemory, freed by the array;
/// throws std::bad_alloc when it is not there. Other arrays (strings, bits) allocate with new,
/// which throws by itself.
void AllocateTuples(vtkAbstractArray* array, vtkIdType tuples);

/// Hands `count` values of a GrowMemory block to a numeric (AOS) `array`, without a copy.
void AdoptMemory(vtkAbstractArray* array, void* values, vtkIdType count);
} // namespace dtivtk
