// DTIMemory.cxx: see DTIMemory.h.
#include "DTIMemory.h"

#include <cstdint>
#include <cstdlib>
#include <limits>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace dti
{
namespace
{
#ifdef __linux__
constexpr std::size_t kHeader = 4096; // one page: the values stay page-aligned

constexpr std::size_t kHuge = std::size_t(2) << 20;

std::size_t MappingLength(std::size_t bytes)
{
  return (kHeader + bytes + 4095) & ~static_cast<std::size_t>(4095);
}

// A mapping of `length` bytes; from 2 MiB on it starts on a 2 MiB boundary, so that every
// 2 MiB of it can be one huge page (the kernel aligns only some mappings by itself).
void* MapAligned(std::size_t length)
{
  const int flags = MAP_PRIVATE | MAP_ANONYMOUS;
  if (length < kHuge)
    return mmap(nullptr, length, PROT_READ | PROT_WRITE, flags, -1, 0);
  char* raw = static_cast<char*>(mmap(nullptr, length + kHuge, PROT_READ | PROT_WRITE, flags, -1, 0));
  if (raw == MAP_FAILED)
    return MAP_FAILED;
  const std::uintptr_t start = reinterpret_cast<std::uintptr_t>(raw);
  char* base = reinterpret_cast<char*>((start + kHuge - 1) & ~(kHuge - 1));
  if (base > raw)
    munmap(raw, static_cast<std::size_t>(base - raw));
  const std::size_t tail = static_cast<std::size_t>((raw + length + kHuge) - (base + length));
  if (tail > 0)
    munmap(base + length, tail);
  return base;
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
    base = MapAligned(length);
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
} // namespace dti
