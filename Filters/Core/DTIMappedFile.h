// DTIMappedFile.h: a whole file's bytes, read-only, without a copy where the system allows it.
//
// The tractogram and NIfTI readers parse straight from the page cache: a 1.2 GB tractogram is
// read once, from the mapping into the output's columns (DTIColumn.h), so that the peak memory
// is the output plus the mapping's resident pages, which the kernel can drop at any time.
// Where mmap is not there (or fails: pipes, /proc files), the file is read into memory instead.
#pragma once

#include <cstddef>
#include <string>

namespace dti
{
class MappedFile
{
public:
  MappedFile() = default;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  ~MappedFile() { this->Close(); }

  /// Maps `path`; false with `error` saying why (missing, a directory, unreadable, empty is
  /// fine: Size() 0). Sequential access is advised (the readers scan once, front to back).
  bool Open(const std::string& path, std::string& error);
  void Close();

  const unsigned char* Data() const { return this->Bytes; }
  std::size_t Size() const { return this->Length; }

private:
  const unsigned char* Bytes = nullptr;
  std::size_t Length = 0;
  bool Mapped = false; ///< false: Bytes came from new[]
};
} // namespace dti
