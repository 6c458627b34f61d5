/**
 * @class vtkDTITractogramWriter
 * @brief Writes polylines as a tractogram: .tck (+ .tsf), .trk or .trx, by the file's
 * extension.
 *
 * Every line cell of the input polydata is a streamline, its points in order (points are RAS
 * mm, as vtkDTITractogramReader and the plugin's tracker give them); other cells are skipped
 * with one warning; polydata without lines writes a file with no streamlines.
 * - .tck: float32 points (float64 rounded to nearest); with WritePointArraysAsTsf, each
 *   one-component point array also as STEM_NAME.tsf beside it. The header keeps the keys of a
 *   .tck read by vtkDTITractogramReader (field data), but count, datatype and file.
 * - .trk: point arrays as scalars and cell arrays as properties, in float32 (at most ten of
 *   each, names of at most 20 bytes); the reference grid is, in this order: the Reference*
 *   properties when ReferenceDimensions is set (all > 0); the input's Reference* field data
 *   (a .trk or .trx read by vtkDTITractogramReader); the fibers' bounds at 1 mm in RAS
 *   (corner at the floor of the lowest point). Points go through the inverse of the reader's
 *   voxmm -> RAS affine (nibabel's), in double, rounded once to float32.
 * - .trx: dti::WriteTrx (uncompressed zip, float32 or float64 positions, uint32 offsets, or
 *   uint64 with Offsets64), point and cell arrays as dpv / dps in their own types,
 *   "group_NAME" unsigned char cell arrays (from a .trx read) as groups.
 * The arrays "FiberId" (made again by the reader) and group_ arrays (outside .trx) are not
 * written. Errors (unwritable file, an array .trk cannot hold, no memory) are one
 * vtkErrorMacro and the error code; the file is then incomplete or absent.
 */
#pragma once

#include "DTIFibersFiltersModule.h" // for export macro

#include <vtkWriter.h>

#include <string> // for std::string

class vtkPolyData;
namespace dti
{
struct Tractogram;
}

class DTIFIBERSFILTERS_EXPORT vtkDTITractogramWriter : public vtkWriter
{
public:
  static vtkDTITractogramWriter* New();
  vtkTypeMacro(vtkDTITractogramWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The file to write: its extension (.tck, .trk, .trx) chooses the format.
  vtkSetFilePathMacro(FileName);
  vtkGetFilePathMacro(FileName);
  ///@}

  ///@{
  /// .tck: also write each one-component point array as STEM_NAME.tsf. Default off.
  vtkSetMacro(WritePointArraysAsTsf, vtkTypeBool);
  vtkGetMacro(WritePointArraysAsTsf, vtkTypeBool);
  vtkBooleanMacro(WritePointArraysAsTsf, vtkTypeBool);
  ///@}

  ///@{
  /// .trx: uint64 offsets instead of uint32. Default off (uint32 when they fit).
  vtkSetMacro(Offsets64, vtkTypeBool);
  vtkGetMacro(Offsets64, vtkTypeBool);
  vtkBooleanMacro(Offsets64, vtkTypeBool);
  ///@}

  ///@{
  /// The reference grid of a .trk / .trx (see the class comment): used when all three
  /// dimensions are > 0. Default 0 0 0 (unset).
  vtkSetVector3Macro(ReferenceDimensions, int);
  vtkGetVector3Macro(ReferenceDimensions, int);
  vtkSetVector3Macro(ReferenceVoxelSize, double);
  vtkGetVector3Macro(ReferenceVoxelSize, double);
  /// Voxel (centre) indices to RAS mm, 4x4 row-major. Default identity.
  virtual void SetReferenceVoxelToRAS(const double matrix[16]);
  double* GetReferenceVoxelToRAS() VTK_SIZEHINT(16) { return this->ReferenceVoxelToRAS; }
  /// The .trk voxel order, three letters of R/L, A/P, S/I. Default "RAS".
  vtkSetStringMacro(ReferenceVoxelOrder);
  vtkGetStringMacro(ReferenceVoxelOrder);
  ///@}

  vtkPolyData* GetInput();

protected:
  vtkDTITractogramWriter();
  ~vtkDTITractogramWriter() override;

  void WriteData() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;

  /// The header (.tck) or reference grid and names (.trk, .trx) of `t`; false with `error`.
  bool Prepare(vtkPolyData* input, const std::string& format, dti::Tractogram& t,
    std::string& error);
  /// Writes `t` (and the .tsf files); false with `error`.
  bool WriteAs(const std::string& format, const std::string& path, dti::Tractogram& t,
    std::string& error);

  char* FileName = nullptr;
  vtkTypeBool WritePointArraysAsTsf = 0;
  vtkTypeBool Offsets64 = 0;
  int ReferenceDimensions[3] = { 0, 0, 0 };
  double ReferenceVoxelSize[3] = { 1, 1, 1 };
  double ReferenceVoxelToRAS[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  char* ReferenceVoxelOrder = nullptr;

private:
  vtkDTITractogramWriter(const vtkDTITractogramWriter&) = delete;
  void operator=(const vtkDTITractogramWriter&) = delete;
};
