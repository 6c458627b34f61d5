// DTINrrdGeometry.cxx: the meaning of a NRRD header for a DTI volume (see DTINrrdGeometry.h).
#include "DTINrrdGeometry.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

namespace dti
{
namespace nrrd
{
namespace
{
bool Finite(double v)
{
  return std::isfinite(v);
}

bool IsDomainKind(AxisKind kind)
{
  return kind == AxisKind::Unknown || kind == AxisKind::Domain || kind == AxisKind::Space ||
    kind == AxisKind::Time;
}

bool HasTime(Space space)
{
  return space == Space::RAST || space == Space::LAST || space == Space::LPST ||
    space == Space::ScannerXYZTime || space == Space::RightHanded3DTime ||
    space == Space::LeftHanded3DTime;
}

// How many of the space's coordinates are spatial (the rest, at most one, is time).
unsigned int SpatialCoordinates(const Header& header)
{
  if (HasTime(header.space))
  {
    return header.spaceDimension - 1;
  }
  return header.spaceDimension;
}

// The diagonal S that takes coordinates of an anatomical space to RAS (identity when the
// space is not anatomical or the user keeps the file's space); `output` gets the result space.
Eigen::Matrix3d SpaceToOutput(Space space, bool outputInRAS, Space& output)
{
  Eigen::Vector3d sign(1, 1, 1);
  output = space;
  if (outputInRAS)
  {
    switch (space)
    {
      case Space::RAS:
      case Space::RAST:
        output = Space::RAS;
        break;
      case Space::LAS:
      case Space::LAST:
        sign = Eigen::Vector3d(-1, 1, 1);
        output = Space::RAS;
        break;
      case Space::LPS:
      case Space::LPST:
        sign = Eigen::Vector3d(-1, -1, 1);
        output = Space::RAS;
        break;
      default:
        break;
    }
  }
  return sign.asDiagonal();
}

// Completes `columns` (the unit directions of `known` spatial axes) to three columns with
// right-handed unit vectors perpendicular to the known ones, for padded axes of size 1.
void CompleteFrame(Eigen::Matrix3d& columns, int known)
{
  if (known == 1)
  {
    const Eigen::Vector3d a = columns.col(0);
    // The coordinate axis least aligned with a gives a well-conditioned perpendicular.
    Eigen::Vector3d::Index least;
    a.cwiseAbs().minCoeff(&least);
    Eigen::Vector3d b = Eigen::Vector3d::Unit(least);
    b = (b - b.dot(a) * a).normalized();
    columns.col(1) = b;
  }
  if (known <= 2)
  {
    columns.col(2) = columns.col(0).cross(columns.col(1)).normalized();
  }
}

// A number as %g prints it ("1e-120", "0.5", "-3"): never "-0.000000" for a small value.
std::string Num(double v)
{
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string Vec(const Eigen::Vector3d& v)
{
  std::ostringstream s;
  s << "(" << v[0] << ", " << v[1] << ", " << v[2] << ")";
  return s.str();
}

bool ContentOf(const Axis& axis, Content& content, std::string& error)
{
  const std::size_t n = axis.size;
  auto expect = [&](std::size_t wanted, Content c) {
    if (n != wanted)
    {
      error = std::string("the ") + KindName(axis.kind) + " axis has " + std::to_string(n) +
        " components, expected " + std::to_string(wanted);
      return false;
    }
    content = c;
    return true;
  };
  switch (axis.kind)
  {
    case AxisKind::SymMatrix3D:
      return expect(6, Content::SymmetricTensor);
    case AxisKind::MaskedSymMatrix3D:
      return expect(7, Content::MaskedSymmetricTensor);
    case AxisKind::Matrix3D:
      return expect(9, Content::Tensor);
    case AxisKind::MaskedMatrix3D:
      return expect(10, Content::MaskedTensor);
    case AxisKind::SymMatrix2D:
    case AxisKind::MaskedSymMatrix2D:
    case AxisKind::Matrix2D:
    case AxisKind::MaskedMatrix2D:
      error = std::string("2-D tensors (kind ") + KindName(axis.kind) +
        ") are not supported, expected a 3D-symmetric-matrix, 3D-masked-symmetric-matrix, "
        "3D-matrix or 3D-masked-matrix axis";
      return false;
    case AxisKind::Vector3:
    case AxisKind::Gradient3:
    case AxisKind::Normal3:
      return expect(3, Content::Vector3);
    case AxisKind::Vector:
    case AxisKind::CovariantVector:
    case AxisKind::Normal:
      content = n == 3 ? Content::Vector3 : Content::Components;
      return true;
    case AxisKind::Stub:
    case AxisKind::Scalar:
      return expect(1, Content::Scalar);
    default:
      content = n == 1 ? Content::Scalar : Content::Components;
      return true;
  }
}
} // namespace

bool IsTensor(Content content)
{
  return TensorValueCount(content) > 0;
}

bool IsMasked(Content content)
{
  return content == Content::MaskedSymmetricTensor || content == Content::MaskedTensor;
}

int TensorValueCount(Content content)
{
  switch (content)
  {
    case Content::SymmetricTensor:
      return 6;
    case Content::MaskedSymmetricTensor:
      return 7;
    case Content::Tensor:
      return 9;
    case Content::MaskedTensor:
      return 10;
    default:
      return 0;
  }
}

// Which axes are spatial: with a space, those with a space direction that moves in space;
// without, those whose kind is a domain kind (or unknown). The rest are component axes.
static bool ClassifyAxes(const Header& header, std::vector<int>& spatial, std::vector<int>& other,
  std::string& error)
{
  const std::size_t dim = header.axes.size();
  const unsigned int sd = header.spaceDimension;
  const unsigned int spatialCoords = SpatialCoordinates(header);
  for (std::size_t a = 0; a < dim; ++a)
  {
    const Axis& axis = header.axes[a];
    bool isSpatial = false;
    if (sd > 0)
    {
      if (!axis.direction.empty())
      {
        if (axis.direction.size() != sd)
        {
          error = "the space direction of axis " + std::to_string(a) + " has " +
            std::to_string(axis.direction.size()) + " coordinates, expected " +
            std::to_string(sd);
          return false;
        }
        for (double v : axis.direction)
        {
          if (!Finite(v))
          {
            error = "the space direction of axis " + std::to_string(a) + " is not finite";
            return false;
          }
        }
        double spatialNorm = 0;
        for (unsigned int c = 0; c < spatialCoords; ++c)
          spatialNorm += axis.direction[c] * axis.direction[c];
        const bool movesInTime = spatialCoords < sd && axis.direction[spatialCoords] != 0;
        if (spatialNorm > 0 && movesInTime)
        {
          error = "the space direction of axis " + std::to_string(a) +
            " mixes space and time, expected a purely spatial or purely temporal step";
          return false;
        }
        // A purely temporal axis (a time series) becomes the component axis.
        isSpatial = spatialNorm > 0 || !movesInTime;
      }
    }
    else
    {
      isSpatial = IsDomainKind(axis.kind);
    }
    (isSpatial ? spatial : other).push_back(static_cast<int>(a));
  }
  if (spatial.empty())
  {
    error = "no axis is spatial, expected 1 to 3 axes with space directions or domain kinds";
    return false;
  }
  if (spatial.size() > 3)
  {
    error = std::to_string(spatial.size()) +
      " spatial axes, expected at most 3 (give the component axis a kind such as list or "
      "3D-symmetric-matrix, or a space direction of none)";
    return false;
  }
  if (other.size() > 1)
  {
    error = std::to_string(other.size()) +
      " non-spatial axes, expected at most one axis of per-voxel components";
    return false;
  }

  return true;
}

// Spacing, unit directions (`columns`) and origin of the spatial axes in the file's space,
// from the space directions and space origin, or per-axis spacings and mins without a space.
static bool SpatialGeometry(const Header& header, const Options& options,
  const std::vector<int>& spatial, Interpretation& result, Eigen::Matrix3d& columns,
  Eigen::Vector3d& origin, std::string& error)
{
  const unsigned int sd = header.spaceDimension;
  const unsigned int spatialCoords = SpatialCoordinates(header);
  if (sd > 0)
  {
    result.hasSpaceDirections = true;
    for (std::size_t s = 0; s < spatial.size(); ++s)
    {
      const Axis& axis = header.axes[spatial[s]];
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      for (unsigned int c = 0; c < std::min(spatialCoords, 3u); ++c)
        d[c] = axis.direction[c];
      const double length = d.norm();
      if (!(length >= options.minSpacing && length <= options.maxSpacing))
      {
        error = "axis " + std::to_string(spatial[s]) + " has a spacing of " +
          Num(length) + " (space direction " + Vec(d) + "), expected between " +
          Num(options.minSpacing) + " and " + Num(options.maxSpacing);
        return false;
      }
      result.spacing[s] = length;
      columns.col(s) = d / length;
    }
    if (!header.origin.empty())
    {
      if (header.origin.size() != sd)
      {
        error = "the space origin has " + std::to_string(header.origin.size()) +
          " coordinates, expected " + std::to_string(sd);
        return false;
      }
      for (unsigned int c = 0; c < std::min(spatialCoords, 3u); ++c)
        origin[c] = header.origin[c];
      result.hasOrigin = true;
    }
  }
  else
  {
    // Per-axis spacing and mins: the samples lie on the coordinate axes.
    for (std::size_t s = 0; s < spatial.size(); ++s)
    {
      const Axis& axis = header.axes[spatial[s]];
      const bool cell = axis.centering == Centering::Cell;
      double step = axis.spacing;
      if (!Finite(step) && Finite(axis.min) && Finite(axis.max))
      {
        const double intervals =
          cell ? static_cast<double>(axis.size) : static_cast<double>(axis.size) - 1.0;
        step = intervals > 0 ? (axis.max - axis.min) / intervals : std::nan("");
      }
      if (!Finite(step))
      {
        step = 1.0; // NRRD's default when nothing is said
      }
      const double length = std::abs(step);
      if (!(length >= options.minSpacing && length <= options.maxSpacing))
      {
        error = "axis " + std::to_string(spatial[s]) + " has a spacing of " +
          Num(step) + ", expected a magnitude between " +
          Num(options.minSpacing) + " and " + Num(options.maxSpacing);
        return false;
      }
      result.spacing[s] = length;
      columns(s, s) = step < 0 ? -1.0 : 1.0;
      if (Finite(axis.min))
      {
        origin[s] = axis.min + (cell ? 0.5 * step : 0.0);
        result.hasOrigin = true;
      }
    }
  }
  for (int c = 0; c < 3; ++c)
  {
    if (!(std::abs(origin[c]) <= options.maxOrigin))
    {
      error = "the origin " + Vec(origin) + " is not finite or beyond " +
        Num(options.maxOrigin);
      return false;
    }
  }
  return true;
}

// The measurement frame M (identity when absent). It matters only for vectors and tensors (and
// a DWI's gradients). With options.applyMeasurementFrame off the frame is not used, so a frame
// that is malformed, not finite or not orthonormal is no error: a finite sd x sd frame is
// still recorded (hasMeasurementFrame), a malformed or non-finite one is left out.
static bool MeasurementFrameOf(
  const Header& header, const Options& options, Interpretation& result, std::string& error)
{
  const unsigned int sd = header.spaceDimension;
  if (header.measurementFrame.empty())
  {
    return true;
  }
  // A problem is an error only when the frame is to be applied.
  auto reject = [&](const std::string& why) {
    if (options.applyMeasurementFrame)
    {
      error = why;
      return false;
    }
    return true;
  };
  if (header.measurementFrame.size() != sd)
  {
    return reject("the measurement frame has " + std::to_string(header.measurementFrame.size()) +
      " vectors, expected " + std::to_string(sd));
  }
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  for (unsigned int col = 0; col < sd; ++col)
  {
    if (header.measurementFrame[col].size() != sd)
    {
      return reject("measurement frame vector " + std::to_string(col) + " has " +
        std::to_string(header.measurementFrame[col].size()) + " coordinates, expected " +
        std::to_string(sd));
    }
    for (unsigned int row = 0; row < sd; ++row)
    {
      const double v = header.measurementFrame[col][row];
      if (!Finite(v))
      {
        return reject("the measurement frame is not finite");
      }
      if (col < 3 && row < 3)
        M(row, col) = v;
    }
  }
  if (sd == 2)
  {
    M(2, 2) = 1.0;
  }
  const double deviation = (M.transpose() * M - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(deviation <= options.frameTolerance))
  {
    std::ostringstream s;
    s << "the measurement frame is not orthonormal (|M^T M - I| = " << deviation
      << "), expected a rotation or a reflection (or set ApplyMeasurementFrame off to read the "
         "values as they are)";
    if (!reject(s.str()))
    {
      return false;
    }
  }
  result.hasMeasurementFrame = true;
  result.measurementFrame = M;
  return true;
}

bool Interpret(
  const Header& header, const Options& options, Interpretation& result, std::string& error)
{
  result = Interpretation();
  result.fileSpace = header.space;
  const std::size_t dim = header.axes.size();
  if (dim == 0)
  {
    error = "the file has no axes";
    return false;
  }
  for (std::size_t a = 0; a < dim; ++a)
  {
    if (header.axes[a].size == 0)
    {
      error = "axis " + std::to_string(a) + " has size 0, expected at least 1 sample";
      return false;
    }
  }
  const unsigned int sd = header.spaceDimension;
  if (sd > 0 && (sd < 2 || sd > 4))
  {
    error = "the space has dimension " + std::to_string(sd) + ", expected 2, 3 or 4 (3-D + time)";
    return false;
  }
  if (HasTime(header.space) && sd != 4)
  {
    error = "a space with time must have dimension 4";
    return false;
  }
  const unsigned int spatialCoords = SpatialCoordinates(header);
  if (sd > 0 && spatialCoords > 3)
  {
    error = "the space has dimension 4 without a time coordinate, expected at most 3 spatial "
            "coordinates";
    return false;
  }

  std::vector<int> spatial, other;
  if (!ClassifyAxes(header, spatial, other, error))
  {
    return false;
  }
  if (!other.empty())
  {
    const Axis& axis = header.axes[other[0]];
    result.componentAxis = other[0];
    result.components = axis.size;
    if (!ContentOf(axis, result.content, error))
    {
      return false;
    }
  }
  for (std::size_t s = 0; s < spatial.size(); ++s)
  {
    result.spatialAxes[s] = spatial[s];
    result.dimensions[s] = header.axes[spatial[s]].size;
  }

  // Size limits before anything allocates (the product is checked step by step: no overflow).
  std::uint64_t points = 1;
  for (std::size_t n : result.dimensions)
  {
    if (n > options.maxPoints || points > options.maxPoints / n)
    {
      error = "the image has more than " + std::to_string(options.maxPoints) + " voxels";
      return false;
    }
    points *= n;
  }
  if (result.components > options.maxValues / points)
  {
    error = "the image has more than " + std::to_string(options.maxValues) + " values";
    return false;
  }

  Space output = Space::Unknown;
  const Eigen::Matrix3d S = SpaceToOutput(header.space, options.outputInRAS, output);
  result.outputSpace = output;
  result.spaceToOutput = S;

  // Geometry in the file's space, then in the output space.
  Eigen::Matrix3d columns = Eigen::Matrix3d::Identity();
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  if (!SpatialGeometry(header, options, spatial, result, columns, origin, error))
  {
    return false;
  }
  // Independent directions: the volume of the unit frame (or the area for two axes).
  const int known = static_cast<int>(spatial.size());
  const double independence = known == 3 ? std::abs(columns.determinant())
    : known == 2                         ? columns.col(0).cross(columns.col(1)).norm()
                                         : 1.0;
  if (!(independence >= 1e-6))
  {
    error = "the space directions of the spatial axes are (nearly) parallel, expected "
            "independent directions";
    return false;
  }
  CompleteFrame(columns, known);
  result.direction = S * columns;
  result.origin = S * origin;

  if (!MeasurementFrameOf(header, options, result, error))
  {
    return false;
  }
  result.measurementFrameApplied = result.hasMeasurementFrame && options.applyMeasurementFrame;
  result.valueRotation =
    result.measurementFrameApplied ? Eigen::Matrix3d(S * result.measurementFrame) : S;
  return true;
}

const char* SpaceName(Space space)
{
  switch (space)
  {
    case Space::RightUp:
      return "right-up";
    case Space::RightDown:
      return "right-down";
    case Space::RAS:
      return "right-anterior-superior";
    case Space::LAS:
      return "left-anterior-superior";
    case Space::LPS:
      return "left-posterior-superior";
    case Space::RAST:
      return "right-anterior-superior-time";
    case Space::LAST:
      return "left-anterior-superior-time";
    case Space::LPST:
      return "left-posterior-superior-time";
    case Space::ScannerXYZ:
      return "scanner-xyz";
    case Space::ScannerXYZTime:
      return "scanner-xyz-time";
    case Space::RightHanded3D:
      return "3D-right-handed";
    case Space::LeftHanded3D:
      return "3D-left-handed";
    case Space::RightHanded3DTime:
      return "3D-right-handed-time";
    case Space::LeftHanded3DTime:
      return "3D-left-handed-time";
    default:
      return "none";
  }
}

const char* KindName(AxisKind kind)
{
  static const char* const names[] = { "unknown", "domain", "space", "time", "list", "point",
    "vector", "covariant-vector", "normal", "stub", "scalar", "complex", "2-vector", "3-color",
    "RGB-color", "HSV-color", "XYZ-color", "4-color", "RGBA-color", "3-vector", "3-gradient",
    "3-normal", "4-vector", "quaternion", "2D-symmetric-matrix", "2D-masked-symmetric-matrix",
    "2D-matrix", "2D-masked-matrix", "3D-symmetric-matrix", "3D-masked-symmetric-matrix",
    "3D-matrix", "3D-masked-matrix" };
  const int k = static_cast<int>(kind);
  return k >= 0 && k <= kLastAxisKind ? names[k] : "unknown";
}
} // namespace nrrd
} // namespace dti
