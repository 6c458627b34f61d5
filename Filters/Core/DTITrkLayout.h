// DTITrkLayout.h: the TrackVis .trk header layout and nibabel's voxmm -> RAS affine, shared by
// the .trk reader (DTITrk.cxx) and writer (DTITrkWrite.cxx); private to the core.
#pragma once

#include "DTITractogram.h"

#include <Eigen/Dense>

#include <cstddef>
#include <string>

namespace dti
{
namespace trk
{
constexpr std::size_t kHeaderSize = 1000;
constexpr int kMaxNames = 10;
constexpr int kNameBytes = 20;

// Byte offsets of the fields of the header (the TrackVis file-format page; nibabel's
// header_2_dtype).
enum Field : std::size_t
{
  kIdString = 0,
  kDim = 6,
  kVoxelSize = 12,
  kOrigin = 24,
  kNScalars = 36,
  kScalarNames = 38,
  kNProperties = 238,
  kPropertyNames = 240,
  kVoxToRas = 440,
  kVoxelOrder = 948,
  kImageOrientation = 956,
  kNCount = 988,
  kVersion = 992,
  kHdrSize = 996
};


using Matrix4 = Eigen::Matrix4d;

/// voxmm -> RAS mm of `ref` as nibabel 5.0's get_affine_trackvis_to_rasmm composes it
/// (vox_to_ras . reorient(voxel_order -> axis codes of vox_to_ras) . shift(-0.5) .
/// diag(1 / voxel size)), in double; false with `why` for a singular vox_to_ras, a bad voxel
/// order or a voxel size that is not positive.
bool TrackvisToRas(const TractReference& ref, Matrix4& affine, std::string& why);
} // namespace trk
} // namespace dti
