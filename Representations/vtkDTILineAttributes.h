/**
 * @class vtkDTILineAttributes
 * @brief The per-vertex attributes the illuminated-lines mapper needs, on a copy of the lines.
 *
 * Input: any vtkDataSet. Its VTK_LINE and VTK_POLY_LINE cells are the fibers; other cells (and
 * fibers with a non-finite point) are left out, with one warning that counts them.
 * Output: a vtkPolyData with one polyline per fiber, in input order, whose points are NOT shared
 * between fibers (a point shared by two fibers has no single tangent and no single fiber id),
 * with the input's point and cell arrays copied along, plus only the arrays switched on:
 *
 * - "dtiTangent" (ComputeTangents): unit tangent per vertex, central differences over the
 *   neighbouring distinct points (one-sided at the ends); (0, 0, 0) on a fiber of zero length.
 *   Used by line lighting (Eqs. 3-4) and tangent colouring (Fig. 2).
 * - "dtiFiberIds" (ComputeFiberIds): 3 floats per vertex, (fiber id & 0xffff, fiber id >> 16,
 *   index of the vertex in its fiber). Floats carry integers exactly up to 2^24, so the split
 *   keeps fiber ids exact up to 2^32 and the shaders rebuild unsigned integers from them. The
 *   segment from vertex i-1 to i has segment id i (the index of its provoking vertex in GL).
 *   Field data "dtiSegmentLength" (1 value): the 10th percentile of the segment lengths, which
 *   the shadow test uses to tell a fiber's neighbouring segments (self) from other parts of it.
 * - "vtkOriginalPointIds", "vtkOriginalCellIds" (always): the input ids, so that picking and
 *   selection report the input's points and cells.
 */
#pragma once

#include "DTIFibersRepresentationsModule.h" // for export macro

#include <vtkPolyDataAlgorithm.h>

class DTIFIBERSREPRESENTATIONS_EXPORT vtkDTILineAttributes : public vtkPolyDataAlgorithm
{
public:
  static vtkDTILineAttributes* New();
  vtkTypeMacro(vtkDTILineAttributes, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// "dtiTangent" per vertex. Default off.
  vtkSetMacro(ComputeTangents, bool);
  vtkGetMacro(ComputeTangents, bool);
  ///@}

  ///@{
  /// "dtiFiberIds" per vertex and the "dtiSegmentLength" field. Default off.
  vtkSetMacro(ComputeFiberIds, bool);
  vtkGetMacro(ComputeFiberIds, bool);
  ///@}

  static const char* TangentArrayName() { return "dtiTangent"; }
  static const char* FiberIdArrayName() { return "dtiFiberIds"; }
  static const char* SegmentLengthArrayName() { return "dtiSegmentLength"; }

protected:
  vtkDTILineAttributes() = default;
  ~vtkDTILineAttributes() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  bool ComputeTangents = false;
  bool ComputeFiberIds = false;

private:
  vtkDTILineAttributes(const vtkDTILineAttributes&) = delete;
  void operator=(const vtkDTILineAttributes&) = delete;
};
