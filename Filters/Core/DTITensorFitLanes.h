// DTITensorFitLanes.h: private to DTITensorFit*.cxx, the batched linear fits (OLS, WLS, IWLS)
// of kLanes voxels at once, vectorised across the voxels (structure of arrays: volume i of lane
// v at [i * kLanes + v]), so that the log and exp of the signals and the sums over volumes run
// in SIMD registers. The kernel (DTITensorFitLanesKernel.h) is built for AVX2 with FMA
// (DTITensorFitLanesAvx2.cxx) and used where the CPU has both; elsewhere FitBatch fits one voxel
// at a time (a baseline x86-64 build of the kernel, its 4-double vectors split over SSE2
// registers, was slower than that). Every lane runs the same instructions, so a voxel's result
// does not depend on the lane or batch it is fitted in, nor on the thread count; it differs
// from the one-voxel fit's in the last bits (another summation order, FMA's single rounding).
//
// Plain pointers and numbers only: the kernel file includes neither Eigen nor the standard
// containers, so that no inline function compiled with AVX2 can be merged into baseline code.
#pragma once

namespace dti
{
namespace fit
{
constexpr int kLanes = 4; // one AVX2 register of doubles

/// The prepared scheme as the kernel reads it (SchemeData's arrays).
struct LaneScheme
{
  const double* rows = nullptr;  ///< n x 8: scaled design rows, padded with 0
  const double* pinv = nullptr;  ///< n x 8: the pseudo-inverse's columns, padded
  const double* outer = nullptr; ///< n x 28: row_i row_i^T, lower triangle by columns
  const int* kept = nullptr;     ///< n: the volume each row stands for
  int n = 0;                     ///< kept volumes
  int method = 0;                ///< 0 OLS, 1 WLS, 2 IWLS (NLLS is not batched)
  int iterations = 0;            ///< IWLS reweightings
  double pivotTolerance = 0;     ///< relative Cholesky pivot below which a lane fails
};

/// Scratch: five arrays of n * kLanes doubles.
struct LaneScratch
{
  double* s = nullptr; ///< signals
  double* y = nullptr; ///< their logs
  double* w = nullptr; ///< weights
  double* t = nullptr; ///< weights times logs
  double* f = nullptr; ///< log of the model, then the model
};

/// What the kernel leaves per lane.
struct LaneResults
{
  double p[7][kLanes];      ///< the parameters (scaled D, then ln S0)
  double s0[kLanes];        ///< exp(p[6])
  double residual[kLanes];  ///< RMS of S_fit - S over the volumes, relative to S0
  unsigned char done[kLanes]; ///< 0: the lane needs the one-voxel fit (an unusable signal, a
                              ///< singular system, an overflow): it fills in what is left
};

/// Fits the voxels whose signals (one per volume of the scheme, volumes as given) start at
/// signals[v], v < kLanes (padding lanes may repeat a voxel).
using LaneKernel = void (*)(const LaneScheme& scheme, const double* const* signals,
  LaneScratch& scratch, LaneResults& out);

/// Null where the compiler did not build the AVX2 + FMA kernel (not x86-64 GCC or Clang).
extern const LaneKernel kFitLanesAvx2;
} // namespace fit
} // namespace dti
