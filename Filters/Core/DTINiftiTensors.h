// DTINiftiTensors.h: what the values of a NIfTI tensor file mean, VTK-free.
//
// Diffusion tools write six-volume tensor files in three orders and two frames, and say which
// only sometimes (the intent code, the description). This file holds the one table of layouts
// (the component orders themselves are DTITensor.h's ComponentOrder), the rules that pick one
// when the user leaves TensorLayout at Auto, and the rotation into world RAS:
//
//   layout             order (6 values)           tool that writes it          frame (Auto)
//   LowerTriangle      xx xy yy xz yz zz          NIfTI intent 1005, DIPY      FSL voxel
//   UpperTriangle      xx xy xz yy yz zz          FSL dtifit --save_tensor     FSL voxel
//   Mrtrix             xx yy zz xy xz yz          MRtrix3 dwi2tensor           world
//   Full               9 values, row-major        NIfTI intent 1004            world
//   EigenSet           dtifit _V1 _V2 [_V3] _L1 _L2 _L3 files                  FSL voxel
//
// Frames: World means the values are in the world (scanner, RAS) axes of the voxel-to-world
// matrix, as MRtrix3 writes them. FslVoxel means FSL's bvec frame: the image's voxel axes, with
// x negated when det(A) > 0 (A the voxel-to-world 3x3; MRtrix3 docs/concepts/dw_scheme.rst and
// FSL's FAQ); DIPY's tensors are in that frame when DIPY was given FSL bvecs, as it always is in
// practice. To world: D_world = Q D Q^T with Q = R F, R = PolarRotation(A), F = diag(-1, 1, 1)
// when det(A) > 0 and the identity otherwise.
#pragma once

#include "DTINifti.h"
#include "DTITensor.h"

#include <string>

namespace dti
{
namespace nifti
{
enum class Layout : int
{
  Auto = 0,
  LowerTriangle = 1,
  UpperTriangle = 2,
  Mrtrix = 3,
  Full = 4,
  EigenSet = 5,
  NotTensor = 6
};

enum class Frame : int
{
  Auto = 0,
  World = 1,
  FslVoxel = 2
};

/// One row of the table above.
struct LayoutInfo
{
  Layout layout;
  const char* name;     ///< as the GUI lists it ("Lower Triangle (NIfTI, DIPY)", ...)
  const char* tool;     ///< who writes it
  ComponentOrder order; ///< DTITensor.h's order of the values (EigenSet/NotTensor: unused)
  int values;           ///< values per voxel in the file (6, 9; 3 for each EigenSet vector)
  Frame frame;          ///< the frame Auto takes for it
};

/// The row of `layout` (Auto has a row too: name "Auto").
const LayoutInfo& InfoOf(Layout layout);
const char* FrameName(Frame frame); ///< "Auto", "World", "FSL Voxel"

/// What ChooseLayout decided.
struct LayoutChoice
{
  Layout layout = Layout::NotTensor;
  Frame frame = Frame::World;
  bool assumed = false; ///< Auto took a guess the file does not state (warn about it)
  std::string reason;   ///< one sentence: why this layout and frame, how to change them
};

/// Picks the layout and frame for the file `path` with header `h` given the user's requests.
/// Auto layout: a name ending in _V1.nii[.gz] with 3 values a voxel -> EigenSet; intent 1005
/// with 6 values or a 5-D file with dim[5] = 6 -> LowerTriangle; intent 1004 or a 5-D file with
/// dim[5] = 9 -> Full; 4-D with 6 volumes -> Mrtrix when the description starts with "MRtrix"
/// (mrconvert writes "MRtrix version: ..."), else UpperTriangle (FSL's dtifit, which writes 4-D
/// files without an intent; DIPY's own files are 5-D with intent 1005) with `assumed` set;
/// anything else -> NotTensor. Auto frame: the layout's tool's. False with `error` when a forced
/// layout does not fit the number of values a voxel has.
bool ChooseLayout(const Header& h, const std::string& path, Layout layout, Frame frame,
  LayoutChoice& choice, std::string& error);

/// Checks Auto's guess for a 4-D six-volume file against the values themselves: a diffusion
/// tensor's diagonal entries are positive (D_ii = e_i^T D e_i > 0 for a positive definite D),
/// its off-diagonal ones are negative about half the time, and the three orders put different
/// entries on the diagonal (upper: 0 3 5, diagonal first: 0 1 2, lower: 0 2 5). For each order,
/// the share of the non-zero voxels (every voxel up to 2^20, then evenly spaced ones) whose
/// three diagonal entries are > 0 is measured; when the guessed order's share is below 0.9 and
/// another's is at least 0.97, that order is taken instead (with its tool's frame unless the
/// frame was set). Either way `choice.reason` gains the shares. Returns true when it changed
/// the layout. Does nothing for a choice that was not assumed.
bool CheckGuessAgainstValues(const Image& image, Frame frame, LayoutChoice& choice);

/// Q of D_world = Q D Q^T for values in `frame` (World: identity; FslVoxel: R F, see above) of
/// an image with voxel-to-world 3x3 `a`.
Eigen::Matrix3d FrameToWorld(Frame frame, const Eigen::Matrix3d& a);

/// The tensor of `voxel` of `image` read in `layout` (6 or 9 values a voxel; scaled values).
Tensor FileTensor(const Image& image, Layout layout, std::uint64_t voxel);

/// The sibling files of a dtifit _V1 file: V[0..2], L[0..2] (V[2] empty when there is no _V3).
struct EigenSetPaths
{
  std::string v[3], l[3];
};

/// Finds _V2, _V3, _L1, _L2, _L3 beside `v1Path` (either .nii or .nii.gz each). False with
/// `error` naming the files that are missing (V2 or V3, and L1, L2, L3 are needed).
bool FindEigenSet(const std::string& v1Path, EigenSetPaths& paths, std::string& error);

/// True when `path` ends in _V1.nii or _V1.nii.gz.
bool IsEigenSetName(const std::string& path);

/// D = sum_i L_i v_i v_i^T of one voxel, with v3 = v1 x v2 when `v3` is null (and v2 = v3 x v1
/// when `v2` is null); the vectors are normalised first (dtifit writes unit vectors to float
/// precision; a zero vector gives a zero term).
Tensor EigenSetTensor(const Image* v[3], const Image* l[3], std::uint64_t voxel);
} // namespace nifti
} // namespace dti
