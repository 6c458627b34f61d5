/**
 * @class vtkDTIFiberSelection
 * @brief Selects the fibers (lines) of a polydata that pass through regions of interest.
 *
 * Input 0: vtkPolyData whose lines (polylines or two-point lines) are fibers, with any point
 * and cell arrays. Input 1 (optional, "Labels"): a vtkImageData whose point scalars are labels
 * (an atlas on the tensor grid, say); origin, spacing and direction matrix are honoured, every
 * point belongs to its nearest voxel.
 *
 * A fiber is kept when it meets the include region and every label of IncludeLabels, meets
 * neither the exclude region nor any label of ExcludeLabels, and has an end point (its first or
 * last) in the end region; a region that is not set (null) asks nothing. "Meets" is decided on
 * segments, exactly (Filters/Core/DTIRegion.h): a step that jumps over a thin box, a plane or a
 * voxel still meets it. A plane as include or exclude region is the plane itself; as end region
 * it is the half-space its normal points to. Regions are ParaView's implicit functions with
 * their transforms: vtkBox (vtkPVBox), vtkSphere, vtkPlane (vtkPVPlane, with its offset),
 * vtkCylinder (vtkPVCylinder, infinite); any other function is an error. InvertSelection keeps
 * the fibers that would be dropped instead.
 *
 * Output: the kept fibers in their input order, each with its own points, every point and
 * cell array carried over unchanged (same names, types and values, extracted by id), the
 * input's field data plus "SelectedCount" (fibers in the output) and "RejectedCount" (line
 * cells of the input that are not). Cells that are not lines (vertices, polygons, strips) are
 * not fibers: they are left out with a warning. When every fiber is kept and the input has
 * only lines, the output is the input itself (shallow copy). An empty input gives an empty
 * output without a message.
 *
 * Parallel over fibers (vtkSMPTools) in blocks with progress and abort between them; each
 * fiber's verdict is a pure function of its points and the regions, so the output is the same
 * for any number of threads.
 */
#pragma once

#include "DTIFibersFiltersModule.h" // for export macro

#include <vtkPolyDataAlgorithm.h>

#include <vector> // for the label lists

class vtkImplicitFunction;
class vtkPolyData;
namespace dti
{
struct RegionSet;
}

class DTIFIBERSFILTERS_EXPORT vtkDTIFiberSelection : public vtkPolyDataAlgorithm
{
public:
  static vtkDTIFiberSelection* New();
  vtkTypeMacro(vtkDTIFiberSelection, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The fiber must pass through this region (null: no include region). Default null.
  virtual void SetIncludeRegion(vtkImplicitFunction*);
  vtkGetObjectMacro(IncludeRegion, vtkImplicitFunction);
  ///@}

  ///@{
  /// The fiber must not pass through this region (null: none). Default null.
  virtual void SetExcludeRegion(vtkImplicitFunction*);
  vtkGetObjectMacro(ExcludeRegion, vtkImplicitFunction);
  ///@}

  ///@{
  /// The fiber's first or last point must be in this region (null: none). Default null.
  virtual void SetEndRegion(vtkImplicitFunction*);
  vtkGetObjectMacro(EndRegion, vtkImplicitFunction);
  ///@}

  /// The label image (input port 1); optional.
  void SetLabelsConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }

  ///@{
  /// Labels the fiber must pass through, each of them (a fiber that joins labels 3 and 7 is
  /// selected by IncludeLabels = 3 7). At most 64, 63 with an IncludeRegion. Default none.
  void SetNumberOfIncludeLabels(int count);
  void SetIncludeLabel(int index, double label);
  int GetNumberOfIncludeLabels() const { return static_cast<int>(this->IncludeLabels.size()); }
  double GetIncludeLabel(int index) const;
  ///@}

  ///@{
  /// Labels the fiber must not pass through, any of them. Default none.
  void SetNumberOfExcludeLabels(int count);
  void SetExcludeLabel(int index, double label);
  int GetNumberOfExcludeLabels() const { return static_cast<int>(this->ExcludeLabels.size()); }
  double GetExcludeLabel(int index) const;
  ///@}

  ///@{
  /// Keep the fibers that the regions reject, and drop the others. Default off.
  vtkSetMacro(InvertSelection, bool);
  vtkGetMacro(InvertSelection, bool);
  vtkBooleanMacro(InvertSelection, bool);
  ///@}

  /// Includes the regions' modification times: moving a widget re-executes the filter.
  vtkMTimeType GetMTime() override;

protected:
  vtkDTIFiberSelection();
  ~vtkDTIFiberSelection() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  // keep[fiber] = whether the line is in the output (InvertSelection applied); false when
  // aborted or on invalid point ids (reported).
  bool Decide(vtkPolyData* input, const dti::RegionSet& regions, std::vector<unsigned char>& keep);
  // The kept lines with their points and every point and cell array, in input order.
  void Extract(vtkPolyData* input, const std::vector<unsigned char>& keep, vtkPolyData* output);

  vtkDTIFiberSelection(const vtkDTIFiberSelection&) = delete;
  void operator=(const vtkDTIFiberSelection&) = delete;

  vtkImplicitFunction* IncludeRegion = nullptr;
  vtkImplicitFunction* ExcludeRegion = nullptr;
  vtkImplicitFunction* EndRegion = nullptr;
  std::vector<double> IncludeLabels;
  std::vector<double> ExcludeLabels;
  bool InvertSelection = false;
};
