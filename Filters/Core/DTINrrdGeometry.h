// DTINrrdGeometry.h: what a NRRD header means for a DTI volume, free of VTK and of Teem.
//
// The reader (Filters/vtkDTINrrdReader) parses files with Teem and copies the header fields it
// needs into a Header; Interpret() decides which axis holds the per-voxel components, what they
// are (scalars, vectors, tensors), where every voxel lies in the output space, and which
// rotation the vectors and tensors need. Kept apart from Teem and VTK so that the geometry is
// unit-tested (Testing/Cxx/TestNrrdGeometry.cxx) and fuzzed (Testing/Fuzz) on its own.
//
// Conventions (NRRD format specification, teem.sourceforge.net/nrrd/format.html):
// - "space origin" is the position of the centre of the first sample, whatever the centering;
//   "space directions" are the steps from one sample to the next along each axis, so they hold
//   spacing, rotation and flips. Per-axis "spacings" / "axis mins" (files without "space") place
//   samples by their centering: node samples at min + i * spacing, cell samples at
//   min + (i + 1/2) * spacing.
// - The "measurement frame" vectors are the COLUMNS of M; a vector v or tensor D measured in
//   that frame is M v, M D M^T in the world space of the file.
// - World spaces convert to RAS by negating coordinates: LPS (x, y), LAS (x). Spaces without an
//   anatomical meaning (scanner-xyz, 3D-right-handed, ...) are kept as they are.
#pragma once

#include "DTITensor.h"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace dti
{
namespace nrrd
{
/// NRRD "space" values, in the order of Teem's nrrdSpace enum (nrrdEnums.h).
enum class Space
{
  Unknown = 0, ///< no "space" field (or only "space dimension")
  RightUp,
  RightDown,
  RAS,
  LAS,
  LPS,
  RAST,
  LAST,
  LPST,
  ScannerXYZ,
  ScannerXYZTime,
  RightHanded3D,
  LeftHanded3D,
  RightHanded3DTime,
  LeftHanded3DTime
};
constexpr int kLastSpace = static_cast<int>(Space::LeftHanded3DTime);

/// NRRD axis "kinds", in the order of Teem's nrrdKind enum (nrrdEnums.h).
enum class AxisKind
{
  Unknown = 0,
  Domain,
  Space,
  Time,
  List,
  Point,
  Vector,
  CovariantVector,
  Normal,
  Stub,
  Scalar,
  Complex,
  Vector2,
  Color3,
  RGBColor,
  HSVColor,
  XYZColor,
  Color4,
  RGBAColor,
  Vector3,
  Gradient3,
  Normal3,
  Vector4,
  Quaternion,
  SymMatrix2D,
  MaskedSymMatrix2D,
  Matrix2D,
  MaskedMatrix2D,
  SymMatrix3D,       ///< xx xy xz yy yz zz
  MaskedSymMatrix3D, ///< mask xx xy xz yy yz zz
  Matrix3D,          ///< xx xy xz yx yy yz zx zy zz
  MaskedMatrix3D     ///< mask, then the nine of Matrix3D
};
constexpr int kLastAxisKind = static_cast<int>(AxisKind::MaskedMatrix3D);

/// NRRD "centerings", in the order of Teem's nrrdCenter enum.
enum class Centering
{
  Unknown = 0,
  Node,
  Cell
};

/// One axis of the file, as the header states it (NaN / empty where the header is silent).
struct Axis
{
  std::size_t size = 0;
  AxisKind kind = AxisKind::Unknown;
  Centering centering = Centering::Unknown;
  double spacing = std::numeric_limits<double>::quiet_NaN();
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> direction; ///< "space directions" entry (spaceDimension values); empty: none
};

/// The header fields that decide geometry and meaning.
struct Header
{
  Space space = Space::Unknown;
  unsigned int spaceDimension = 0; ///< 0: no "space" and no "space dimension"
  std::vector<Axis> axes;          ///< in file order (axis 0 is the fastest)
  std::vector<double> origin;      ///< "space origin" (spaceDimension values); empty: none
  /// "measurement frame": spaceDimension vectors, each the COLUMN of M; empty: none.
  std::vector<std::vector<double>> measurementFrame;
};

/// What the per-voxel values are.
enum class Content
{
  Scalar,                ///< one value per voxel
  Components,            ///< a list (DWI series, colours, labels, ...): copied as they are
  Vector3,               ///< a 3-vector in the measurement frame: rotated like the tensors
  SymmetricTensor,       ///< 3D-symmetric-matrix (6 values)
  MaskedSymmetricTensor, ///< 3D-masked-symmetric-matrix (7 values, the first a confidence)
  Tensor,                ///< 3D-matrix (9 values)
  MaskedTensor           ///< 3D-masked-matrix (10 values, the first a confidence)
};

/// True for the four tensor contents.
bool IsTensor(Content content);
/// True for the masked tensor contents (the first component is a confidence).
bool IsMasked(Content content);
/// Number of file values per voxel of a tensor content (6, 7, 9 or 10; 0 otherwise).
int TensorValueCount(Content content);

struct Options
{
  /// Express the output in RAS (true) or keep the coordinates of the file's own space.
  bool outputInRAS = true;
  /// Rotate vectors and tensors by the measurement frame (false: take them as world-oriented;
  /// the frame is then not checked either, so a singular or malformed frame is no error).
  bool applyMeasurementFrame = true;
  /// Largest accepted number of voxels, and of values (voxels x components).
  std::uint64_t maxPoints = (std::uint64_t{ 1 } << 31) - 1;
  std::uint64_t maxValues = std::uint64_t{ 1 } << 33;
  /// Accepted range of a voxel spacing (the length of a space direction), in file units.
  double minSpacing = 1e-6;
  double maxSpacing = 1e6;
  /// Largest accepted |coordinate| of the origin.
  double maxOrigin = 1e9;
  /// Largest accepted deviation of M^T M from the identity (frames are rotations or flips).
  double frameTolerance = 1e-3;
};

/// Everything the reader needs to build the output image.
struct Interpretation
{
  int componentAxis = -1;                ///< file axis holding the components; -1: none
  std::array<int, 3> spatialAxes{ { -1, -1, -1 } }; ///< file axis of image i, j, k; -1: padded
  std::array<std::size_t, 3> dimensions{ { 1, 1, 1 } }; ///< samples along image i, j, k
  std::size_t components = 1;            ///< file values per voxel
  Content content = Content::Scalar;

  // Geometry of the output image: point (i, j, k) is at origin + direction * (spacing .* ijk).
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d spacing = Eigen::Vector3d::Ones();
  Eigen::Matrix3d direction = Eigen::Matrix3d::Identity(); ///< unit columns, may be a flip

  Space fileSpace = Space::Unknown;
  Space outputSpace = Space::Unknown;
  bool hasOrigin = false;           ///< false: the origin is 0 (or axis mins), not a statement
  bool hasSpaceDirections = false;  ///< false: per-axis spacing (or 1), identity directions
  Eigen::Matrix3d spaceToOutput = Eigen::Matrix3d::Identity(); ///< S: file space -> output
  bool hasMeasurementFrame = false;
  Eigen::Matrix3d measurementFrame = Eigen::Matrix3d::Identity(); ///< M (columns = frame)
  bool measurementFrameApplied = false;
  /// R: what multiplies vectors (R v) and tensors (R D R^T) of the file: S M, or S.
  Eigen::Matrix3d valueRotation = Eigen::Matrix3d::Identity();
};

/// Interprets `header`. On failure returns false and says in `error` what was wrong and what
/// was expected (one sentence, no trailing period).
bool Interpret(const Header& header, const Options& options, Interpretation& result,
  std::string& error);

/// The NRRD name of a space ("right-anterior-superior", ...; "none" for Unknown).
const char* SpaceName(Space space);
/// The NRRD name of a kind ("3D-symmetric-matrix", ...).
const char* KindName(AxisKind kind);

/// D' = R D R^T.
Tensor RotateTensor(const Eigen::Matrix3d& rotation, const Tensor& d);

/// Converts the file values of one voxel of a tensor content (NRRD order, masked ones with
/// their confidence first) into a 9-component row-major tensor rotated by `rotation`;
/// `confidence` gets the mask value (1 for the unmasked kinds). A symmetric input stays exactly
/// symmetric.
void ConvertTensor(const double* values, Content content, const Eigen::Matrix3d& rotation,
  double out9[9], double& confidence);

/// The gradient table of a DWI series (NA-MIC convention, "modality:=DWMRI").
struct DwiTable
{
  double bValue = 0; ///< DWMRI_b-value: the b-value of the longest gradient
  /// Unit gradient directions (DWMRI_gradient_NNNN normalized; 0 for b = 0 volumes), in the
  /// measurement frame.
  std::vector<Eigen::Vector3d> gradients;
  /// b-value of each volume: bValue * (|g| / max |g|)^2, the NA-MIC convention for tables
  /// with several shells (and tables whose gradients are not unit vectors).
  std::vector<double> bValues;
};

enum class DwiStatus
{
  NotDwi, ///< no "modality:=DWMRI" key
  Ok,
  Error
};

/// Reads the DWMRI keys of `keyValues` (gradients DWMRI_gradient_0000.. with optional
/// DWMRI_NEX_NNNN repeats). `volumes` is the length of the component axis; the table must have
/// exactly that many gradients.
DwiStatus ParseDwi(const std::vector<std::pair<std::string, std::string>>& keyValues,
  std::size_t volumes, DwiTable& table, std::string& error);
} // namespace nrrd
} // namespace dti
