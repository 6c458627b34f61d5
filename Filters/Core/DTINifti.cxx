// DTINifti.cxx: the NIfTI-1 header (both byte orders) and the voxel-to-world matrix (DTINifti.h).
#include "DTINifti.h"

#include "DTINiftiBytes.h"

#include <Eigen/Dense>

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
using bytes::kHeaderBytes;
using bytes::Load;
using bytes::Number;
using bytes::Text;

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

namespace
{
// The size field and the magic: which byte order, and whether this is a NIfTI-1 single file.
bool CheckIdentity(const unsigned char* b, std::size_t size, bool& swap, std::string& error)
{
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
  swap = native != 348;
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
      "', expected 'n+1' (a NIfTI-1 .nii; ANALYZE 7.5 files have no orientation and are not "
      "read)";
    return false;
  }
  return true;
}

// The fields at their nifti1.h offsets, in native byte order.
void LoadFields(const unsigned char* b, bool s, Header& h)
{
  h.swapped = s;
  for (int i = 0; i < 8; ++i)
  {
    h.dim[i] = Load<std::int16_t>(b + 40 + 2 * i, s);
    h.pixdim[i] = Load<float>(b + 76 + 4 * i, s);
  }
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
}

// dim, datatype, bitpix and vox_offset make sense (unused dimensions become 1).
bool CheckFields(Header& h, std::string& error)
{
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
} // namespace

bool ParseHeader(const unsigned char* b, std::size_t size, Header& h, std::string& error)
{
  h = Header();
  bool swap = false;
  if (!CheckIdentity(b, size, swap, error))
    return false;
  LoadFields(b, swap, h);
  return CheckFields(h, error);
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
  const int units = h.xyztUnits & 0x07; // nifti1.h: 1 meter, 2 millimetre, 3 micron
  if (units == 1 || units == 3)
  {
    warning += std::string(warning.empty() ? "" : "; ") + "xyzt_units says " +
      (units == 1 ? "metres" : "microns") +
      ": the matrix is used as written, in millimetres as diffusion tools assume (nibabel "
      "does not rescale either)";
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

} // namespace nifti
} // namespace dti
