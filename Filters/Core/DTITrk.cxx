// DTITrk.cxx: TrackVis .trk files, read and written, with nibabel 5.0's coordinates.
//
// A 1000-byte header in either byte order (hdr_size == 1000 tells which), then per streamline
// an int32 count n, n x (3 + n_scalars) float32 and n_properties float32. Points are "voxmm"
// (voxel index x voxel size, origin at the voxel corner, axes in voxel_order); RAS mm are
//   vox_to_ras . reorient(voxel_order -> axis codes of vox_to_ras) . shift(-0.5) . diag(1/vs)
// as nibabel.streamlines.trk.get_affine_trackvis_to_rasmm composes it. Here that 4x4 is composed
// and applied in double and each coordinate rounded once to float32 (nibabel rounds the 4x4 to
// float32 and applies it in float32: the two agree to the bit when the matrix's entries are
// float32 numbers, e.g. axis-aligned grids, and otherwise within an ulp or two).
#include "DTITractogram.h"

#include "DTIMappedFile.h"
#include "DTITractogramBytes.h"
#include "DTITrkLayout.h"

#include <Eigen/Dense>

#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>

namespace dti
{
namespace
{
using namespace tractbytes;
using namespace trk;

struct TrkHeader
{
  bool swap = false;
  std::array<int, 3> dim{};
  std::array<double, 3> voxelSize{};
  std::array<double, 16> voxToRas{};
  bool voxToRasUnset = false;
  std::string voxelOrder;
  int nScalars = 0, nProperties = 0, version = 0;
  long long nCount = 0;
  std::vector<std::pair<std::string, int>> scalars, properties; ///< names and widths
};

// The axis codes of an affine as nibabel's io_orientation finds them: columns normalised, the
// closest rotation (polar decomposition by SVD), then per voxel axis the world axis with the
// largest |entry|, greedily. Returns false where an axis has no direction.
bool AxisCodes(const Eigen::Matrix3d& rzs, std::array<int, 3>& axis, std::array<int, 3>& sign)
{
  Eigen::Matrix3d rs = rzs;
  for (int c = 0; c < 3; ++c)
  {
    const double zoom = rs.col(c).norm();
    if (zoom != 0)
      rs.col(c) /= zoom;
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(rs, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  const double tol = s.maxCoeff() * 3 * std::numeric_limits<double>::epsilon();
  Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 3; ++k)
    if (s[k] > tol)
      r += svd.matrixU().col(k) * svd.matrixV().col(k).transpose();
  for (int in = 0; in < 3; ++in)
  {
    Eigen::Vector3d col = r.col(in);
    if (col.cwiseAbs().maxCoeff() <= 1e-8) // numpy allclose(col, 0)
      return false;
    Eigen::Index out;
    col.cwiseAbs().maxCoeff(&out);
    axis[in] = static_cast<int>(out);
    sign[in] = col[out] < 0 ? -1 : 1;
    r.row(out).setZero();
  }
  return true;
}

// The voxel order's letters as axes and signs (R/L x, A/P y, S/I z).
bool OrderCodes(const std::string& order, std::array<int, 3>& axis, std::array<int, 3>& sign)
{
  if (order.size() != 3)
    return false;
  bool seen[3] = { false, false, false };
  for (int i = 0; i < 3; ++i)
  {
    const char c = order[i];
    const char* letters = "RLAPSI";
    const char* at = std::strchr(letters, c);
    if (!c || !at)
      return false;
    axis[i] = static_cast<int>(at - letters) / 2;
    sign[i] = (at - letters) % 2 ? -1 : 1;
    if (seen[axis[i]])
      return false;
    seen[axis[i]] = true;
  }
  return true;
}


// nibabel's decode_value_from_name over the ten names, then "scalars"/"properties" for the
// values no name covers.
bool NamesOf(const unsigned char* names, int count, const char* rest, const std::string& what,
  std::vector<std::pair<std::string, int>>& out, std::string& error)
{
  int covered = 0;
  for (int k = 0; k < kMaxNames && covered < count; ++k)
  {
    const unsigned char* p = names + k * kNameBytes;
    std::string field(reinterpret_cast<const char*>(p), kNameBytes);
    field.erase(field.find_last_not_of('\0') + 1);
    if (field.empty())
      continue;
    const std::size_t zero = field.find('\0');
    std::string name = field.substr(0, zero);
    int width = 1;
    if (zero != std::string::npos)
    {
      const std::string value = field.substr(zero + 1);
      char* end = nullptr;
      const long w = std::strtol(value.c_str(), &end, 10);
      if (value.find('\0') != std::string::npos || *end || w < 0 || w > 1000)
      {
        error = what + " name " + std::to_string(k) + " ('" + name +
          "') is followed by bytes other than a width and NULs";
        return false;
      }
      width = static_cast<int>(w);
    }
    if (width == 0)
      continue;
    width = std::min(width, count - covered);
    if (name.empty())
      name = std::string(rest) + "_" + std::to_string(k);
    out.emplace_back(name, width);
    covered += width;
  }
  if (covered < count)
    out.emplace_back(rest, count - covered);
  return true;
}

// The signature and the byte order (the one in which hdr_size reads 1000).
bool ByteOrder(const unsigned char* h, std::size_t size, const std::string& name,
  TrkHeader& header, std::string& error)
{
  if (size < kHeaderSize)
    error = name + ": " + std::to_string(size) +
      " bytes, shorter than the 1000-byte .trk header (truncated file?)";
  else if (std::memcmp(h, "TRACK", 5) != 0)
    error = name + ": the file does not start with 'TRACK' (not a TrackVis .trk file)";
  else if (LoadInt32(h + kHdrSize, false) == 1000 || LoadInt32(h + kHdrSize, true) == 1000)
    header.swap = LoadInt32(h + kHdrSize, false) != 1000;
  else
    error = name + ": hdr_size is " + std::to_string(LoadInt32(h + kHdrSize, false)) +
      " in either byte order, expected 1000";
  return error.empty();
}

// voxel_order upper-cased; empty is LPS (TrackVis's default), with a warning.
std::string VoxelOrderOf(const unsigned char* h, const std::string& name,
  const TractReadOptions& options)
{
  std::string order(reinterpret_cast<const char*>(h + kVoxelOrder), 4);
  order.erase(order.find_last_not_of(std::string(" \0", 2)) + 1);
  for (char& c : order)
    c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (order.empty())
  {
    Warn(options, name + ": voxel_order is empty: LPS assumed (TrackVis's default)");
    order = "LPS";
  }
  return order;
}

bool ParseTrkHeader(const unsigned char* h, std::size_t size, const std::string& name,
  TrkHeader& header, std::string& error, const TractReadOptions& options)
{
  if (!ByteOrder(h, size, name, header, error))
    return false;
  const bool swap = header.swap;
  header.version = LoadInt32(h + kVersion, swap);
  if (header.version < 1 || header.version > 3)
  {
    error = name + ": version " + std::to_string(header.version) + ", expected 1, 2 or 3";
    return false;
  }
  if (header.version == 3)
    Warn(options, name + ": a version 3 .trk, read as version 2");
  for (int i = 0; i < 3; ++i)
  {
    header.dim[i] = LoadInt16(h + kDim + 2 * i, swap);
    header.voxelSize[i] = LoadFloat(h + kVoxelSize + 4 * i, swap);
  }
  for (int i = 0; i < 16; ++i)
    header.voxToRas[i] = header.version == 1 ? 0.0 : LoadFloat(h + kVoxToRas + 4 * i, swap);
  for (double v : header.voxToRas)
    if (!std::isfinite(v))
    {
      error = name + ": vox_to_ras has NaN or Inf entries";
      return false;
    }
  header.nScalars = LoadInt16(h + kNScalars, swap);
  header.nProperties = LoadInt16(h + kNProperties, swap);
  header.nCount = LoadInt32(h + kNCount, swap);
  if (header.nScalars < 0 || header.nProperties < 0 || header.nCount < 0)
  {
    error = name + ": negative n_scalars, n_properties or n_count (" +
      std::to_string(header.nScalars) + ", " + std::to_string(header.nProperties) + ", " +
      std::to_string(header.nCount) + ")";
    return false;
  }
  header.voxelOrder = VoxelOrderOf(h, name, options);
  return NamesOf(h + kScalarNames, header.nScalars, "scalars", name + ": scalar",
           header.scalars, error) &&
    NamesOf(h + kPropertyNames, header.nProperties, "properties", name + ": property",
      header.properties, error);
}

// The reference of the header; vox_to_ras unset ([3][3] == 0) is derived: voxel sizes on the
// diagonal (nibabel takes the identity, which is the same for 1 mm voxels).
void ReferenceOf(const TrkHeader& header, const std::string& name, TractReference& ref,
  const TractReadOptions& options)
{
  ref.valid = true;
  ref.dimensions = header.dim;
  ref.voxelSize = header.voxelSize;
  ref.voxelOrder = header.voxelOrder;
  ref.voxelToRas = header.voxToRas;
  if (header.voxToRas[15] == 0)
  {
    ref.voxelToRas = { header.voxelSize[0], 0, 0, 0, 0, header.voxelSize[1], 0, 0, 0, 0,
      header.voxelSize[2], 0, 0, 0, 0, 1 };
    Warn(options, name + ": vox_to_ras is not recorded (vox_to_ras[3][3] == 0): derived from "
                         "the voxel size, " + header.voxelOrder +
        " voxel order and dimensions, the grid's corner at RAS 0");
  }
}

std::vector<TractHeaderEntry> EntriesOf(const unsigned char* h, const TrkHeader& header)
{
  std::vector<TractHeaderEntry> entries;
  auto add = [&](const char* key, std::vector<double> numbers, std::string text = "") {
    if (text.empty())
      for (std::size_t i = 0; i < numbers.size(); ++i)
        text += (i ? " " : "") + std::to_string(numbers[i]);
    entries.push_back({ key, text, numbers });
  };
  const bool swap = header.swap;
  add("dimensions", { double(header.dim[0]), double(header.dim[1]), double(header.dim[2]) });
  add("voxel_sizes", { header.voxelSize[0], header.voxelSize[1], header.voxelSize[2] });
  std::vector<double> origin, orientation;
  for (int i = 0; i < 3; ++i)
    origin.push_back(LoadFloat(h + kOrigin + 4 * i, swap));
  for (int i = 0; i < 6; ++i)
    orientation.push_back(LoadFloat(h + kImageOrientation + 4 * i, swap));
  add("origin", origin);
  add("vox_to_ras",
    std::vector<double>(header.voxToRas.begin(), header.voxToRas.end()));
  add("voxel_order", {}, header.voxelOrder);
  add("image_orientation_patient", orientation);
  add("n_scalars", { double(header.nScalars) });
  add("n_properties", { double(header.nProperties) });
  add("n_count", { double(header.nCount) });
  add("version", { double(header.version) });
  add("endianness", {}, header.swap != !HostIsLittleEndian() ? "big" : "little");
  return entries;
}


// Splits the interleaved scalar and property columns into one TractArray a name.
bool SplitArrays(const Column<float>& values, std::size_t width,
  const std::vector<std::pair<std::string, int>>& names, std::vector<TractArray>& out)
{
  const std::size_t tuples = width ? values.Size() / width : 0;
  std::size_t first = 0;
  for (const auto& named : names)
  {
    TractArray array;
    array.name = named.first;
    array.components = named.second;
    array.type = TractValueType::Float32;
    if (!array.bytes.ReserveExactly(4 * tuples * named.second))
      return false;
    float* dst = array.As<float>();
    for (std::size_t t = 0; t < tuples; ++t)
      for (int c = 0; c < named.second; ++c)
        *dst++ = values[t * width + first + c];
    array.bytes.Resize(4 * tuples * named.second);
    first += named.second;
    out.push_back(std::move(array));
  }
  return true;
}

// Reads the streamlines, transformed to RAS mm; false with `error` on truncation, NaN or abort.
struct BodyReader
{
  const unsigned char* data;
  std::size_t size;
  const std::string& name;
  const TrkHeader& header;
  const Matrix4& toRas;
  Tractogram& out;
  Column<float>& scalars;
  Column<float>& properties;
  std::string& error;
  const TractReadOptions& options;
  std::size_t at = kHeaderSize, vertices = 0, line = 0;

  std::size_t PointBytes() const { return 4 * (3 + std::size_t(this->header.nScalars)); }

  // Counts checked against the bytes that are there, then the columns reserved from them.
  bool Reserve()
  {
    const std::size_t ns = this->header.nScalars, np = this->header.nProperties;
    const std::size_t bodyBytes = this->size - kHeaderSize;
    // Every streamline takes 4 bytes at least, every point PointBytes(): the most there is.
    const std::size_t maxPoints = bodyBytes / this->PointBytes();
    const std::size_t maxLines = bodyBytes / (4 + 4 * np);
    const long long count = this->header.nCount;
    if (count > 0 && static_cast<std::size_t>(count) > maxLines)
    {
      this->error = this->name + ": n_count claims " + std::to_string(count) +
        " streamlines, the " + std::to_string(bodyBytes) + " bytes after the header hold " +
        std::to_string(maxLines) + " at most (truncated file?)";
      return false;
    }
    const std::size_t lines = count > 0 ? count : maxLines;
    if (!FitsLimit(this->options, double(maxPoints) * (12 + 4 * ns) + 8.0 * lines, this->name,
          this->error))
      return false;
    if (this->out.positions.bytes.ReserveExactly(12 * maxPoints) &&
      this->scalars.ReserveExactly(ns * maxPoints) && this->out.offsets.Push(0) &&
      (count == 0 ||
        (this->out.offsets.ReserveExactly(lines + 1) && this->properties.ReserveExactly(np * lines))))
      return true;
    this->error = this->name + ": not enough memory for " + std::to_string(maxPoints) + " points";
    return false;
  }

  // Point k of the current streamline at `at`: finite voxmm, finite RAS.
  bool Point(std::int32_t k)
  {
    double p[3];
    for (int c = 0; c < 3; ++c)
    {
      const std::uint32_t bits = Load32(this->data + this->at + 4 * c, this->header.swap);
      if (NonFiniteBits(bits))
        return this->Fail(k, " has a NaN or Inf coordinate (byte " + std::to_string(this->at) +
            "), expected finite voxmm coordinates");
      p[c] = BitsToFloat(bits);
    }
    float* q = this->out.positions.As<float>() + 3 * this->vertices++;
    const Matrix4& m = this->toRas;
    for (int r = 0; r < 3; ++r)
    {
      q[r] = static_cast<float>(m(r, 0) * p[0] + m(r, 1) * p[1] + m(r, 2) * p[2] + m(r, 3));
      if (!std::isfinite(q[r]))
        return this->Fail(k, " leaves the float range in RAS (voxel size and vox_to_ras scale "
                             "it past 3.4e38)");
    }
    for (int s = 0; s < this->header.nScalars; ++s)
      this->scalars.Push(LoadFloat(this->data + this->at + 12 + 4 * s, this->header.swap));
    return true;
  }

  bool Fail(std::int32_t k, const std::string& what)
  {
    this->error = this->name + ": streamline " + std::to_string(this->line) + ", point " +
      std::to_string(k) + what;
    return false;
  }

  // One streamline record: its count, points with scalars, properties.
  bool Record()
  {
    const std::size_t left = this->size - this->at;
    if (left < 4)
    {
      this->error = this->name + ": " + std::to_string(left) + " stray bytes at byte " +
        std::to_string(this->at) + " where streamline " + std::to_string(this->line) +
        " should begin";
      return false;
    }
    const std::int32_t n = LoadInt32(this->data + this->at, this->header.swap);
    const std::size_t np = this->header.nProperties;
    if (n < 0 || std::size_t(n) * this->PointBytes() + 4 * np > left - 4)
    {
      this->error = this->name + ": streamline " + std::to_string(this->line) + " claims " +
        std::to_string(n) + " points, " +
        (n < 0 ? std::string("a negative count") : "past the end of the file") + " (byte " +
        std::to_string(this->at) + " of " + std::to_string(this->size) + ")";
      return false;
    }
    this->at += 4;
    for (std::int32_t k = 0; k < n; ++k, this->at += this->PointBytes())
      if (!this->Point(k))
        return false;
    for (std::size_t s = 0; s < np; ++s, this->at += 4)
      if (!this->properties.Push(LoadFloat(this->data + this->at, this->header.swap)))
        return this->NoMemory();
    return this->out.offsets.Push(this->vertices) || this->NoMemory();
  }

  bool NoMemory()
  {
    this->error = this->name + ": not enough memory for the streamline offsets and properties";
    return false;
  }

  bool Run()
  {
    if (!this->Reserve())
      return false;
    const std::size_t count = static_cast<std::size_t>(this->header.nCount);
    while (this->at < this->size && (count == 0 || this->line < count))
    {
      if (!this->Record())
        return false;
      if (++this->line % 65536 == 0 &&
        !Continue(this->options, double(this->at) / double(this->size)))
      {
        this->error = "aborted";
        return false;
      }
    }
    if (this->at < this->size)
      Warn(this->options, this->name + ": " + std::to_string(this->size - this->at) +
          " bytes after the n_count = " + std::to_string(count) + " streamlines are ignored");
    this->out.positions.bytes.Resize(12 * this->vertices);
    this->scalars.Resize(this->header.nScalars * this->vertices);
    return true;
  }
};
} // namespace

// The voxmm -> RAS mm affine of nibabel's get_affine_trackvis_to_rasmm, in double.
bool trk::TrackvisToRas(const TractReference& ref, Matrix4& affine, std::string& why)
{
  Matrix4 v2r;
  for (int i = 0; i < 16; ++i)
    v2r(i / 4, i % 4) = ref.voxelToRas[i];
  std::array<int, 3> affAxis, affSign, hdrAxis, hdrSign;
  if (!AxisCodes(v2r.topLeftCorner<3, 3>(), affAxis, affSign))
  {
    why = "vox_to_ras has no direction for some axis (singular)";
    return false;
  }
  if (!OrderCodes(ref.voxelOrder, hdrAxis, hdrSign))
  {
    why = "voxel_order '" + ref.voxelOrder + "' is not three of R/L, A/P, S/I";
    return false;
  }
  Matrix4 scale = Matrix4::Identity(), shift = Matrix4::Identity(), reorient = Matrix4::Zero();
  for (int i = 0; i < 3; ++i)
  {
    if (!(ref.voxelSize[i] > 0) || !std::isfinite(ref.voxelSize[i]))
    {
      why = "voxel size " + std::to_string(ref.voxelSize[i]) + " is not a positive number";
      return false;
    }
    scale(i, i) = 1.0 / ref.voxelSize[i];
    shift(i, 3) = -0.5;
  }
  // nibabel's ornt_transform(header, affine) and inv_ornt_aff(ornt, dim): row i (header axis)
  // takes the affine axis with the same world axis, flipped when the signs differ.
  for (int i = 0; i < 3; ++i)
  {
    int j = 0;
    while (affAxis[j] != hdrAxis[i])
      ++j;
    const int flip = affSign[j] == hdrSign[i] ? 1 : -1;
    reorient(i, j) = flip;
    reorient(i, 3) = flip < 0 ? ref.dimensions[i] - 1.0 : 0.0;
  }
  reorient(3, 3) = 1;
  affine = v2r * reorient * shift * scale;
  return true;
}

bool ParseTrk(const unsigned char* data, std::size_t size, const std::string& name,
  Tractogram& out, std::string& error, const TractReadOptions& options)
{
  out = Tractogram();
  TrkHeader header;
  if (!ParseTrkHeader(data, size, name, header, error, options))
    return false;
  ReferenceOf(header, name, out.reference, options);
  Matrix4 toRas;
  std::string why;
  if (!trk::TrackvisToRas(out.reference, toRas, why))
  {
    error = name + ": " + why;
    return false;
  }
  out.positions.name = "Points";
  out.positions.components = 3;
  Column<float> scalars, properties;
  BodyReader body{ data, size, name, header, toRas, out, scalars, properties, error, options };
  if (!body.Run())
  {
    out = Tractogram();
    return false;
  }
  if (!SplitArrays(scalars, header.nScalars, header.scalars, out.pointData) ||
    !SplitArrays(properties, header.nProperties, header.properties, out.cellData))
  {
    out = Tractogram();
    error = name + ": not enough memory for the scalars and properties";
    return false;
  }
  out.header = EntriesOf(data, header);
  Continue(options, 1.0);
  return true;
}

bool ReadTrk(const std::string& path, Tractogram& out, std::string& error,
  const TractReadOptions& options)
{
  MappedFile file;
  if (!file.Open(path, error))
    return false;
  return ParseTrk(file.Data(), file.Size(), path, out, error, options);
}

} // namespace dti
