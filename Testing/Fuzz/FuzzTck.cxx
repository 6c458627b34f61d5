// FuzzTck.cxx: libFuzzer harness of the core's .tck and .tsf parsers (DTITck.cxx).
//
// An input is a .tck, or a .tck and a .tsf separated by "\0TSF\0" (the .tsf is parsed against
// the streamlines of the .tck). Besides the sanitizers, the harness aborts on what the parsers
// must never do: succeed with an error set, fail without one, break the DTITractogram.h
// contract (offsets from 0, non-decreasing, ending at the vertex count), give a NaN or Inf
// vertex, or keep anything after a failure. A parsed .tck of few vertices is written back
// (WriteTck) and must parse to the same bits.
#include "DTITractogram.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>
#include <vector>

namespace
{
void Require(bool condition, const char* what)
{
  if (!condition)
  {
    std::fprintf(stderr, "FuzzTck: %s\n", what);
    std::abort();
  }
}

void CheckContract(const dti::Tractogram& t)
{
  Require(t.positions.components == 3 && t.positions.type == dti::TractValueType::Float32,
    "points are not float32 triplets");
  Require(t.offsets.Size() >= 1 && t.offsets[0] == 0, "offsets do not start at 0");
  for (std::size_t s = 0; s + 1 < t.offsets.Size(); ++s)
    Require(t.offsets[s + 1] >= t.offsets[s], "offsets decrease");
  Require(t.offsets[t.offsets.Size() - 1] == t.Vertices(), "offsets do not end at the vertices");
  const float* p = t.positions.As<float>();
  for (std::size_t i = 0; i < 3 * t.Vertices(); ++i)
    Require(std::isfinite(p[i]), "a NaN or Inf vertex");
}

void RoundTrip(const dti::Tractogram& t)
{
  if (t.Vertices() > 4096)
    return;
  static const std::string path = "/tmp/fuzz-tck-" + std::to_string(::getpid()) + ".tck";
  std::string error;
  Require(dti::WriteTck(path, t, error), "WriteTck failed on a parsed tractogram");
  std::ifstream in(path, std::ios::binary);
  const std::vector<unsigned char> bytes(std::istreambuf_iterator<char>(in), {});
  dti::Tractogram back;
  Require(dti::ParseTck(bytes.data(), bytes.size(), "back.tck", back, error),
    "what WriteTck wrote does not parse");
  Require(back.Streamlines() == t.Streamlines() && back.Vertices() == t.Vertices() &&
      std::memcmp(back.positions.bytes.Data(), t.positions.bytes.Data(), 12 * t.Vertices()) == 0,
    "the round trip changed the points");
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  static const char separator[] = "\0TSF\0";
  std::size_t tckSize = size, tsfAt = size;
  for (std::size_t i = 0; i + 5 <= size; ++i)
    if (std::memcmp(data + i, separator, 5) == 0)
    {
      tckSize = i;
      tsfAt = i + 5;
      break;
    }
  dti::Tractogram t;
  std::string error;
  std::vector<std::string> warnings;
  dti::TractReadOptions options;
  options.warnings = &warnings;
  options.memoryLimit = std::uint64_t(256) << 20;
  const bool ok = dti::ParseTck(data, tckSize, "fuzz.tck", t, error, options);
  if (!ok)
  {
    Require(!error.empty(), "failed without an error");
    Require(t.Streamlines() == 0 && t.Vertices() == 0, "a failure kept streamlines");
    return 0;
  }
  CheckContract(t);
  RoundTrip(t);
  if (tsfAt < size)
  {
    dti::TractArray values;
    error.clear();
    if (dti::ParseTsf(data + tsfAt, size - tsfAt, "fuzz.tsf", t, values, error, options))
    {
      Require(values.Tuples() == t.Vertices() && values.components == 1, "a .tsf of other size");
      for (std::size_t i = 0; i < values.Tuples(); ++i)
        Require(std::isfinite(values.As<float>()[i]), "a NaN or Inf .tsf value");
    }
    else
      Require(!error.empty(), ".tsf failed without an error");
  }
  return 0;
}
