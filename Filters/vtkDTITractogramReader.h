/**
 * @class vtkDTITractogramReader
 * @brief Reads tractograms (.tck with optional .tsf, .trk, .trx) as polylines in RAS mm.
 *
 * The parsing is the VTK-free core's (Filters/Core/DTITractogram.h: DTITck.cxx, DTITrk.cxx,
 * DTITrx.cxx); this class hands its columns to VTK arrays without a copy:
 * - points: world RAS millimetres, float32 (float64 where a .trx holds float64), adopted;
 * - lines: one polyline per streamline (zero-vertex streamlines are empty cells), offsets and
 *   connectivity 32-bit while the vertices fit, else 64-bit;
 * - cell array "FiberId" (the streamline's index in the file); the file's point and cell arrays
 *   (.trk scalars and properties, .trx dpv and dps, a .tsf on request) in their own value types;
 *   .trx groups as unsigned char cell arrays "group_NAME" (1 for members);
 * - field data: the header (numbers as double arrays, one tuple per occurrence of a key, text
 *   as string arrays), "TractogramFormat", and for .trk / .trx the reference grid
 *   ("ReferenceDimensions", "ReferenceVoxelSize", "ReferenceVoxelToRAS" row-major,
 *   "ReferenceVoxelOrder"), which vtkDTITractogramWriter uses to write the same geometry back.
 *
 * Bad input (unreadable, truncated or inconsistent files, counts the file cannot hold, outputs
 * beyond the memory budget of vtkDTIMemoryBudget.h) gives one vtkErrorMacro naming the file and
 * what is wrong, and an empty output; the request itself succeeds. Progress is reported and
 * AbortExecute stops the read (empty output, no error).
 */
#pragma once

#include "DTIFibersFiltersModule.h" // for export macro

#include <vtkPolyDataAlgorithm.h>

#include <string> // for Assemble

namespace dti
{
struct Tractogram;
struct TractArray;
struct TractReadOptions;
}

class DTIFIBERSFILTERS_EXPORT vtkDTITractogramReader : public vtkPolyDataAlgorithm
{
public:
  static vtkDTITractogramReader* New();
  vtkTypeMacro(vtkDTITractogramReader, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The .tck, .trk or .trx file (or .trx directory) to read.
  vtkSetFilePathMacro(FileName);
  vtkGetFilePathMacro(FileName);
  ///@}

  ///@{
  /// A .tsf (MRtrix3 track scalar file) of the same streamlines, read as a float point array
  /// named after the file (its name without the extension). Only for .tck files; empty (the
  /// default): none.
  vtkSetFilePathMacro(ScalarFileName);
  vtkGetFilePathMacro(ScalarFileName);
  ///@}

  /// 1 when `name` is a .tck, .trk or .trx that starts as one, 0 otherwise.
  virtual int CanReadFile(const char* name);

protected:
  vtkDTITractogramReader();
  ~vtkDTITractogramReader() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// The output of a read tractogram (its columns adopted); false with `error` when its
  /// offsets, arrays or groups break the DTITractogram.h contract. Throws std::bad_alloc.
  bool Assemble(dti::Tractogram& t, dti::TractArray& tsf, vtkPolyData* fibers,
    std::string& error);

  /// A file name is set, names a tractogram format (`format`) and its output fits the memory
  /// budget; otherwise false after one vtkErrorMacro.
  bool CheckFile(std::string& format);

  /// The .tsf of ScalarFileName into `tsf` when it is set (and the file a .tck); false after
  /// an error (or an abort).
  bool ReadScalars(const std::string& path, const std::string& format, const dti::Tractogram& t,
    dti::TractArray& tsf, dti::TractReadOptions& options);

  char* FileName = nullptr;
  char* ScalarFileName = nullptr;

private:
  vtkDTITractogramReader(const vtkDTITractogramReader&) = delete;
  void operator=(const vtkDTITractogramReader&) = delete;
};
