// FuzzTrx.cxx: libFuzzer harness of the .trx reader of the core (dti::ParseTrxZip: the zip
// directory of DTIZip, inflate, the JSON header of DTIJson, the entries' checks of DTITrx).
//
// An input is one .trx zip file in memory. Besides the sanitizers, the harness aborts on what
// the reader must never do: fail without an error naming the input, or succeed with a
// tractogram that breaks the contract of DTITractogram.h (offsets not N + 1, not starting at 0,
// decreasing or not ending at the vertex count; non-finite positions; arrays with the wrong
// number of tuples; group members out of range). A tractogram that was read is written with
// WriteTrx and read back, and must come back the same, bit for bit. Seeds:
// Testing/Fuzz/corpus/trx (make_trx_corpus.py); FUZZTRX_VERBOSE=1 prints each input's outcome.
// Build and run: CMakeLists.txt here.
#include "DTITractogram.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unistd.h>

namespace
{
void Require(bool ok, const char* what)
{
  if (!ok)
  {
    std::fprintf(stderr, "FuzzTrx: contract broken: %s\n", what);
    std::abort();
  }
}

void CheckArray(const dti::TractArray& a, std::size_t tuples)
{
  Require(a.components >= 1, "array without components");
  Require(a.Tuples() == tuples, "array with the wrong number of tuples");
  Require(a.bytes.Size() == tuples * a.components * dti::SizeOf(a.type), "array size");
}

void CheckContract(const dti::Tractogram& t)
{
  Require(t.offsets.Size() >= 1, "no offsets");
  const std::size_t n = t.Streamlines(), v = t.Vertices();
  Require(t.offsets[0] == 0 && t.offsets[n] == v, "offsets do not span the vertices");
  for (std::size_t i = 1; i <= n; ++i)
    Require(t.offsets[i] >= t.offsets[i - 1], "offsets decrease");
  Require(t.positions.components == 3, "positions not 3 components");
  CheckArray(t.positions, v);
  for (std::size_t i = 0; i < 3 * v; ++i)
    Require(t.positions.type == dti::TractValueType::Float64
        ? std::isfinite(t.positions.As<double>()[i])
        : std::isfinite(t.positions.As<float>()[i]),
      "non-finite position");
  for (const auto& a : t.pointData)
    CheckArray(a, v);
  for (const auto& a : t.cellData)
    CheckArray(a, n);
  for (const auto& g : t.groups)
    for (std::size_t i = 0; i < g.members.Size(); ++i)
      Require(g.members[i] < n, "group member out of range");
}

bool Same(const dti::TractArray& a, const dti::TractArray& b)
{
  return a.name == b.name && a.components == b.components && a.type == b.type &&
    a.bytes.Size() == b.bytes.Size() &&
    (a.bytes.Size() == 0 || std::memcmp(a.bytes.Data(), b.bytes.Data(), a.bytes.Size()) == 0);
}

void RoundTrip(const dti::Tractogram& t)
{
  static const std::string path = "/tmp/dtitrx-fuzz-" + std::to_string(::getpid()) + ".trx";
  std::string error;
  // The writer may refuse names that its file names cannot hold (a '\\' in an entry's name
  // reaches the array's name); it must then say so.
  if (!dti::WriteTrx(path, t, error))
  {
    Require(!error.empty(), "WriteTrx failed without an error");
    return;
  }
  dti::Tractogram back;
  Require(dti::ReadTrx(path, back, error), "what WriteTrx wrote could not be read back");
  std::remove(path.c_str());
  Require(back.offsets.Size() == t.offsets.Size() &&
      std::memcmp(back.offsets.Data(), t.offsets.Data(), 8 * t.offsets.Size()) == 0,
    "offsets changed in a round trip");
  Require(Same(back.positions, t.positions), "positions changed in a round trip");
  Require(back.pointData.size() == t.pointData.size() && back.cellData.size() == t.cellData.size() &&
      back.groups.size() == t.groups.size(),
    "arrays lost in a round trip");
  for (std::size_t i = 0; i < t.pointData.size(); ++i)
    Require(Same(back.pointData[i], t.pointData[i]), "point array changed in a round trip");
  for (std::size_t i = 0; i < t.cellData.size(); ++i)
    Require(Same(back.cellData[i], t.cellData[i]), "cell array changed in a round trip");
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  dti::Tractogram t;
  std::string error;
  std::vector<std::string> warnings;
  dti::TractReadOptions options;
  options.warnings = &warnings;
  options.memoryLimit = 64u << 20; // the harness's RSS limit, not the reader's
  int calls = 0;
  options.progress = [&calls](double f) {
    Require(f >= 0.0 && f <= 1.0, "progress outside 0..1");
    ++calls;
    return true;
  };
  static const bool verbose = std::getenv("FUZZTRX_VERBOSE") != nullptr; // seeds' outcomes
  const bool read = dti::ParseTrxZip(data, size, "fuzz.trx", t, error, options);
  if (verbose)
    std::fprintf(stderr, "FuzzTrx: %s (%zu streamlines, %zu vertices, %zu warnings)\n",
      read ? "read" : error.c_str(), t.Streamlines(), t.Vertices(), warnings.size());
  if (!read)
  {
    Require(error.rfind("fuzz.trx", 0) == 0, "an error that does not name the file");
    return 0;
  }
  CheckContract(t);
  RoundTrip(t);
  return 0;
}
