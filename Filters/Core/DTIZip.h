// DTIZip.h: the zip container of .trx files, read from memory and written to a file; VTK-free.
//
// Reading: the central directory is found from the end-of-central-directory record (searched in
// the last 64 KiB + 22 bytes, where a comment may push it), ZIP64 records and extra fields where
// a size or offset does not fit 32 bits, and every entry's local header checked against it, so
// that an entry's data is a range of the input that is known to lie inside it. Stored entries
// are used where they lie (the caller copies them once, into its output); deflated entries are
// inflated by zlib into a block of exactly the size the directory declares, which must be within
// what deflate can produce from the compressed bytes (1032:1), so a small file cannot claim a
// huge output. Encrypted entries, other methods and multi-disk archives are refused.
//
// Writing: stored entries only (a .trx is memory-mapped by its readers, which needs that), CRC-32
// by zlib, ZIP64 extra fields and end records when a size or offset reaches 4 GiB.
#pragma once

#include "DTIColumn.h"
#include "DTITractogramBytes.h" // OutputFile

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace dti
{
namespace zip
{
struct Entry
{
  std::string name;
  std::uint16_t method = 0; ///< 0 stored, 8 deflated
  std::uint32_t crc = 0;
  std::uint64_t compressedSize = 0;
  std::uint64_t size = 0;       ///< uncompressed
  std::uint64_t dataOffset = 0; ///< first byte of the (compressed) data in the archive
  bool IsDirectory() const { return !this->name.empty() && this->name.back() == '/'; }
};

/// The entries of the zip archive `data` (`name` names it in errors), in directory order.
bool ReadDirectory(const unsigned char* data, std::size_t size, const std::string& name,
  std::vector<Entry>& entries, std::string& error);

/// Inflates a deflated entry into `out` (exactly entry.size bytes, CRC-32 checked). Fails when
/// entry.size cannot come from entry.compressedSize bytes of deflate, when the stream is
/// corrupt, shorter or longer than declared, or when memory is exhausted.
bool Inflate(const unsigned char* data, const Entry& entry, const std::string& name,
  Column<unsigned char>& out, std::string& error);

/// CRC-32 of a buffer of any size (zlib's crc32 takes 32-bit lengths).
std::uint32_t Crc32(std::uint32_t crc, const void* data, std::size_t size);

/// Writes a zip of stored entries, one after the other: Begin, Write the data (any number of
/// calls), End; then Finish writes the central directory. Every call returns false with `error`
/// (naming the file) when writing fails; the file is then incomplete and the caller removes it.
class Writer
{
public:
  Writer() = default;
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  bool Open(const std::string& path, std::string& error);
  /// Starts entry `name` of exactly `size` bytes.
  bool Begin(const std::string& name, std::uint64_t size, std::string& error);
  bool Write(const void* data, std::size_t size, std::string& error);
  bool End(std::string& error);
  bool Finish(std::string& error);

private:
  bool Put(const void* data, std::size_t size, std::string& error);
  bool PutCentral(std::string& error);

  tractbytes::OutputFile File;
  std::string Path;
  std::vector<Entry> Entries; ///< dataOffset here: the local header's offset
  std::uint64_t Offset = 0;   ///< bytes written so far
  std::uint64_t Written = 0;  ///< of the current entry
  std::uint64_t CrcOffset = 0; ///< where the current entry's CRC field lies
  std::uint32_t Crc = 0;
};
} // namespace zip
} // namespace dti
