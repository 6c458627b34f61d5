// DTITensorFit.h: diffusion tensors from diffusion-weighted signals, VTK-free (Eigen only).
//
// The contract between the fitting core (DTITensorFit.cxx) and the VTK filter
// (vtkDTITensorEstimation): a gradient scheme in world RAS axes, fitted voxel by voxel.
// Model: S_i = S0 exp(-b_i g_i^T D g_i). Directions are unit vectors in the output's world axes
// (the readers rotate them: NRRD measurement frame, FSL's bvecs in voxel axes with the x flip);
// a gradient whose norm is not 1 scales its b by |g|^2 (MRtrix3's rule), said once by
// DescribeScheme. Volumes with b <= b0Threshold are b = 0 volumes (their mean is the S0 guess).
#pragma once

#include "DTITensor.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace dti
{
namespace fit
{
enum class Method : int
{
  OLS = 0,  ///< linear least squares on log S
  WLS = 1,  ///< weighted linear least squares, weights S^2 from a first OLS fit
  IWLS = 2, ///< iterated WLS (MRtrix3 dwi2tensor's default: weights from the previous fit)
  NLLS = 3, ///< non-linear least squares on S (Levenberg-Marquardt from the WLS fit)
  RESTORE = 4 ///< NLLS with outlier rejection (Chang et al. 2005; needs Options::noiseSigma)
};

enum class Status : std::uint8_t
{
  Ok = 0,
  NonPositiveDefinite = 1, ///< fitted, but an eigenvalue < 0 (kept as fitted)
  Masked = 2,              ///< not fitted: outside the mask (tensor 0)
  Failed = 3,              ///< not fitted: no usable signal (all <= 0, NaN), tensor 0
};

struct Scheme
{
  std::vector<double> bValues;     ///< s/mm^2, one per volume
  std::vector<Vector3> directions; ///< one per volume, world axes (b = 0 volumes: any)
};

struct Options
{
  Method method = Method::IWLS;
  int iterations = 2;          ///< IWLS: reweightings (MRtrix3's -iter default 2)
  double b0Threshold = 10.0;   ///< s/mm^2: volumes at or below are b = 0
  double maximumB = 0.0;       ///< s/mm^2, 0: all shells; else volumes with b > this are left out
  int nllsIterations = 50;     ///< NLLS: Levenberg-Marquardt iterations at most
  /// RESTORE: the noise's standard deviation in signal units (> 0); residuals beyond 3 of it
  /// are outliers.
  double noiseSigma = 0.0;
  /// FitBatch: one voxel at a time (Fit) even where the CPU has AVX2 and FMA, for the same bits
  /// on every CPU (the AVX2 kernel's differ from Fit's in the last bits).
  bool portableKernel = false;
};

struct Result
{
  Tensor d = Tensor::Zero(); ///< mm^2/s
  double s0 = 0.0;
  double residual = 0.0;     ///< RMS of (S_fit - S) over the fitted volumes, relative to S0
  Status status = Status::Failed;
};

/// One scheme's precomputed fit (design matrix, its pseudo-inverse, the volumes used).
/// Thread-safe: Fit is const; give each thread its own Workspace.
class Fitter
{
public:
  /// False with `error` (what is wrong and what is expected) when the scheme cannot give a
  /// tensor: fewer than 6 non-collinear directions with b > b0Threshold among the kept
  /// volumes, no b = 0 volume and fewer than 7 weighted ones, NaN b or direction, sizes differ.
  bool Prepare(const Scheme& scheme, const Options& options, std::string& error);

  struct Workspace; ///< per-thread scratch (defined in the private DTITensorFitData.h)
  static Workspace* NewWorkspace();
  static void DeleteWorkspace(Workspace* w);

  /// Fits one voxel's `signals` (one per volume of the scheme, any order of volumes, as given).
  void Fit(const double* signals, Workspace& w, Result& out) const;

  /// Fits `count` voxels, voxel v's signals at signals + v * VolumeCount(), into out[v]. Where
  /// the CPU has AVX2 and FMA, OLS, WLS and IWLS run 4 voxels at once, vectorised across them
  /// (DTITensorFitLanes.h); NLLS, RESTORE, voxels with an unusable signal or a singular fit,
  /// and other CPUs go through Fit. A voxel's result depends on its signals only (not on
  /// `count` or its place in the batch) and equals Fit's to rounding (~1e-13 relative).
  void FitBatch(const double* signals, std::size_t count, Workspace& w, Result* out) const;

  /// "avx2-fma" or "one voxel a call": how FitBatch fits with these options on this CPU.
  std::string BatchKernel() const;

  /// One line for the user: volumes used, shells, b scaled by |g|^2 or not, b0 count.
  std::string DescribeScheme() const;

  int VolumeCount() const { return this->Volumes; }

private:
  struct Data;
  std::shared_ptr<const Data> D;
  int Volumes = 0;
};
} // namespace fit
} // namespace dti
