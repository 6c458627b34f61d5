// DTITractogramBytes.h: the byte-level helpers that the .tck/.tsf (DTITck.cxx) and .trk
// (DTITrk.cxx) readers and writers share, and the buffered output file that the .trx zip writer
// (DTIZip.cxx) uses too; private to the core (not part of the contract).
//
// Files are read from a mapping (DTIMappedFile.h) at any byte offset, so values are loaded with
// memcpy (no unaligned pointer casts) and swapped when the file's byte order is not the host's.
#pragma once

#include "DTITractogram.h"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <sys/types.h> // off_t, fseeko
#include <vector>

namespace dti
{
namespace tractbytes
{
inline bool HostIsLittleEndian()
{
  const std::uint32_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

inline std::uint32_t Swap32(std::uint32_t v)
{
  return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}

inline std::uint16_t Swap16(std::uint16_t v)
{
  return static_cast<std::uint16_t>((v >> 8) | (v << 8));
}

/// The 32 bits at `p`, in host order when `swap` is false, swapped otherwise.
inline std::uint32_t Load32(const unsigned char* p, bool swap)
{
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return swap ? Swap32(v) : v;
}

inline std::int32_t LoadInt32(const unsigned char* p, bool swap)
{
  const std::uint32_t v = Load32(p, swap);
  std::int32_t s;
  std::memcpy(&s, &v, 4);
  return s;
}

inline std::int16_t LoadInt16(const unsigned char* p, bool swap)
{
  std::uint16_t v;
  std::memcpy(&v, p, 2);
  if (swap)
    v = Swap16(v);
  std::int16_t s;
  std::memcpy(&s, &v, 2);
  return s;
}

inline float BitsToFloat(std::uint32_t bits)
{
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

inline std::uint32_t FloatToBits(float f)
{
  std::uint32_t bits;
  std::memcpy(&bits, &f, 4);
  return bits;
}

inline float LoadFloat(const unsigned char* p, bool swap)
{
  return BitsToFloat(Load32(p, swap));
}

/// Exponent all ones: NaN or Inf (a test on the bits, fast and independent of -ffast-math).
inline bool NonFiniteBits(std::uint32_t bits)
{
  return (bits & 0x7f800000u) == 0x7f800000u;
}
inline bool NaNBits(std::uint32_t bits)
{
  return NonFiniteBits(bits) && (bits & 0x007fffffu) != 0;
}
inline bool InfBits(std::uint32_t bits)
{
  return NonFiniteBits(bits) && (bits & 0x007fffffu) == 0;
}

/// Stores `v` little-endian at `p`.
inline void StoreLE32(unsigned char* p, std::uint32_t v)
{
  if (!HostIsLittleEndian())
    v = Swap32(v);
  std::memcpy(p, &v, 4);
}

/// A file written through a buffer, with the error of its first failure.
class OutputFile
{
public:
  OutputFile() = default;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile()
  {
    if (this->File)
      std::fclose(this->File);
  }
  bool Open(const std::string& path, std::string& error)
  {
    this->Path = path;
    this->File = std::fopen(path.c_str(), "wb");
    if (!this->File)
    {
      error = "cannot write " + path + ": " + std::strerror(errno);
      return false;
    }
    std::setvbuf(this->File, nullptr, _IOFBF, 1 << 20);
    return true;
  }
  bool Write(const void* data, std::size_t bytes)
  {
    if (this->Failed)
      return false;
    if (bytes && std::fwrite(data, 1, bytes, this->File) != bytes)
    {
      this->Failed = true;
      this->Why = std::strerror(errno);
    }
    return !this->Failed;
  }
  bool Write(const std::string& text) { return this->Write(text.data(), text.size()); }
  /// Overwrites `bytes` at `offset` (already written), then goes on at `end` (a header field
  /// known only after its data, such as a zip entry's CRC).
  bool PatchAt(std::uint64_t offset, const void* data, std::size_t bytes, std::uint64_t end)
  {
    if (this->Failed)
      return false;
    if (std::fflush(this->File) != 0 ||
      fseeko(this->File, static_cast<off_t>(offset), SEEK_SET) != 0 ||
      std::fwrite(data, 1, bytes, this->File) != bytes ||
      fseeko(this->File, static_cast<off_t>(end), SEEK_SET) != 0)
    {
      this->Failed = true;
      this->Why = std::strerror(errno);
    }
    return !this->Failed;
  }
  /// "cannot write PATH: why" for the first failure.
  std::string Error() const { return "cannot write " + this->Path + ": " + this->Why; }
  /// Closes the file; false with `error` when any write or the close failed (disk full).
  bool Close(std::string& error)
  {
    const bool closed = this->File && std::fclose(this->File) == 0;
    this->File = nullptr;
    if (this->Failed || !closed)
    {
      error = "cannot write " + this->Path + ": " + (this->Failed ? this->Why : "close failed");
      return false;
    }
    return true;
  }

private:
  std::FILE* File = nullptr;
  std::string Path, Why;
  bool Failed = false;
};

// Value `i` of `array` as a double.
inline double ValueAt(const TractArray& array, std::size_t i)
{
  const unsigned char* p = array.bytes.Data() + i * SizeOf(array.type);
  auto get = [p](auto sample) {
    std::memcpy(&sample, p, sizeof(sample));
    return static_cast<double>(sample);
  };
  switch (array.type)
  {
    case TractValueType::Int8:
      return get(std::int8_t());
    case TractValueType::UInt8:
      return get(std::uint8_t());
    case TractValueType::Int16:
      return get(std::int16_t());
    case TractValueType::UInt16:
      return get(std::uint16_t());
    case TractValueType::Int32:
      return get(std::int32_t());
    case TractValueType::UInt32:
      return get(std::uint32_t());
    case TractValueType::Int64:
      return get(std::int64_t());
    case TractValueType::UInt64:
      return get(std::uint64_t());
    case TractValueType::Float32:
      return get(float());
    case TractValueType::Float64:
      return get(double());
  }
  return 0;
}

/// The offsets of `in` start at 0, never decrease and end at its vertex count.
inline bool CheckOffsets(const Tractogram& in, const std::string& path, std::string& error)
{
  if (in.offsets.Size() == 0)
    return true;
  if (in.offsets[0] != 0 || in.offsets[in.offsets.Size() - 1] != in.Vertices())
  {
    error = "cannot write " + path + ": the offsets do not span the " +
      std::to_string(in.Vertices()) + " vertices";
    return false;
  }
  for (std::size_t s = 0; s + 1 < in.offsets.Size(); ++s)
    if (in.offsets[s + 1] < in.offsets[s])
    {
      error = "cannot write " + path + ": offset " + std::to_string(s + 1) + " decreases";
      return false;
    }
  return true;
}
/// True when the fraction `done` may go on (no progress callback, or it said yes).
inline bool Continue(const TractReadOptions& options, double done)
{
  return !options.progress || options.progress(done);
}

/// True when `bytes` of output fit options.memoryLimit; otherwise false with `error`.
inline bool FitsLimit(const TractReadOptions& options, double bytes, const std::string& name,
  std::string& error)
{
  if (options.memoryLimit == 0 || bytes <= static_cast<double>(options.memoryLimit))
    return true;
  error = name + ": the tractogram needs " + std::to_string(static_cast<long long>(bytes / 1048576)) +
    " MiB of memory, more than the " +
    std::to_string(static_cast<long long>(options.memoryLimit / 1048576)) + " MiB allowed";
  return false;
}

inline void Warn(const TractReadOptions& options, const std::string& warning)
{
  if (options.warnings)
    options.warnings->push_back(warning);
}
} // namespace tractbytes
} // namespace dti
