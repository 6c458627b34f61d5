#include "vtkDTITensorArrays.h"

namespace dtivtk
{
bool CheckTensorArray(vtkDataArray* array, std::string& why)
{
  if (!array)
  {
    why = "no tensor array: expected a point or cell array of 9 (row-major) or 6 (XX, YY, ZZ, "
          "XY, YZ, XZ) components";
    return false;
  }
  const int n = array->GetNumberOfComponents();
  if (n != 9 && n != 6)
  {
    why = std::string("array '") + (array->GetName() ? array->GetName() : "(unnamed)") +
      "' has " + std::to_string(n) +
      " components: expected 9 (row-major tensor) or 6 (symmetric XX, YY, ZZ, XY, YZ, XZ)";
    return false;
  }
  return true;
}
} // namespace dtivtk
