/**
 * @class vtkDTINiftiReader
 * @brief Reads NIfTI-1 volumes (.nii, .nii.gz): diffusion tensors from FSL, MRtrix3 and DIPY
 * in world RAS, and any other NIfTI volume (FA, masks, DWI series) in the same geometry.
 *
 * The NIfTI side (header in either byte order, gzip, datatypes, scl_slope, the voxel-to-world
 * matrix from the sform, else the qform, else pixdim) is the VTK-free core
 * Filters/Core/DTINifti.h; what six or nine values a voxel mean (layout, frame, the rotation
 * into world axes) is Filters/Core/DTINiftiTensors.h. This class moves the numbers into a
 * vtkImageData as vtkDTINrrdReader does:
 *
 * - geometry: origin, spacing (the lengths of the matrix's columns) and the direction matrix
 *   (vtkImageData::SetDirectionMatrix) reproduce the voxel-to-world matrix exactly, in RAS mm
 *   (OutputSpace RAS), or the voxel grid itself (VOXEL_SPACE: origin 0, spacing pixdim, axes
 *   x y z, as ParaView's own NIfTI reader places it);
 * - tensors (TensorLayout/TensorFrame, see DTINiftiTensors.h): a 9-component row-major active
 *   tensor point array "Tensors", D_out = Q D Q^T in world RAS axes (or voxel axes), float (double
 *   for float64 files); and the point array "Mask": 0 where the file's tensor is all zero, 1
 *   elsewhere. FSL's dtifit and DIPY write exact zeros outside the brain mask they were given;
 *   those voxels are not "isotropic tissue" and the mask keeps DTI Fiber Tracking (Mask Array)
 *   and thresholds away from them, as the NRRD masked kinds' confidence does;
 * - anything else: active scalars "ImageScalars", every volume (dim[4..7]) a component, in the
 *   file's type (float, or double for 32/64-bit types, when scl_slope/scl_inter scale it).
 *
 * When Auto has to assume a layout (4-D, 6 volumes, no intent code), the guess is checked
 * against the values (the order whose diagonal entries are positive, CheckGuessAgainstValues)
 * and one warning and the information property LayoutInformation (shown in the panel) say
 * which layout was used and how to change it. Field data record the layout, frame, the reason,
 * the voxel-to-world matrix and its source (sform, qform, pixdim) and the rotation applied to
 * the values. Progress: inflating a .nii.gz up to 0.2, the conversion after it; abort between
 * blocks. The representation is ParaView's default for an image (Outline), as for
 * vtkDTINrrdReader. See docs/nifti-tensors.md.
 *
 * Bad input (a file that is missing, not NIfTI-1, truncated, with a singular or NaN matrix, a
 * dim that overflows, a wrong vox_offset, an unsupported datatype, a forced layout that does not
 * fit, an incomplete dtifit set, NaN/Inf values, not fitting the memory budget of
 * vtkDTIMemoryBudget.h) gives one vtkErrorMacro naming the file, an empty output and an error
 * code; the pipeline request itself succeeds, as vtkDTINrrdReader's.
 */
#pragma once

#include "DTIFibersFiltersModule.h" // for export macro

#include <vtkImageAlgorithm.h>

#include <memory>
#include <string>

namespace dti
{
namespace nifti
{
class Image;
}
}
struct vtkDTINiftiReaderPlan; // what the header says (vtkDTINiftiReader.cxx)
class vtkImageData;

class DTIFIBERSFILTERS_EXPORT vtkDTINiftiReader : public vtkImageAlgorithm
{
public:
  static vtkDTINiftiReader* New();
  vtkTypeMacro(vtkDTINiftiReader, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;


  ///@{
  /// The .nii or .nii.gz file to read (for a dtifit set: the _V1 file).
  vtkSetFilePathMacro(FileName);
  vtkGetFilePathMacro(FileName);
  ///@}

  /// 1 when `name` is a NIfTI-1 single file (.nii, gzipped or not), 0 otherwise.
  virtual int CanReadFile(const char* name);

  enum OutputSpaceType
  {
    RAS = 0,        ///< world RAS mm through the sform/qform
    VOXEL_SPACE = 1 ///< the voxel grid: origin 0, spacing pixdim, values in voxel axes
  };

  ///@{
  /// The space of the output points and tensors. Default RAS. Another value: an error at the
  /// next update (kept as set, not clamped).
  vtkSetMacro(OutputSpace, int);
  vtkGetMacro(OutputSpace, int);
  ///@}

  enum NonFiniteSamplesType
  {
    REJECT_FILE = 0,      ///< an error and an empty output
    REPLACE_WITH_ZERO = 1 ///< such voxels become 0 and are marked in "NonFiniteSample"
  };

  ///@{
  /// What a NaN or Inf value does. Default REJECT_FILE. REPLACE_WITH_ZERO sets every value of
  /// such a voxel (and its Mask) to 0 and adds the point array "NonFiniteSample" (1 there).
  vtkSetMacro(NonFiniteSamples, int);
  vtkGetMacro(NonFiniteSamples, int);
  ///@}

  ///@{
  /// How six (or nine) values a voxel are laid out: dti::nifti::Layout (0 Auto, 1 Lower
  /// Triangle, 2 Upper Triangle (FSL), 3 Diagonal First (MRtrix3), 4 Full 3x3, 5 dtifit eigen
  /// set, 6 Not A Tensor). Default Auto.
  vtkSetMacro(TensorLayout, int);
  vtkGetMacro(TensorLayout, int);
  ///@}

  ///@{
  /// The frame the tensor values are in: dti::nifti::Frame (0 Auto: the layout's tool's,
  /// 1 World (scanner axes, MRtrix3), 2 FSL Voxel (voxel axes, x negated when det > 0)).
  vtkSetMacro(TensorFrame, int);
  vtkGetMacro(TensorFrame, int);
  ///@}

  ///@{
  /// FSL's gradient files of a DWI series (dcm2niix, mrconvert -export_grad_fsl): BValuesFile
  /// (.bval, one b-value per volume, s/mm^2) and BVectorsFile (.bvec, three rows of one value
  /// per volume, or one row of three per volume), in FSL's frame (voxel axes, x negated when
  /// det > 0). Both or neither; with them the reader reads the file as a DWI series (Tensor
  /// Layout Auto becomes Not A Tensor) and adds the field arrays "DWIBValues" and
  /// "DWIGradients" (rotated into the output's axes: world RAS, or voxel axes for Voxel
  /// Space), the names the DTI Nrrd Reader uses, for DTI Tensor Estimation. Default none.
  vtkSetFilePathMacro(BValuesFile);
  vtkGetFilePathMacro(BValuesFile);
  vtkSetFilePathMacro(BVectorsFile);
  vtkGetFilePathMacro(BVectorsFile);
  ///@}

  /// What the last RequestInformation decided: the layout, frame and matrix source, and why
  /// (for the panel's information property).
  const char* GetLayoutInformation() { return this->LayoutInformation.c_str(); }

protected:
  vtkDTINiftiReader();
  ~vtkDTINiftiReader() override;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// Checks the properties; false after a vtkErrorMacro.
  bool CheckRequest();

  /// The layout asked of the file: TensorLayout, except Auto with gradient files (a DWI).
  int EffectiveLayout() const;

  /// Reads BValuesFile and BVectorsFile for the `volumes` volumes of the file and adds them
  /// to `image`'s field data in the output's axes; false after a vtkErrorMacro.
  bool AddGradientScheme(const vtkDTINiftiReaderPlan& plan, int volumes, vtkImageData* image);

  /// Reads the values of the file (or of the dtifit set) after checking the memory budget;
  /// false after a vtkErrorMacro and an error code.
  bool ReadFiles(const vtkDTINiftiReaderPlan& plan, dti::nifti::Image& file,
    std::unique_ptr<dti::nifti::Image> (&v)[3], std::unique_ptr<dti::nifti::Image> (&l)[3]);

  /// Checks an assumed layout against the values and warns about the guess (and about a
  /// matrix from pixdim alone); updates LayoutInformation.
  void CheckGuess(vtkDTINiftiReaderPlan& plan, const dti::nifti::Image& file);

  /// Fills `image`'s point arrays from the read files (NaN/Inf handled as NonFiniteSamples
  /// says); false after a vtkErrorMacro; `completed` false when the user aborted.
  bool FillImage(const vtkDTINiftiReaderPlan& plan, const dti::nifti::Image& file,
    const std::unique_ptr<dti::nifti::Image> (&v)[3],
    const std::unique_ptr<dti::nifti::Image> (&l)[3], vtkImageData* image, bool& completed);

  char* FileName = nullptr;
  char* BValuesFile = nullptr;
  char* BVectorsFile = nullptr;
  int OutputSpace = RAS;
  int NonFiniteSamples = REJECT_FILE;
  int TensorLayout = 0;
  int TensorFrame = 0;
  std::string LayoutInformation;
  std::string CheckedInformation; ///< LayoutInformation after RequestData checked a guess
  vtkMTimeType CheckedAt = 0;     ///< this->GetMTime() of that check
  bool HeaderUsable = false;      ///< set by RequestInformation: the header passed every check
  vtkMTimeType DataFailedAt = 0;  ///< this->GetMTime() when RequestData last failed

private:
  vtkDTINiftiReader(const vtkDTINiftiReader&) = delete;
  void operator=(const vtkDTINiftiReader&) = delete;
};
