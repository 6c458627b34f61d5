/**
 * @class vtkDTINrrdReader
 * @brief Reads NRRD volumes (.nrrd, .nhdr) with Teem, DTI tensors with their orientation,
 * measurement frame and mask.
 *
 * Parsing is Teem's (nrrdLoad: every encoding, detached and multi-file data, every sample
 * type, both endians). What the header means (which axis holds the components, where every
 * voxel is, which rotation the tensors need) is decided by the VTK-free core
 * Filters/Core/DTINrrdGeometry.h; this class only moves the numbers into a vtkImageData:
 *
 * - tensor kinds (3D-symmetric-matrix, 3D-masked-symmetric-matrix, 3D-matrix,
 *   3D-masked-matrix): a 9-component row-major active tensor point array "Tensors",
 *   D_out = R D R^T with R = S M (M the measurement frame, S the file space -> RAS flip);
 *   the masked kinds' confidence becomes the point array "Mask";
 * - 3-vectors: rotated the same way (R v), active vectors "Vectors";
 * - anything else (scalars, label maps, colours, DWI series): active scalars "ImageScalars"
 *   with the file's sample type and all its components; DWI series (modality:=DWMRI) keep
 *   their b-value and gradient table (rotated into the output space) as field data.
 *
 * Geometry: origin, spacing and the direction matrix (vtkImageData::SetDirectionMatrix) carry
 * the space directions with their rotation and flips, in RAS (or the file's own space).
 * Field data records what was applied (spaces, measurement frame, rotation, units, kinds).
 *
 * Bad input (unreadable, truncated or inconsistent files, unsupported kinds, NaN/Inf samples,
 * zero-sized axes, absurd spacing; a file or data file that is a directory, missing or
 * unreadable; a file whose samples and output arrays do not fit the memory budget of
 * vtkDTIMemoryBudget.h) gives one vtkErrorMacro, an empty output and an error code
 * (GetErrorCode(): vtkErrorCode::FileFormatError, ...); the pipeline request itself succeeds,
 * so that VTK's executive adds no errors of its own.
 */
#pragma once

#include "DTIFibersFiltersModule.h" // for export macro

#include <vtkImageAlgorithm.h>

class DTIFIBERSFILTERS_EXPORT vtkDTINrrdReader : public vtkImageAlgorithm
{
public:
  static vtkDTINrrdReader* New();
  vtkTypeMacro(vtkDTINrrdReader, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;


  ///@{
  /// The .nrrd or .nhdr file to read.
  vtkSetFilePathMacro(FileName);
  vtkGetFilePathMacro(FileName);
  ///@}

  /// 1 when `name` is a NRRD file (it starts with the NRRD magic "NRRD000"), 0 otherwise.
  /// Every NRRD file is offered to this reader, so that a whole study opens in one space.
  virtual int CanReadFile(const char* name);

  enum OutputSpaceType
  {
    RAS = 0,       ///< right-anterior-superior, as .tck files and Slicer's display
    FILE_SPACE = 1 ///< the coordinates of the file's own "space" (LPS, LAS, scanner-xyz, ...)
  };

  ///@{
  /// The space the output points, vectors and tensors are expressed in. Default RAS. Files
  /// without an anatomical space (scanner-xyz, 3D-right-handed, none) are always kept as they
  /// are. Another value is kept as set and refused by the next update with an error (as the
  /// other proxies' enumerations are), not clamped silently.
  vtkSetMacro(OutputSpace, int);
  vtkGetMacro(OutputSpace, int);
  ///@}

  ///@{
  /// Rotate vectors, tensors and DWI gradients by the header's measurement frame (the NRRD
  /// specification). Default on; off takes them as already world-oriented, which is only right
  /// for files whose frame is known to be wrong.
  vtkSetMacro(ApplyMeasurementFrame, vtkTypeBool);
  vtkGetMacro(ApplyMeasurementFrame, vtkTypeBool);
  vtkBooleanMacro(ApplyMeasurementFrame, vtkTypeBool);
  ///@}

  enum NonFiniteSamplesType
  {
    REJECT_FILE = 0,      ///< an error and an empty output
    REPLACE_WITH_ZERO = 1 ///< such voxels become 0 and are marked in "NonFiniteSample"
  };

  ///@{
  /// What a NaN or Inf sample does. Default REJECT_FILE. REPLACE_WITH_ZERO sets every value of
  /// such a voxel (and its Mask) to 0 and adds the point array "NonFiniteSample" (1 there),
  /// with a warning that counts them. Another value: an error at the next update.
  vtkSetMacro(NonFiniteSamples, int);
  vtkGetMacro(NonFiniteSamples, int);
  ///@}

protected:
  vtkDTINrrdReader();
  ~vtkDTINrrdReader() override;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// True when reading the file (Teem's samples and the output arrays, and the
  /// NonFiniteSample flags when `flags`) fits dtivtk::MemoryBudget() (vtkDTIMemoryBudget.h);
  /// otherwise false, after a vtkErrorMacro that says how much was needed and available.
  bool FitsMemory(bool flags);

  char* FileName = nullptr;
  int OutputSpace = RAS;
  vtkTypeBool ApplyMeasurementFrame = 1;
  int NonFiniteSamples = REJECT_FILE;
  bool HeaderUsable = false; ///< set by RequestInformation: the header passed every check
  vtkMTimeType DataFailedAt = 0; ///< this->GetMTime() when RequestData last failed

private:
  vtkDTINrrdReader(const vtkDTINrrdReader&) = delete;
  void operator=(const vtkDTINrrdReader&) = delete;
};
