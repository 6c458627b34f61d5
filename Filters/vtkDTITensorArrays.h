// vtkDTITensorArrays.h: moving tensors between VTK arrays and the VTK-free core, and the names
// of the arrays the plugin's filters write (so that every filter spells them the same way).
#pragma once

#include "DTITensor.h"

#include <vtkDataArray.h>
#include <vtkType.h>

class vtkDataSet;
class vtkInformation;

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

/// What a filter's tensor array selection (its input array 0, the "Tensors" property) resolves
/// to: the one rule of DTI Tensor Measures, DTI Fiber Tracking and DTI Spiral Curl.
struct TensorChoice
{
  vtkDataArray* array = nullptr; ///< null: nothing found (CheckTensorArray says so)
  int association = 0;           ///< vtkDataObject::FIELD_ASSOCIATION_POINTS or _CELLS
  std::string requested;         ///< the name asked for ("" for the active tensors)
  std::string warning;           ///< non-empty: the caller shows it (vtkWarningMacro)
};

/// How a missing named array is treated.
enum class MissingTensors
{
  Fail,              ///< no array (the caller's error names the missing one)
  UseActivePointTensors ///< the input's active point tensors, with a warning: ParaView's panel
                        ///< may default the name to another input's (the seed source's) array
};

/// Resolves `selected` / `association` (what GetInputArrayToProcess(0, ...) returned) with the
/// selection information `selection` (GetInputArrayInformation(0)) on `input`:
/// - the selected array, when the input has it;
/// - no name, the panel's "(active tensors)" entry, or a field-array selection (never a tensor
///   field: an older state, or a default picked from another source; with a warning): the
///   input's active point tensors, else (when `cellsToo`) its active cell tensors;
/// - a name the input lacks: as `missing` says.
TensorChoice ChooseTensors(vtkDataArray* selected, int association, vtkInformation* selection,
  vtkDataSet* input, bool cellsToo, MissingTensors missing);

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
