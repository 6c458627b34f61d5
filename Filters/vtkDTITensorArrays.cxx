#include "vtkDTITensorArrays.h"

#include <vtkCellData.h>
#include <vtkDataObject.h>
#include <vtkDataSet.h>
#include <vtkInformation.h>
#include <vtkPointData.h>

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

TensorChoice ChooseTensors(vtkDataArray* selected, int association, vtkInformation* selection,
  vtkDataSet* input, bool cellsToo, MissingTensors missing)
{
  TensorChoice c;
  c.array = selected;
  c.association = association;
  const char* name = selection ? selection->Get(vtkDataObject::FIELD_NAME()) : nullptr;
  c.requested = name && std::string(name) != "(active tensors)" ? name : "";
  const bool fieldSelection = selection && selection->Has(vtkDataObject::FIELD_ASSOCIATION()) &&
    selection->Get(vtkDataObject::FIELD_ASSOCIATION()) == vtkDataObject::FIELD_ASSOCIATION_NONE;
  if (fieldSelection)
  {
    c.warning = "'" + c.requested + "' is a field array, expected a point or cell array of 6 or "
      "9 components: using the input's active tensors instead.";
    c.array = nullptr;
  }
  if (c.array)
    return c;
  if (c.requested.empty() || fieldSelection)
  {
    c.association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
    c.array = input->GetPointData()->GetTensors();
    if (!c.array && cellsToo && input->GetCellData()->GetTensors())
    {
      c.association = vtkDataObject::FIELD_ASSOCIATION_CELLS;
      c.array = input->GetCellData()->GetTensors();
    }
    return c;
  }
  if (missing == MissingTensors::UseActivePointTensors && input->GetPointData()->GetTensors())
  {
    c.association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
    c.array = input->GetPointData()->GetTensors();
    c.warning = "The input has no point array '" + c.requested + "' (Tensors): using its active "
      "tensors '" + std::string(c.array->GetName() ? c.array->GetName() : "") + "' instead.";
  }
  return c;
}
} // namespace dtivtk
