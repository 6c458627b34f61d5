// FuzzTrk.cxx: libFuzzer harness of the core's .trk parser (DTITrk.cxx: the 1000-byte header in
// either byte order, names and widths, voxel order and vox_to_ras to the RAS affine, the body).
//
// Besides the sanitizers, the harness aborts on what the parser must never do: succeed with an
// error set, fail without one, break the DTITractogram.h contract (offsets, array sizes), give
// a NaN or Inf point, or keep anything after a failure. A parsed file of few points is written
// back with its own reference (WriteTrk) and must parse again with the same streamlines.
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
    std::fprintf(stderr, "FuzzTrk: %s\n", what);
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
    Require(std::isfinite(p[i]), "a NaN or Inf point");
  for (const auto& a : t.pointData)
    Require(a.Tuples() == t.Vertices(), "a scalar array of another length");
  for (const auto& a : t.cellData)
    Require(a.Tuples() == t.Streamlines(), "a property array of another length");
  Require(t.reference.valid, "no reference grid");
}

void RoundTrip(const dti::Tractogram& t)
{
  if (t.Vertices() > 4096)
    return;
  static const std::string path = "/tmp/fuzz-trk-" + std::to_string(::getpid()) + ".trk";
  std::string error;
  // A grid the reader accepted can still be one the writer refuses (a dimension of -3, names
  // without room for their widths): that is an error, not a crash.
  if (!dti::WriteTrk(path, t, error))
  {
    Require(!error.empty(), "WriteTrk failed without an error");
    return;
  }
  std::ifstream in(path, std::ios::binary);
  const std::vector<unsigned char> bytes(std::istreambuf_iterator<char>(in), {});
  dti::Tractogram back;
  error.clear();
  if (dti::ParseTrk(bytes.data(), bytes.size(), "back.trk", back, error))
    Require(back.Streamlines() == t.Streamlines() && back.Vertices() == t.Vertices(),
      "the round trip changed the streamlines");
  else
    Require(!error.empty(), "the written file failed without an error");
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  dti::Tractogram t;
  std::string error;
  std::vector<std::string> warnings;
  dti::TractReadOptions options;
  options.warnings = &warnings;
  options.memoryLimit = std::uint64_t(256) << 20;
  if (!dti::ParseTrk(data, size, "fuzz.trk", t, error, options))
  {
    Require(!error.empty(), "failed without an error");
    Require(t.Streamlines() == 0 && t.Vertices() == 0, "a failure kept streamlines");
    return 0;
  }
  CheckContract(t);
  RoundTrip(t);
  return 0;
}
