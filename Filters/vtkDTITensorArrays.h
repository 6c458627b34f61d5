// vtkDTITensorArrays.h: moving tensors between VTK arrays and the VTK-free core, and the names
// of the arrays the plugin's filters write (so that every filter spells them the same way).
#pragma once

#include "DTITensor.h"

#include <vtkDataArray.h>
#include <vtkType.h>

#include <string>

namespace dtivtk
{
// Output array names, shared by all filters of the plugin.
constexpr const char* kTensors = "Tensors";
constexpr const char* kEigenvalues = "Eigenvalues";
constexpr const char* kE1 = "E1";
constexpr const char* kE2 = "E2";
constexpr const char* kE3 = "E3";
constexpr const char* kFA = "FA";
constexpr const char* kRA = "RA";
constexpr const char* kCl = "Cl";
constexpr const char* kCp = "Cp";
constexpr const char* kCs = "Cs";
constexpr const char* kNormalizedEigenvalues = "NormalizedEigenvalues";
constexpr const char* kMeanDiffusivity = "MeanDiffusivity";
constexpr const char* kDirectionColor = "DirectionColor";
constexpr const char* kTensorStatus = "TensorStatus";
// Fibers (vtkDTIFiberTracking): point and cell arrays.
constexpr const char* kArcLength = "ArcLength";
constexpr const char* kFiberId = "FiberId";
constexpr const char* kSeedId = "SeedId";
constexpr const char* kLength = "Length";
constexpr const char* kTerminationReason = "TerminationReason";

/// Values of the TensorStatus array.
enum TensorStatusValue : unsigned char
{
  StatusOk = 0,          ///< finite, positive semi-definite
  StatusNonPositive = 1, ///< finite, some eigenvalue < 0 (clamped at 0 for the measures)
  StatusZero = 2,        ///< all entries zero
  StatusNonFinite = 3    ///< NaN or Inf in some entry: every derived value is 0
};

/// Checks that `array` can hold tensors (9 components, row-major, or 6 in VTK's symmetric order
/// XX YY ZZ XY YZ XZ). On failure returns false and says what was wrong in `why`.
bool CheckTensorArray(vtkDataArray* array, std::string& why);

/// The component order of a checked tensor array.
inline dti::ComponentOrder TensorOrder(vtkDataArray* array)
{
  return array->GetNumberOfComponents() == 9 ? dti::ComponentOrder::Vtk9
                                             : dti::ComponentOrder::Vtk6;
}

/// Reads tuple `i` of a checked tensor array (thread-safe: GetTuple into a local buffer).
inline dti::Tensor ReadTensor(vtkDataArray* array, vtkIdType i, dti::ComponentOrder order)
{
  double values[9];
  array->GetTuple(i, values);
  return dti::ReadTensor(values, order);
}
} // namespace dtivtk
