// DTINifti.h: NIfTI-1 images (.nii, .nii.gz), VTK-free: the header in either byte order, the
// voxel-to-world matrix (sform, else qform, else pixdim), and the voxel values as doubles.
//
// Only single-file NIfTI-1 ("n+1") is read: .hdr/.img pairs ("ni1") and NIfTI-2 (540-byte
// header) are refused by name, so that the user knows what to convert. Sources: the NIfTI-1
// header nifti1.h (NIfTI DFWG) and nifti1_io.c (nifti_quatern_to_mat44), whose rules this file
// follows where the standard leaves room (qfac 0 means 1, pixdim <= 0 means 1).
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace dti
{
namespace nifti
{
/// The NIfTI-1 datatype codes this reader knows (nifti1.h DT_*).
enum DataType : int
{
  UInt8 = 2,
  Int16 = 4,
  Int32 = 8,
  Float32 = 16,
  Float64 = 64,
  Int8 = 256,
  UInt16 = 512,
  UInt32 = 768,
  Int64 = 1024,
  UInt64 = 1280
};

constexpr int kIntentSymMatrix = 1005; ///< NIFTI_INTENT_SYMMATRIX
constexpr int kIntentGenMatrix = 1004; ///< NIFTI_INTENT_GENMATRIX
constexpr int kIntentVector = 1007;    ///< NIFTI_INTENT_VECTOR

/// The fields of a NIfTI-1 header that the reader uses, in native byte order.
struct Header
{
  bool swapped = false;        ///< the file's byte order is not this machine's
  std::int64_t dim[8] = { 0 }; ///< dim[0] = number of dimensions (1..7), dim[1..7] sizes
  double pixdim[8] = { 0 };    ///< pixdim[0] = qfac
  int datatype = 0;
  int bitpix = 0;
  double voxOffset = 0;
  double sclSlope = 0, sclInter = 0;
  int intentCode = 0;
  double intentP[3] = { 0, 0, 0 };
  int qformCode = 0, sformCode = 0;
  double quatern[3] = { 0, 0, 0 }; ///< b, c, d
  double qoffset[3] = { 0, 0, 0 };
  double srow[3][4] = { { 0 } };
  int xyztUnits = 0;
  std::string description; ///< descrip (80 characters at most)
  std::string intentName;
};

/// Bytes of one value of `datatype`, 0 when the type is not supported.
int BytesPerValue(int datatype);

/// The name of a datatype code ("float32", "complex64", ...; "code N" when unknown).
std::string DataTypeName(int datatype);

/// Parses the first 348 bytes of `bytes` (`size` available). False with `error` (what is wrong
/// and what was expected) for a short file, a size field that is 348 in neither byte order, a
/// NIfTI-2 or .hdr/.img header, dim[0] outside 1..7, a size < 1, an unsupported datatype, a
/// bitpix that disagrees with it, a negative or non-finite vox_offset.
bool ParseHeader(const unsigned char* bytes, std::size_t size, Header& header, std::string& error);

/// Number of voxels of the first three dimensions (1 for missing ones), and of the values
/// behind each voxel (the product of dim[4..7]). False (with `error`) when the products do
/// not fit in 2^62 bytes.
bool CountValues(
  const Header& header, std::uint64_t& voxels, std::uint64_t& perVoxel, std::string& error);

/// Where the voxel-to-world matrix came from.
enum class MatrixSource
{
  SForm,
  QForm,
  PixDim
};
const char* MatrixSourceName(MatrixSource source); ///< "sform", "qform", "pixdim"

/// The qform's matrix (nifti_quatern_to_mat44): R from the quaternion (b, c, d; a from their
/// norm), columns scaled by pixdim[1..3] (<= 0 means 1) with the third negated when
/// qfac = pixdim[0] < 0, translation qoffset.
Eigen::Matrix4d QFormMatrix(const Header& header);

/// The voxel-to-world 4x4 in RAS mm: the sform when sform_code > 0, else the qform when
/// qform_code > 0, else diag(pixdim[1..3]) at the origin (`warning` then says so; it also says
/// when xyzt_units declares metres or microns, which are not rescaled). False with
/// `error` when the matrix has a NaN or Inf, or its 3x3 is singular (a zero column, or
/// |det| < 1e-6 of the product of its column lengths).
bool VoxelToWorld(const Header& header, Eigen::Matrix4d& matrix, MatrixSource& source,
  std::string& warning, std::string& error);

/// The rotation part of a voxel-to-world 3x3: its polar factor U V^T (orthogonal; a reflection
/// when det < 0), i.e. the directions of the voxel axes with shears and scales removed.
Eigen::Matrix3d PolarRotation(const Eigen::Matrix3d& a);

/// A NIfTI file's header and its value bytes (the bytes after vox_offset, exactly as many as
/// the header says, in the file's byte order).
class Image
{
public:
  /// Reads the header of `path` (.nii or .nii.gz, decided by the gzip magic, not the name).
  bool OpenHeader(const std::string& path, std::string& error);

  /// Reads the values too. `maxBytes` bounds what is read: a header that claims more fails
  /// before anything is allocated. For .nii the file is mapped (no copy); for .nii.gz the
  /// values are decompressed into a buffer that grows with what the stream really holds (a
  /// claim of 10^12 bytes with 40 bytes of gzip allocates nothing), and the stream must hold
  /// exactly vox_offset + the values (a longer one is an error: the header is wrong).
  bool ReadValues(const std::string& path, double maxBytes, std::string& error);

  /// Called by ReadValues of a .nii.gz with the share of the values inflated so far (0 to 1),
  /// every 8 MiB: inflating is the slow part of reading a large .nii.gz.
  void SetProgress(std::function<void(double)> progress) { this->Progress = std::move(progress); }

  const Header& GetHeader() const { return this->Info; }
  bool IsCompressed() const { return this->Compressed; }
  std::uint64_t Voxels() const { return this->VoxelCount; }
  std::uint64_t ValuesPerVoxel() const { return this->PerVoxel; }
  std::uint64_t ValueBytes() const { return this->VoxelCount * this->PerVoxel * this->Bytes; }
  /// The file's size on disk (the compressed size for .nii.gz).
  std::uint64_t FileSize() const { return this->DiskSize; }

  /// Value `component` (0 .. ValuesPerVoxel()-1) of voxel `voxel` (x fastest), as stored: no
  /// scaling. Only after ReadValues.
  double Raw(std::uint64_t voxel, std::uint64_t component) const;
  /// The same with scl_slope / scl_inter applied (when the slope is finite and non-zero).
  double Value(std::uint64_t voxel, std::uint64_t component) const
  {
    const double raw = this->Raw(voxel, component);
    return this->Scaled ? raw * this->ScaleSlope + this->ScaleInter : raw;
  }
  bool HasScaling() const { return this->Scaled; }
  double Slope() const { return this->ScaleSlope; }     ///< scl_slope in use (1 without scaling)
  double Intercept() const { return this->ScaleInter; } ///< scl_inter in use (0 without scaling)
  /// Value `component` of `voxel` as stored, in the C++ type T of the file's datatype
  /// (exact for 64-bit integers, which a double would round).
  template<class T>
  T RawAs(std::uint64_t voxel, std::uint64_t component) const
  {
    unsigned char b[sizeof(T)];
    std::memcpy(b, this->Values + (component * this->VoxelCount + voxel) * sizeof(T), sizeof(T));
    if (this->Info.swapped)
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i)
        std::swap(b[i], b[sizeof(T) - 1 - i]);
    T value;
    std::memcpy(&value, b, sizeof(T));
    return value;
  }
  /// The value bytes themselves (file byte order).
  const unsigned char* Data() const { return this->Values; }

  ~Image();
  Image() = default;
  Image(const Image&) = delete;
  Image& operator=(const Image&) = delete;

private:
  void Release();
  bool MapValues(const std::string& path, std::string& error);
  bool InflateValues(const std::string& path, double maxBytes, std::string& error);
  std::function<void(double)> Progress;
  Header Info;
  bool Compressed = false;
  bool Scaled = false;
  double ScaleSlope = 1, ScaleInter = 0;
  int Bytes = 0;
  std::uint64_t VoxelCount = 0, PerVoxel = 0, DiskSize = 0;
  const unsigned char* Values = nullptr;
  void* Owner = nullptr; ///< the mapping (MappedFile) or the decompressed buffer
  bool OwnerIsMapping = false;
};
} // namespace nifti
} // namespace dti
