// DTITractogram.h: a tractogram in memory, as the readers of .tck, .trk and .trx
// (DTITck.cxx, DTITrk.cxx, DTITrx.cxx) give it and their writers take it; VTK-free.
//
// The contract between the parsers and the VTK side (vtkDTITractogramReader / Writer):
// - positions: world RAS millimetres, 3 values a vertex, float32 unless the file held float64
//   (.trx positions.3.float64; float16 is widened to float32, exactly);
// - offsets: N + 1 entries for N streamlines, offsets[0] == 0, non-decreasing, the last equal
//   to the vertex count (zero-vertex streamlines are legal and kept);
// - point arrays (.tsf, .trk scalars, .trx dpv) one tuple a vertex, cell arrays (.trk
//   properties, .trx dps) one tuple a streamline, each in the file's own value type;
// - groups (.trx groups/): the indices of their member streamlines;
// - header: the file's header as key/value entries in file order (keys may repeat, as .tck
//   keys do), numbers kept as numbers where the format has them (dimensions, voxel sizes, the
//   4x4 vox_to_ras row-major);
// - reference: the voxel grid the file refers to (.trk and .trx have one, .tck has none).
// Every column is a DTIColumn.h block, so that the VTK arrays adopt it without a copy: reading
// costs the output plus a small constant, never a second copy of the points.
//
// Errors: a reader returns false and sets `error` to one sentence that names the file and what
// is wrong ("x.trk: streamline 12 claims 2147483647 points, past the end of the file (byte
// 4096 of 8000)"). No reader allocates more than the file's size can justify: counts read
// from a header are checked against the bytes that are there before anything is reserved.
#pragma once

#include "DTIColumn.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace dti
{
/// Value types of the arrays of a tractogram file (those .trx allows; .tck/.tsf/.trk are
/// Float32 only).
enum class TractValueType : unsigned char
{
  Int8,
  UInt8,
  Int16,
  UInt16,
  Int32,
  UInt32,
  Int64,
  UInt64,
  Float32,
  Float64
};

/// Bytes of one value of `type`.
std::size_t SizeOf(TractValueType type);

/// A column of values in one value type, `components` a tuple.
struct TractArray
{
  std::string name;
  int components = 1;
  TractValueType type = TractValueType::Float32;
  Column<unsigned char> bytes; ///< Size() == tuples * components * SizeOf(type)

  std::size_t Tuples() const
  {
    const std::size_t tuple = static_cast<std::size_t>(components) * SizeOf(type);
    return tuple ? bytes.Size() / tuple : 0;
  }
  template <class T>
  T* As()
  {
    return reinterpret_cast<T*>(bytes.Data());
  }
  template <class T>
  const T* As() const
  {
    return reinterpret_cast<const T*>(bytes.Data());
  }
};

/// One header entry: text always; numbers too where the format stores numbers.
struct TractHeaderEntry
{
  std::string key;
  std::string text;
  std::vector<double> numbers;
};

/// The voxel grid a tractogram refers to (.trk header, .trx DIMENSIONS and VOXEL_TO_RASMM).
struct TractReference
{
  bool valid = false;
  std::array<int, 3> dimensions{ 1, 1, 1 };
  std::array<double, 3> voxelSize{ 1.0, 1.0, 1.0 };
  /// Voxel centre indices to RAS mm, row-major 4x4 (.trk vox_to_ras, .trx VOXEL_TO_RASMM).
  std::array<double, 16> voxelToRas{ 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  std::string voxelOrder = "RAS"; ///< .trk voxel_order (three letters)
};

struct TractGroup
{
  std::string name;
  Column<std::uint32_t> members; ///< streamline indices
};

struct Tractogram
{
  TractArray positions;              ///< name "Points", 3 components, Float32 or Float64
  Column<std::uint64_t> offsets;     ///< N + 1 entries
  std::vector<TractArray> pointData; ///< one tuple a vertex
  std::vector<TractArray> cellData;  ///< one tuple a streamline
  std::vector<TractGroup> groups;
  std::vector<TractHeaderEntry> header;
  TractReference reference;

  std::size_t Streamlines() const { return offsets.Size() ? offsets.Size() - 1 : 0; }
  std::size_t Vertices() const { return positions.Tuples(); }
};

struct TractReadOptions
{
  /// Called now and then with the fraction read (0..1); returning false aborts the read (the
  /// reader then fails with error "aborted").
  std::function<bool(double)> progress;
  /// Most bytes the output may take (0: no limit beyond the file's own size); a file whose
  /// output would be larger fails with an error saying how much it needs.
  std::uint64_t memoryLimit = 0;
  /// Warnings that do not stop the read (e.g. ".trk vox_to_ras unset: derived from ...").
  std::vector<std::string>* warnings = nullptr;
};

struct TractWriteOptions
{
  bool offsets64 = false;    ///< .trx: uint64 offsets (else uint32 when they fit)
  bool pointDataAsTsf = true; ///< .tck: each point array also as NAME.tsf beside the file
};

// Readers (DTITck.cxx, DTITrk.cxx, DTITrx.cxx). Each reads from a path; the Parse* forms read
// a whole file already in memory (for fuzzing and for .trx entries), `name` naming it in
// errors.
bool ReadTck(const std::string& path, Tractogram& out, std::string& error,
  const TractReadOptions& options = {});
bool ParseTck(const unsigned char* data, std::size_t size, const std::string& name,
  Tractogram& out, std::string& error, const TractReadOptions& options = {});
/// A .tsf beside a .tck: one value a vertex, with the same streamlines as `fibers` (checked).
bool ReadTsf(const std::string& path, const Tractogram& fibers, TractArray& out,
  std::string& error, const TractReadOptions& options = {});
bool ParseTsf(const unsigned char* data, std::size_t size, const std::string& name,
  const Tractogram& fibers, TractArray& out, std::string& error,
  const TractReadOptions& options = {});

bool ReadTrk(const std::string& path, Tractogram& out, std::string& error,
  const TractReadOptions& options = {});
bool ParseTrk(const unsigned char* data, std::size_t size, const std::string& name,
  Tractogram& out, std::string& error, const TractReadOptions& options = {});

/// A .trx zip file or directory.
bool ReadTrx(const std::string& path, Tractogram& out, std::string& error,
  const TractReadOptions& options = {});
/// A .trx zip file in memory.
bool ParseTrxZip(const unsigned char* data, std::size_t size, const std::string& name,
  Tractogram& out, std::string& error, const TractReadOptions& options = {});

// Writers: false with `error` when the file cannot be written or the tractogram cannot be
// expressed in the format (says what and why: e.g. .trk takes Float32 arrays only).
bool WriteTck(const std::string& path, const Tractogram& in, std::string& error,
  const TractWriteOptions& options = {});
/// One point array of `in` as a .tsf.
bool WriteTsf(const std::string& path, const Tractogram& in, const TractArray& values,
  std::string& error);
/// `in.reference` must be valid (the VTK writer fills it from a reference volume or from the
/// fibers' bounds at 1 mm, RAS).
bool WriteTrk(const std::string& path, const Tractogram& in, std::string& error,
  const TractWriteOptions& options = {});
/// An uncompressed (stored) zip; positions float32 (float64 kept), offsets uint32 or uint64.
bool WriteTrx(const std::string& path, const Tractogram& in, std::string& error,
  const TractWriteOptions& options = {});

/// "tck", "trk", "trx" or "" from the name (extension, case-insensitive; a directory with a
/// header.json is "trx").
std::string TractogramFormatOf(const std::string& path);
} // namespace dti
