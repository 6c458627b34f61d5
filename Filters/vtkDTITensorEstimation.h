/**
 * @class vtkDTITensorEstimation
 * @brief Diffusion tensors fitted to a diffusion-weighted image (DWI), voxel by voxel.
 *
 * Input: a vtkImageData whose DWI array (input array 0, default the active scalars) has one
 * component per volume, with the gradient scheme in field data: "DWIBValues" (one b-value per
 * volume, s/mm^2) and "DWIGradients" (3 components, one direction per volume, in the image's
 * world axes), as the DTI Nrrd Reader writes for a DWI file (measurement frame applied) and the
 * DTI Nifti Reader writes when given FSL bvals / bvecs files (rotated out of FSL's voxel frame).
 *
 * Output: the same geometry, with point arrays "Tensors" (9 components, row-major, mm^2/s, the
 * active tensors, in the gradients' world axes), "S0", "Residual" (RMS misfit relative to S0),
 * "FitStatus" (uint8, dti::fit::Status: 0 ok, 1 non-positive-definite, 2 masked, 3 failed) and
 * optionally "FA" and "MeanDiffusivity" (Filters/Core/DTIMeasures.h, the Tensor Measures'
 * code). The fit itself is Filters/Core/DTITensorFit.h (OLS, WLS, iterated WLS, NLLS).
 *
 * A voxel is masked (tensor 0, FitStatus 2) when the optional MaskArray (a point array) is 0
 * there, or when its mean b = 0 signal is at or below S0MaskThreshold (0: no such mask).
 * Voxels are independent, so the output does not depend on the number of threads.
 */
#pragma once

#include "DTIFibersFiltersModule.h" // for export macro

#include <vtkImageAlgorithm.h>

#include <string>
#include <vector>

class vtkDataArray;
class vtkImageData;
struct vtkDTITensorEstimationOutputs;
namespace dti
{
namespace fit
{
class Fitter;
}
}

class DTIFIBERSFILTERS_EXPORT vtkDTITensorEstimation : public vtkImageAlgorithm
{
public:
  static vtkDTITensorEstimation* New();
  vtkTypeMacro(vtkDTITensorEstimation, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum FitMethods
  {
    OLS = 0,
    WLS = 1,
    ITERATED_WLS = 2,
    NLLS = 3,
    RESTORE = 4
  };

  ///@{
  /// The fit: 0 OLS (log-linear least squares), 1 WLS (weights from an OLS fit), 2 iterated
  /// WLS (MRtrix3 dwi2tensor's default), 3 NLLS (Levenberg-Marquardt on the signal), 4 RESTORE
  /// (NLLS with outlier rejection, Chang et al. 2005; needs NoiseSigma). Default 2.
  vtkSetMacro(FitMethod, int);
  vtkGetMacro(FitMethod, int);
  ///@}

  ///@{
  /// Iterated WLS: reweightings (MRtrix3's -iter, default 2). At least 1.
  vtkSetMacro(Iterations, int);
  vtkGetMacro(Iterations, int);
  ///@}

  ///@{
  /// RESTORE: the noise's standard deviation in the signals' units (> 0); residuals beyond 3 of
  /// it are outliers. Default 0 (an error for RESTORE).
  vtkSetMacro(NoiseSigma, double);
  vtkGetMacro(NoiseSigma, double);
  ///@}

  ///@{
  /// Volumes with b at or below this (s/mm^2) are b = 0 volumes. Default 10 (scanners write
  /// b = 5 or 10 for their b = 0 volumes).
  vtkSetMacro(B0Threshold, double);
  vtkGetMacro(B0Threshold, double);
  ///@}

  ///@{
  /// Volumes with b above this are left out of the fit (DTI is meant for b <= ~1500); 0 keeps
  /// every shell. Default 0.
  vtkSetMacro(MaximumB, double);
  vtkGetMacro(MaximumB, double);
  ///@}

  ///@{
  /// Optional point array (one component): voxels where it is 0 are masked. Null, empty or
  /// "None": no mask array. Default none.
  vtkSetStringMacro(MaskArray);
  vtkGetStringMacro(MaskArray);
  ///@}

  ///@{
  /// Voxels whose mean b = 0 signal is at or below this are masked (background); 0: no such
  /// mask. Default 0.
  vtkSetMacro(S0MaskThreshold, double);
  vtkGetMacro(S0MaskThreshold, double);
  ///@}

  ///@{
  /// "FA" and "MeanDiffusivity" point arrays. Default on and off.
  vtkSetMacro(ComputeFA, bool);
  vtkGetMacro(ComputeFA, bool);
  vtkBooleanMacro(ComputeFA, bool);
  vtkSetMacro(ComputeMD, bool);
  vtkGetMacro(ComputeMD, bool);
  vtkBooleanMacro(ComputeMD, bool);
  ///@}

  /// The scheme as the last fit used it (volumes, shells, b0 count), for the panel.
  const char* GetSchemeInformation() { return this->SchemeInformation.c_str(); }

protected:
  vtkDTITensorEstimation();
  ~vtkDTITensorEstimation() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// The DWI array (input array 0, else the active scalars), one tuple per point; null after
  /// an error.
  vtkDataArray* SelectDWI(vtkInformationVector** inputVector, vtkImageData* input);

  /// Reads the scheme from field data and prepares `fitter` (the core's checks: enough
  /// directions, sizes); the b = 0 volumes' indices for the S0 mask. False after an error.
  bool PrepareFit(vtkImageData* input, vtkDataArray* dwi, dti::fit::Fitter& fitter,
    std::vector<int>& b0Volumes);

  /// Fits every voxel of `dwi` into `out`, in parallel blocks with progress and abort; warns
  /// about unusable voxels. False after an error (a DWI array that is not numbers).
  bool FitVoxels(vtkDataArray* dwi, const dti::fit::Fitter& fitter, const unsigned char* mask,
    const std::vector<int>& b0Volumes, const vtkDTITensorEstimationOutputs& out);

  /// The MaskArray of `input`, or null when none is chosen; false (after an error) when the
  /// chosen one does not exist or is not one value per point.
  bool SelectMask(vtkImageData* input, vtkDataArray*& mask);

private:
  vtkDTITensorEstimation(const vtkDTITensorEstimation&) = delete;
  void operator=(const vtkDTITensorEstimation&) = delete;

  char* MaskArray = nullptr;
  int FitMethod = ITERATED_WLS;
  int Iterations = 2;
  double NoiseSigma = 0.0;
  double B0Threshold = 10.0;
  double MaximumB = 0.0;
  double S0MaskThreshold = 0.0;
  bool ComputeFA = true;
  bool ComputeMD = false;
  std::string SchemeInformation;
};
