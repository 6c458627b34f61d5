#include "DTINifti.h"

#include "DTIMappedFile.h"
#include "DTIMemory.h"

#include <Eigen/Dense>
#include <zlib.h>

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

namespace dti
{
namespace nifti
{
namespace
{
constexpr std::size_t kHeaderBytes = 348;

template<class T>
T Load(const unsigned char* p, bool swap)
{
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap)
    std::reverse(b, b + sizeof(T));
  T value;
  std::memcpy(&value, b, sizeof(T));
  return value;
}

std::string Text(const unsigned char* p, std::size_t n)
{
  std::size_t length = 0;
  while (length < n && p[length] != 0)
    ++length;
  return std::string(reinterpret_cast<const char*>(p), length);
}

std::string Number(double v)
{
  char text[64];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

bool IsGzip(const std::string& path)
{
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f)
    return false;
  unsigned char magic[2] = { 0, 0 };
  const bool gz = std::fread(magic, 1, 2, f) == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
  std::fclose(f);
  return gz;
}

// Why `path` cannot be opened ("it does not exist", ...), empty when it is a readable file.
std::string Unreadable(const std::string& path, std::uint64_t& size)
{
  struct stat st;
  if (::stat(path.c_str(), &st) != 0)
    return "it does not exist";
  if (S_ISDIR(st.st_mode))
    return "it is a directory, expected a file";
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f)
    return "it is not readable (no read permission)";
  std::fclose(f);
  size = static_cast<std::uint64_t>(st.st_size);
  return std::string();
}

// gzread in pieces of at most 1 GiB (its count is an unsigned int); the bytes it gave.
std::uint64_t GzRead(gzFile gz, unsigned char* to, std::uint64_t n, std::string& error)
{
  std::uint64_t done = 0;
  while (done < n)
  {
    const unsigned int piece =
      static_cast<unsigned int>(std::min<std::uint64_t>(n - done, 1u << 30));
    const int got = gzread(gz, to + done, piece);
    if (got < 0)
    {
      int code = 0;
      error = std::string("the gzip stream is corrupt (") + gzerror(gz, &code) + ")";
      return done;
    }
    if (got == 0)
      break;
    done += static_cast<std::uint64_t>(got);
  }
  return done;
}

struct GzCloser
{
  void operator()(gzFile_s* gz) const
  {
    if (gz)
      gzclose(gz);
  }
};
using GzPtr = std::unique_ptr<gzFile_s, GzCloser>;
} // namespace

int BytesPerValue(int datatype)
{
  switch (datatype)
  {
    case UInt8:
    case Int8:
      return 1;
    case Int16:
    case UInt16:
      return 2;
    case Int32:
    case UInt32:
    case Float32:
      return 4;
    case Int64:
    case UInt64:
    case Float64:
      return 8;
    default:
      return 0;
  }
}

std::string DataTypeName(int datatype)
{
  switch (datatype)
  {
    case UInt8:
      return "uint8";
    case Int8:
      return "int8";
    case Int16:
      return "int16";
    case UInt16:
      return "uint16";
    case Int32:
      return "int32";
    case UInt32:
      return "uint32";
    case Int64:
      return "int64";
    case UInt64:
      return "uint64";
    case Float32:
      return "float32";
    case Float64:
      return "float64";
    case 1:
      return "binary (1 bit)";
    case 32:
      return "complex64";
    case 128:
      return "rgb24";
    case 1536:
      return "float128";
    case 1792:
      return "complex128";
    case 2048:
      return "complex256";
    case 2304:
      return "rgba32";
    default:
      return "code " + std::to_string(datatype);
  }
}

bool ParseHeader(const unsigned char* b, std::size_t size, Header& h, std::string& error)
{
  h = Header();
  if (size < kHeaderBytes)
  {
    error = "it has " + std::to_string(size) + " bytes, fewer than the 348 of a NIfTI-1 header";
    return false;
  }
  const std::int32_t native = Load<std::int32_t>(b, false);
  const std::int32_t swapped = Load<std::int32_t>(b, true);
  if (native == 540 || swapped == 540)
  {
    error = "it is a NIfTI-2 file (540-byte header); expected NIfTI-1 (convert it, e.g. with "
            "'mrconvert in.nii out.nii' or nibabel)";
    return false;
  }
  if (native != 348 && swapped != 348)
  {
    error = "its header size field is " + std::to_string(native) +
      ", expected 348 (NIfTI-1) in either byte order: not a NIfTI-1 file";
    return false;
  }
  const bool s = native != 348;
  h.swapped = s;
  const std::string magic = Text(b + 344, 4);
  if (magic == "ni1")
  {
    error = "it is the header of a .hdr/.img pair (magic 'ni1'); expected a single-file .nii "
            "(magic 'n+1'): convert it, e.g. with 'mrconvert in.hdr out.nii'";
    return false;
  }
  if (magic != "n+1")
  {
    error = "its magic is '" + magic +
      "', expected 'n+1' (a NIfTI-1 .nii; ANALYZE 7.5 files "
      "have no orientation and are not read)";
    return false;
  }
  for (int i = 0; i < 8; ++i)
  {
    h.dim[i] = Load<std::int16_t>(b + 40 + 2 * i, s);
    h.pixdim[i] = Load<float>(b + 76 + 4 * i, s);
  }
  if (h.dim[0] < 1 || h.dim[0] > 7)
  {
    error = "dim[0] is " + std::to_string(h.dim[0]) + ", expected 1 to 7 dimensions";
    return false;
  }
  for (int i = 1; i <= h.dim[0]; ++i)
  {
    if (h.dim[i] < 1)
    {
      error = "dim[" + std::to_string(i) + "] is " + std::to_string(h.dim[i]) +
        ", expected a size of at least 1";
      return false;
    }
  }
  for (int i = h.dim[0] + 1; i < 8; ++i)
    h.dim[i] = 1; // unused dimensions are size 1, whatever the file says
  for (int i = 0; i < 3; ++i)
    h.intentP[i] = Load<float>(b + 56 + 4 * i, s);
  h.intentCode = Load<std::int16_t>(b + 68, s);
  h.datatype = Load<std::int16_t>(b + 70, s);
  h.bitpix = Load<std::int16_t>(b + 72, s);
  h.voxOffset = Load<float>(b + 108, s);
  h.sclSlope = Load<float>(b + 112, s);
  h.sclInter = Load<float>(b + 116, s);
  h.xyztUnits = b[123];
  h.description = Text(b + 148, 80);
  h.qformCode = Load<std::int16_t>(b + 252, s);
  h.sformCode = Load<std::int16_t>(b + 254, s);
  for (int i = 0; i < 3; ++i)
  {
    h.quatern[i] = Load<float>(b + 256 + 4 * i, s);
    h.qoffset[i] = Load<float>(b + 268 + 4 * i, s);
    for (int j = 0; j < 4; ++j)
      h.srow[i][j] = Load<float>(b + 280 + 16 * i + 4 * j, s);
  }
  h.intentName = Text(b + 328, 16);
  const int bytes = BytesPerValue(h.datatype);
  if (bytes == 0)
  {
    error = "its datatype is " + DataTypeName(h.datatype) +
      ", expected one of uint8, int8, int16, uint16, int32, uint32, int64, uint64, float32, "
      "float64";
    return false;
  }
  if (h.bitpix != 8 * bytes)
  {
    error = "its bitpix is " + std::to_string(h.bitpix) + " but its datatype " +
      DataTypeName(h.datatype) + " has " + std::to_string(8 * bytes) + " bits";
    return false;
  }
  if (!std::isfinite(h.voxOffset) || h.voxOffset < 352 || h.voxOffset != std::floor(h.voxOffset))
  {
    error = "its vox_offset is " + Number(h.voxOffset) +
      ", expected a whole number of bytes of at least 352 (the header and its extension flag)";
    return false;
  }
  return true;
}

bool CountValues(
  const Header& h, std::uint64_t& voxels, std::uint64_t& perVoxel, std::string& error)
{
  // Each dim is below 2^15, seven of them multiply to 2^105: check before every product.
  const std::uint64_t limit = (std::uint64_t(1) << 62) / 8;
  std::uint64_t values = 1;
  voxels = 1;
  perVoxel = 1;
  for (int i = 1; i <= 7; ++i)
  {
    const std::uint64_t d = static_cast<std::uint64_t>(h.dim[i]);
    if (values > limit / d)
    {
      error = "its dimensions (dim[1..7]) multiply to more than 2^59 values: the header is "
              "corrupt";
      return false;
    }
    values *= d;
    (i <= 3 ? voxels : perVoxel) *= d;
  }
  return true;
}

const char* MatrixSourceName(MatrixSource source)
{
  switch (source)
  {
    case MatrixSource::SForm:
      return "sform";
    case MatrixSource::QForm:
      return "qform";
    default:
      return "pixdim";
  }
}

Eigen::Matrix4d QFormMatrix(const Header& h)
{
  double b = h.quatern[0], c = h.quatern[1], d = h.quatern[2];
  double a = 1.0 - (b * b + c * c + d * d);
  if (a < 1e-7)
  {
    // nifti1_io: a 180-degree rotation; renormalise (b, c, d) and take a = 0.
    const double n = std::sqrt(b * b + c * c + d * d);
    if (n > 0)
    {
      b /= n;
      c /= n;
      d /= n;
    }
    a = 0;
  }
  else
  {
    a = std::sqrt(a);
  }
  Eigen::Matrix3d r;
  r << a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c), 2 * (b * c + a * d),
    a * a + c * c - b * b - d * d, 2 * (c * d - a * b), 2 * (b * d - a * c), 2 * (c * d + a * b),
    a * a + d * d - c * c - b * b;
  double scale[3];
  for (int i = 0; i < 3; ++i)
    scale[i] = h.pixdim[i + 1] > 0 ? h.pixdim[i + 1] : 1.0;
  if (h.pixdim[0] < 0)
    scale[2] = -scale[2]; // qfac -1: a left-handed voxel grid
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (int col = 0; col < 3; ++col)
    m.block<3, 1>(0, col) = r.col(col) * scale[col];
  m(0, 3) = h.qoffset[0];
  m(1, 3) = h.qoffset[1];
  m(2, 3) = h.qoffset[2];
  return m;
}

bool VoxelToWorld(const Header& h, Eigen::Matrix4d& m, MatrixSource& source, std::string& warning,
  std::string& error)
{
  warning.clear();
  m = Eigen::Matrix4d::Identity();
  if (h.sformCode > 0)
  {
    source = MatrixSource::SForm;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c)
        m(r, c) = h.srow[r][c];
  }
  else if (h.qformCode > 0)
  {
    source = MatrixSource::QForm;
    m = QFormMatrix(h);
  }
  else
  {
    source = MatrixSource::PixDim;
    for (int i = 0; i < 3; ++i)
      m(i, i) = h.pixdim[i + 1] > 0 ? h.pixdim[i + 1] : 1.0;
    warning = "neither sform_code nor qform_code is set: the voxels are placed by pixdim alone "
              "(origin 0, axes x, y, z), as nifti1_io does; the world position is unknown";
  }
  const std::string which = std::string(MatrixSourceName(source));
  if (!m.allFinite())
  {
    error = "its " + which + " has a NaN or Inf entry, expected a finite voxel-to-world matrix";
    return false;
  }
  const Eigen::Matrix3d a = m.topLeftCorner<3, 3>();
  const double lengths = a.col(0).norm() * a.col(1).norm() * a.col(2).norm();
  if (!(lengths > 0) || !(std::abs(a.determinant()) > 1e-6 * lengths))
  {
    error = "its " + which + " is singular (determinant " + Number(a.determinant()) +
      "), expected three independent voxel axes";
    return false;
  }
  return true;
}

Eigen::Matrix3d PolarRotation(const Eigen::Matrix3d& a)
{
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

Image::~Image()
{
  this->Release();
}

void Image::Release()
{
  if (this->OwnerIsMapping)
    delete static_cast<MappedFile*>(this->Owner);
  else
    FreeMemory(this->Owner);
  this->Owner = nullptr;
  this->Values = nullptr;
  this->OwnerIsMapping = false;
}

bool Image::OpenHeader(const std::string& path, std::string& error)
{
  this->Release();
  const std::string why = Unreadable(path, this->DiskSize);
  if (!why.empty())
  {
    error = why;
    return false;
  }
  this->Compressed = IsGzip(path);
  unsigned char bytes[kHeaderBytes];
  std::size_t got = 0;
  if (this->Compressed)
  {
    GzPtr gz(gzopen(path.c_str(), "rb"));
    if (!gz)
    {
      error = "it cannot be opened as gzip";
      return false;
    }
    got = static_cast<std::size_t>(GzRead(gz.get(), bytes, kHeaderBytes, error));
    if (!error.empty())
      return false;
  }
  else
  {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    got = f ? std::fread(bytes, 1, kHeaderBytes, f) : 0;
    if (f)
      std::fclose(f);
  }
  if (!ParseHeader(bytes, got, this->Info, error) ||
    !CountValues(this->Info, this->VoxelCount, this->PerVoxel, error))
  {
    return false;
  }
  this->Bytes = BytesPerValue(this->Info.datatype);
  const double slope = this->Info.sclSlope;
  // nifti1.h: a slope of 0 means no scaling; a NaN slope (nibabel writes it) too.
  this->Scaled = std::isfinite(slope) && slope != 0 &&
    (slope != 1 || (std::isfinite(this->Info.sclInter) && this->Info.sclInter != 0));
  this->Slope = this->Scaled ? slope : 1;
  this->Inter = this->Scaled && std::isfinite(this->Info.sclInter) ? this->Info.sclInter : 0;
  if (!this->Compressed)
  {
    const double needed = this->Info.voxOffset + static_cast<double>(this->ValueBytes());
    if (static_cast<double>(this->DiskSize) < needed)
    {
      error = "it is truncated: " + std::to_string(this->DiskSize) + " bytes, but vox_offset " +
        Number(this->Info.voxOffset) + " + " + std::to_string(this->ValueBytes()) +
        " bytes of values (dim and datatype) need " + Number(needed);
      return false;
    }
  }
  return true;
}

bool Image::ReadValues(const std::string& path, double maxBytes, std::string& error)
{
  error.clear(); // the reads below stop at the first error they record
  if (!this->OpenHeader(path, error))
    return false;
  const std::uint64_t total = this->ValueBytes();
  const std::uint64_t offset = static_cast<std::uint64_t>(this->Info.voxOffset);
  if (!this->Compressed)
  {
    auto mapped = std::make_unique<MappedFile>();
    if (!mapped->Open(path, error))
      return false;
    if (mapped->Size() < offset + total)
    {
      error = "it is truncated: " + std::to_string(mapped->Size()) + " bytes, expected " +
        std::to_string(offset + total);
      return false;
    }
    this->Values = mapped->Data() + offset;
    this->Owner = mapped.release();
    this->OwnerIsMapping = true;
    return true;
  }
  if (static_cast<double>(total) > maxBytes)
  {
    error = "its values need " + std::to_string(total) +
      " bytes once decompressed, more than "
      "the " +
      Number(maxBytes) + " that are available";
    return false;
  }
  GzPtr gz(gzopen(path.c_str(), "rb"));
  if (!gz)
  {
    error = "it cannot be opened as gzip";
    return false;
  }
  gzbuffer(gz.get(), 1 << 17);
  // The header and extensions, then the values into a block that grows with what arrives.
  unsigned char skip[4096];
  std::uint64_t skipped = 0;
  while (skipped < offset && error.empty())
  {
    const std::uint64_t n =
      GzRead(gz.get(), skip, std::min<std::uint64_t>(sizeof skip, offset - skipped), error);
    if (n == 0)
      break;
    skipped += n;
  }
  std::uint64_t have = 0, capacity = 0;
  unsigned char* block = nullptr;
  while (skipped == offset && have < total && error.empty())
  {
    if (have == capacity)
    {
      const std::uint64_t grown =
        std::min<std::uint64_t>(total, std::max<std::uint64_t>(capacity * 2, 1 << 24));
      void* moved = GrowMemory(block, static_cast<std::size_t>(grown));
      if (!moved)
      {
        FreeMemory(block);
        error = "there is not enough memory for its " + std::to_string(total) + " value bytes";
        return false;
      }
      block = static_cast<unsigned char*>(moved);
      capacity = grown;
    }
    const std::uint64_t n = GzRead(gz.get(), block + have, capacity - have, error);
    if (n == 0)
      break;
    have += n;
  }
  unsigned char extra = 0;
  const bool longer = error.empty() && have == total && GzRead(gz.get(), &extra, 1, error) > 0;
  if (!error.empty() || skipped + have != offset + total || longer)
  {
    FreeMemory(block);
    if (error.empty())
    {
      error = longer
        ? "its decompressed stream is longer than vox_offset + the " + std::to_string(total) +
          " value bytes that dim and datatype give: the header is wrong"
        : "it is truncated: the decompressed stream ends after " + std::to_string(skipped + have) +
          " bytes, expected vox_offset + values = " + std::to_string(offset + total);
    }
    else
    {
      error = "it is truncated or corrupt: " + error;
    }
    return false;
  }
  this->Values = block;
  this->Owner = block;
  this->OwnerIsMapping = false;
  return true;
}

double Image::Raw(std::uint64_t voxel, std::uint64_t component) const
{
  const unsigned char* p =
    this->Values + (component * this->VoxelCount + voxel) * static_cast<std::uint64_t>(this->Bytes);
  const bool s = this->Info.swapped;
  switch (this->Info.datatype)
  {
    case UInt8:
      return p[0];
    case Int8:
      return static_cast<signed char>(p[0]);
    case Int16:
      return Load<std::int16_t>(p, s);
    case UInt16:
      return Load<std::uint16_t>(p, s);
    case Int32:
      return Load<std::int32_t>(p, s);
    case UInt32:
      return Load<std::uint32_t>(p, s);
    case Int64:
      return static_cast<double>(Load<std::int64_t>(p, s));
    case UInt64:
      return static_cast<double>(Load<std::uint64_t>(p, s));
    case Float32:
      return Load<float>(p, s);
    default:
      return Load<double>(p, s);
  }
}
} // namespace nifti
} // namespace dti
