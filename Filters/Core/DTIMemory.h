// DTIMemory.h: large blocks of memory that are cheap to touch for the first time and to grow.
//
// Fresh memory is expensive to touch for the first time with 4 KiB pages (0.4 GB/s on the
// 2-core VM of docs/, against 5-10 GB/s with 2 MiB pages: Testing/Benchmarks/first_touch.c),
// and the plugin's outputs (and the tracker's copy of a volume) are large blocks of fresh
// memory. On Linux each block is an anonymous mapping of its own, from 2 MiB on aligned to
// 2 MiB and advised to use transparent huge pages, zero until written, grown with mremap (the
// kernel moves page tables: nothing is copied, where realloc on glibc's heap copies); its length
// is kept in a header page before the values, for FreeMemory. Elsewhere: realloc and free (not
// zeroed).
#pragma once

#include <cstddef>

namespace dti
{
/// A block of at least `bytes` holding the first bytes of `values` (null: a new block, zero on
/// Linux), or null when the memory is not there (then `values` is untouched and still valid).
void* GrowMemory(void* values, std::size_t bytes);

/// Frees a block of GrowMemory (null is allowed).
void FreeMemory(void* values);

/// Deleter for std::unique_ptr of GrowMemory blocks.
struct MemoryDeleter
{
  void operator()(void* values) const { FreeMemory(values); }
};
} // namespace dti
