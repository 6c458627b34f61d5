// DTITrxNames.h: the .trx file names of arrays ("NAME[.N].dtype"), shared by the reader
// (DTITrx.cxx) and the writer (DTITrxWrite.cxx), and the value conversions of the reader;
// private to the core.
#pragma once

#include "DTITractogram.h"

#include <cstdint>
#include <cstring>
#include <string>

namespace dti
{
namespace trx
{
/// A dtype of a .trx file name: float16 and bit are not value types of the contract (float16 is
/// widened to Float32, bit is a byte per value, 0 or 1, kept as UInt8).
struct FileType
{
  TractValueType type = TractValueType::Float32;
  std::size_t fileBytes = 4; ///< bytes of one value in the file
  bool half = false;         ///< float16 in the file
};

/// The dtype `text` ("float16", "uint32", "bit", ...); false when .trx has no such type.
inline bool ParseType(const std::string& text, FileType& out)
{
  struct Known
  {
    const char* name;
    TractValueType type;
    std::size_t bytes;
  };
  static const Known known[] = { { "int8", TractValueType::Int8, 1 },
    { "uint8", TractValueType::UInt8, 1 }, { "bit", TractValueType::UInt8, 1 },
    { "int16", TractValueType::Int16, 2 }, { "uint16", TractValueType::UInt16, 2 },
    { "int32", TractValueType::Int32, 4 }, { "uint32", TractValueType::UInt32, 4 },
    { "int64", TractValueType::Int64, 8 }, { "uint64", TractValueType::UInt64, 8 },
    { "float16", TractValueType::Float32, 2 }, { "float32", TractValueType::Float32, 4 },
    { "float64", TractValueType::Float64, 8 } };
  for (const Known& k : known)
    if (text == k.name)
    {
      out.type = k.type;
      out.fileBytes = k.bytes;
      out.half = text == "float16";
      return true;
    }
  return false;
}

/// The dtype that the writer gives `type`.
inline const char* TypeName(TractValueType type)
{
  switch (type)
  {
    case TractValueType::Int8: return "int8";
    case TractValueType::UInt8: return "uint8";
    case TractValueType::Int16: return "int16";
    case TractValueType::UInt16: return "uint16";
    case TractValueType::Int32: return "int32";
    case TractValueType::UInt32: return "uint32";
    case TractValueType::Int64: return "int64";
    case TractValueType::UInt64: return "uint64";
    case TractValueType::Float32: return "float32";
    case TractValueType::Float64: return "float64";
  }
  return "float32";
}

/// Splits a file name (no folder) as trx-python does: "NAME.dtype" (1 component) or
/// "NAME.N.dtype"; false with `why` otherwise.
inline bool SplitName(const std::string& file, std::string& name, std::uint64_t& components,
  std::string& dtype, std::string& why)
{
  const std::size_t last = file.rfind('.');
  if (last == std::string::npos || last == 0)
  {
    why = "has no '.dtype' ending";
    return false;
  }
  dtype = file.substr(last + 1);
  const std::string stem = file.substr(0, last);
  const std::size_t dot = stem.rfind('.');
  components = 1;
  name = stem;
  if (dot != std::string::npos)
  {
    name = stem.substr(0, dot);
    const std::string count = stem.substr(dot + 1);
    if (name.empty() || name.find('.') != std::string::npos || count.empty() ||
      count.size() > 9 || count.find_first_not_of("0123456789") != std::string::npos)
    {
      why = "is not NAME.dtype or NAME.N.dtype (N a number of components)";
      return false;
    }
    components = std::stoull(count);
    if (components == 0)
    {
      why = "has 0 components";
      return false;
    }
  }
  return true;
}
/// float16 bits to float32 bits, exactly (every float16 is a float32).
inline std::uint32_t FloatBitsOfHalf(std::uint16_t h)
{
  const std::uint32_t sign = static_cast<std::uint32_t>(h & 0x8000u) << 16;
  const std::uint32_t exponent = (h >> 10) & 0x1Fu;
  std::uint32_t mantissa = h & 0x3FFu;
  if (exponent == 0x1F) // Inf, NaN (payload kept)
    return sign | 0x7F800000u | (mantissa << 13);
  if (exponent != 0)
    return sign | ((exponent + 112) << 23) | (mantissa << 13);
  if (mantissa == 0)
    return sign;
  // Subnormal: mantissa * 2^-24, normalised (every float16 is a float32, exactly).
  std::uint32_t e = 113;
  while (!(mantissa & 0x400u))
  {
    mantissa <<= 1;
    --e;
  }
  return sign | (e << 23) | ((mantissa & 0x3FFu) << 13);
}

// Positions must be finite: an exponent of all ones is Inf or NaN. Branch-free over a chunk
// (vectorised), so that the check costs little next to the copy; the index only on failure.
inline bool Finite(const unsigned char* bytes, std::size_t size, std::size_t width)
{
  std::uint64_t bad = 0;
  if (width == 4)
    for (std::size_t i = 0; i + 4 <= size; i += 4)
    {
      std::uint32_t bits;
      std::memcpy(&bits, bytes + i, 4);
      bad |= (bits & 0x7F800000u) == 0x7F800000u;
    }
  else
    for (std::size_t i = 0; i + 8 <= size; i += 8)
    {
      std::uint64_t bits;
      std::memcpy(&bits, bytes + i, 8);
      bad |= (bits & 0x7FF0000000000000ull) == 0x7FF0000000000000ull;
    }
  return bad == 0;
}

inline std::size_t FirstNonFinite(const unsigned char* bytes, std::size_t size, std::size_t width)
{
  for (std::size_t i = 0; i < size; i += width)
    if (!Finite(bytes + i, width, width))
      return i;
  return size;
}
} // namespace trx
} // namespace dti
