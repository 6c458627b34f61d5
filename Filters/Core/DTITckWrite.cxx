// DTITckWrite.cxx: MRtrix3 .tck and .tsf writers (the readers are DTITck.cxx): the header with
// the tractogram's own keys, count, Float32LE and the data offset; float32 triplets (or values)
// little-endian, a NaN after each streamline, and for .tck the Inf triplet that ends the file.
#include "DTITractogram.h"

#include "DTITractogramBytes.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace dti
{
namespace
{
using namespace tractbytes;

constexpr const char* kTracksMagic = "mrtrix tracks";
constexpr const char* kScalarsMagic = "mrtrix track scalars";
} // namespace

namespace
{
// The header text of a .tck/.tsf with `in`'s own keys (but the ones this writer sets), the
// count, Float32LE and the data offset, which counts its own digits.
std::string MrtrixHeaderText(const char* magic, const Tractogram& in, bool withCount)
{
  std::string keys = std::string(magic) + "\n";
  for (const TractHeaderEntry& entry : in.header)
  {
    if (entry.key.empty() || entry.key == "datatype" || entry.key == "file" ||
      entry.key == "count" || entry.key == "END")
      continue;
    std::string value = entry.text;
    for (char& c : value)
      if (c == '\n' || c == '\r')
        c = ' ';
    std::string key = entry.key;
    for (char& c : key)
      if (c == '\n' || c == '\r' || c == ':')
        c = '_';
    keys += key + ": " + value + "\n";
  }
  if (withCount)
    keys += "count: " + std::to_string(in.Streamlines()) + "\n";
  keys += "datatype: Float32LE\n";
  std::size_t offset = keys.size() + 16;
  for (;;)
  {
    const std::string text = keys + "file: . " + std::to_string(offset) + "\nEND\n";
    if (text.size() == offset)
      return text;
    offset = text.size();
  }
}

// Appends float32 values (LE) through a 1 MiB buffer.
class FloatSink
{
public:
  explicit FloatSink(OutputFile& file) : File(file) { this->Buffer.reserve(kValues); }
  bool Put(float value)
  {
    this->Buffer.push_back(FloatToBits(value));
    return this->Buffer.size() < kValues || this->Flush();
  }
  bool Flush()
  {
    if (!HostIsLittleEndian())
      for (std::uint32_t& v : this->Buffer)
        v = Swap32(v);
    const bool ok = this->File.Write(this->Buffer.data(), 4 * this->Buffer.size());
    this->Buffer.clear();
    return ok;
  }

private:
  static constexpr std::size_t kValues = 1 << 18;
  OutputFile& File;
  std::vector<std::uint32_t> Buffer;
};

} // namespace

bool WriteTck(const std::string& path, const Tractogram& in, std::string& error,
  const TractWriteOptions&)
{
  if (in.positions.components != 3 ||
    (in.positions.type != TractValueType::Float32 && in.positions.type != TractValueType::Float64))
  {
    error = "cannot write " + path + ": the points must be float32 or float64 triplets";
    return false;
  }
  if (!CheckOffsets(in, path, error))
    return false;
  const std::size_t values = 3 * in.Vertices();
  for (std::size_t i = 0; i < values; ++i)
  {
    const float v = static_cast<float>(ValueAt(in.positions, i));
    if (!std::isfinite(v))
    {
      error = "cannot write " + path + ": vertex " + std::to_string(i / 3) +
        " is not finite (in float32), and .tck uses NaN and Inf as separators";
      return false;
    }
  }
  OutputFile file;
  if (!file.Open(path, error))
    return false;
  file.Write(MrtrixHeaderText(kTracksMagic, in, true));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const bool direct = in.positions.type == TractValueType::Float32 && HostIsLittleEndian();
  FloatSink sink(file);
  for (std::size_t s = 0; s < in.Streamlines(); ++s)
  {
    const std::size_t begin = in.offsets[s], end = in.offsets[s + 1];
    if (direct)
    {
      sink.Flush();
      file.Write(in.positions.bytes.Data() + 12 * begin, 12 * (end - begin));
    }
    else
    {
      for (std::size_t i = 3 * begin; i < 3 * end; ++i)
        sink.Put(static_cast<float>(ValueAt(in.positions, i)));
    }
    sink.Put(nan), sink.Put(nan), sink.Put(nan);
  }
  sink.Put(inf), sink.Put(inf), sink.Put(inf);
  sink.Flush();
  return file.Close(error);
}

bool WriteTsf(
  const std::string& path, const Tractogram& in, const TractArray& values, std::string& error)
{
  if (values.components != 1 || values.Tuples() != in.Vertices())
  {
    error = "cannot write " + path + ": '" + values.name + "' has " +
      std::to_string(values.components) + " components and " + std::to_string(values.Tuples()) +
      " tuples, a .tsf holds one value for each of the " + std::to_string(in.Vertices()) +
      " vertices";
    return false;
  }
  if (!CheckOffsets(in, path, error))
    return false;
  for (std::size_t i = 0; i < in.Vertices(); ++i)
    if (!std::isfinite(static_cast<float>(ValueAt(values, i))))
    {
      error = "cannot write " + path + ": value " + std::to_string(i) + " of '" + values.name +
        "' is not finite (in float32), and .tsf uses NaN and Inf as separators";
      return false;
    }
  OutputFile file;
  if (!file.Open(path, error))
    return false;
  file.Write(MrtrixHeaderText(kScalarsMagic, in, true));
  FloatSink sink(file);
  for (std::size_t s = 0; s < in.Streamlines(); ++s)
  {
    for (std::size_t i = in.offsets[s]; i < in.offsets[s + 1]; ++i)
      sink.Put(static_cast<float>(ValueAt(values, i)));
    sink.Put(std::numeric_limits<float>::quiet_NaN());
  }
  // No Inf after the last NaN: MRtrix3's own .tsf files (tcksample) end there.
  sink.Flush();
  return file.Close(error);
}
} // namespace dti
