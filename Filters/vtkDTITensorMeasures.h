/**
 * @class vtkDTITensorMeasures
 * @brief Eigen-analysis and anisotropy measures of a tensor array, as selected point (or cell)
 * arrays.
 *
 * Input: any vtkDataSet with a tensor array of 9 (row-major) or 6 (XX, YY, ZZ, XY, YZ, XZ)
 * components, chosen with SetInputArrayToProcess(0, ...) (default: the active point tensors).
 * Output: the input, shallow-copied, plus each array switched on, on the same attribute (point or
 * cell) as the tensors. An array that is off is neither computed nor allocated.
 *
 * The measures are those of the paper's Table 1 and Eq. (1), defined for every input in
 * Filters/Core/DTIMeasures.h: negative eigenvalues are clamped at 0 for the measures, zero
 * tensors give the isotropic limit, and tensors with NaN or Inf entries give zeros everywhere
 * (flagged by the optional TensorStatus array and counted in a warning), never NaN.
 */
#pragma once

#include "DTIFibersFiltersModule.h" // for export macro

#include <vtkDataSetAlgorithm.h>

class vtkDataArray;
class vtkDataSet;

class DTIFIBERSFILTERS_EXPORT vtkDTITensorMeasures : public vtkDataSetAlgorithm
{
public:
  static vtkDTITensorMeasures* New();
  vtkTypeMacro(vtkDTITensorMeasures, vtkDataSetAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;


  ///@{
  /// "Eigenvalues": l1 >= l2 >= l3 (3 components, signed). Default off.
  vtkSetMacro(ComputeEigenvalues, bool);
  vtkGetMacro(ComputeEigenvalues, bool);
  vtkBooleanMacro(ComputeEigenvalues, bool);
  ///@}

  ///@{
  /// "E1", "E2", "E3": unit eigenvectors, a right-handed frame. Default off.
  vtkSetMacro(ComputeE1, bool);
  vtkGetMacro(ComputeE1, bool);
  vtkBooleanMacro(ComputeE1, bool);
  vtkSetMacro(ComputeE2, bool);
  vtkGetMacro(ComputeE2, bool);
  vtkBooleanMacro(ComputeE2, bool);
  vtkSetMacro(ComputeE3, bool);
  vtkGetMacro(ComputeE3, bool);
  vtkBooleanMacro(ComputeE3, bool);
  ///@}

  ///@{
  /// "FA" (fractional anisotropy). Default on: the measure almost every user wants first.
  vtkSetMacro(ComputeFA, bool);
  vtkGetMacro(ComputeFA, bool);
  vtkBooleanMacro(ComputeFA, bool);
  ///@}

  ///@{
  /// "RA" (relative anisotropy, normalized to [0, 1]). Default off.
  vtkSetMacro(ComputeRA, bool);
  vtkGetMacro(ComputeRA, bool);
  vtkBooleanMacro(ComputeRA, bool);
  ///@}

  ///@{
  /// "Cl", "Cp", "Cs": Westin's linear, planar and spherical measures. Default off.
  vtkSetMacro(ComputeCl, bool);
  vtkGetMacro(ComputeCl, bool);
  vtkBooleanMacro(ComputeCl, bool);
  vtkSetMacro(ComputeCp, bool);
  vtkGetMacro(ComputeCp, bool);
  vtkBooleanMacro(ComputeCp, bool);
  vtkSetMacro(ComputeCs, bool);
  vtkGetMacro(ComputeCs, bool);
  vtkBooleanMacro(ComputeCs, bool);
  ///@}

  ///@{
  /// "NormalizedEigenvalues": l_i / (l1 + l2 + l3), Eq. (1) (3 components). Default off.
  vtkSetMacro(ComputeNormalizedEigenvalues, bool);
  vtkGetMacro(ComputeNormalizedEigenvalues, bool);
  vtkBooleanMacro(ComputeNormalizedEigenvalues, bool);
  ///@}

  ///@{
  /// "MeanDiffusivity": trace / 3, in the tensor's units. Default off.
  vtkSetMacro(ComputeMeanDiffusivity, bool);
  vtkGetMacro(ComputeMeanDiffusivity, bool);
  vtkBooleanMacro(ComputeMeanDiffusivity, bool);
  ///@}

  ///@{
  /// "DirectionColor": |e1| as RGB weighted by FA, unsigned char (paper section 3.1), shown
  /// directly when colouring by it with Map Scalars off. Default off.
  vtkSetMacro(ComputeDirectionColor, bool);
  vtkGetMacro(ComputeDirectionColor, bool);
  vtkBooleanMacro(ComputeDirectionColor, bool);
  ///@}

  ///@{
  /// "TensorStatus": 0 ok, 1 negative eigenvalue (clamped), 2 zero, 3 NaN/Inf. Default off.
  /// An eigenvalue within dti::EigenvalueZeroTolerance of 0 (rounding: a few ulps of the
  /// largest |eigenvalue|) is 0, not negative (Filters/Core/DTIMeasures.h).
  vtkSetMacro(ComputeTensorStatus, bool);
  vtkGetMacro(ComputeTensorStatus, bool);
  vtkBooleanMacro(ComputeTensorStatus, bool);
  ///@}

protected:
  vtkDTITensorMeasures();
  ~vtkDTITensorMeasures() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// The tensors to process: the selected point or cell array; the input's active tensors
  /// (points, else cells) when nothing is selected or the selection is a field array (which
  /// can never hold a tensor field; a warning says so). `association` tells which.
  vtkDataArray* SelectTensors(vtkInformationVector** inputVector, vtkDataSet* input,
    int& association);

private:
  vtkDTITensorMeasures(const vtkDTITensorMeasures&) = delete;
  void operator=(const vtkDTITensorMeasures&) = delete;

  bool ComputeEigenvalues = false;
  bool ComputeE1 = false;
  bool ComputeE2 = false;
  bool ComputeE3 = false;
  bool ComputeFA = true;
  bool ComputeRA = false;
  bool ComputeCl = false;
  bool ComputeCp = false;
  bool ComputeCs = false;
  bool ComputeNormalizedEigenvalues = false;
  bool ComputeMeanDiffusivity = false;
  bool ComputeDirectionColor = false;
  bool ComputeTensorStatus = false;
};
