#include "vtkDTIIlluminatedLinesRepresentation.h"

#include "vtkDTIIlluminatedLinesMapper.h"
#include "vtkDTILineAttributes.h"

#include <vtkBoundingBox.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataSet.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMath.h>
#include <vtkMergeBlocks.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPVLODActor.h>
#include <vtkPVRenderView.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarsToColors.h>
#include <vtkTransform.h>

#include <cmath>
#include <vector>

vtkStandardNewMacro(vtkDTIIlluminatedLinesRepresentation);

vtkDTIIlluminatedLinesRepresentation::vtkDTIIlluminatedLinesRepresentation()
{
  this->MergeBlocks = vtkSmartPointer<vtkMergeBlocks>::New();
  this->MergeBlocks->SetMergePoints(false); // fibers keep their own points anyway
  this->LineAttributes = vtkSmartPointer<vtkDTILineAttributes>::New();
  this->Mapper = vtkSmartPointer<vtkDTIIlluminatedLinesMapper>::New();
  this->Mapper->SetInputConnection(this->LineAttributes->GetOutputPort());
  // Selection reports the input's ids, not those of the mapper's private copy.
  this->Mapper->SetPointIdArrayName("vtkOriginalPointIds");
  this->Mapper->SetCellIdArrayName("vtkOriginalCellIds");
  this->Property = vtkSmartPointer<vtkProperty>::New();
  this->Actor = vtkSmartPointer<vtkPVLODActor>::New();
  this->Actor->SetProperty(this->Property);
  this->Actor->SetMapper(this->Mapper);
  this->Actor->SetEnableLOD(0);
  this->Actor->SetVisibility(0); // until data is delivered
  vtkMath::UninitializeBounds(this->DataBounds);
  this->Cache = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  this->UpdateLineAttributeSwitches();
}

vtkDTIIlluminatedLinesRepresentation::~vtkDTIIlluminatedLinesRepresentation() = default;

int vtkDTIIlluminatedLinesRepresentation::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

int vtkDTIIlluminatedLinesRepresentation::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // The piece handed to the view for delivery is always a flat vtkMultiBlockDataSet of the
  // input's leaves, on every process, with or without input. In a client/server session the
  // client has no input, yet it must run the same delivery steps as the server with the same
  // data type: vtkPVDataDeliveryManager skips a representation whose local piece is null, and
  // the mover's output type comes from the local piece. A null piece, or a polydata on one
  // side and an unstructured grid on the other, desynchronises the socket ("Wrong tag").
  vtkMath::UninitializeBounds(this->DataBounds);
  vtkNew<vtkMultiBlockDataSet> cache;
  vtkBoundingBox bounds;
  auto addLeaf = [&](vtkDataSet* leaf) {
    if (!leaf)
    {
      return;
    }
    vtkSmartPointer<vtkDataSet> copy = vtk::TakeSmartPointer(leaf->NewInstance());
    copy->ShallowCopy(leaf);
    cache->SetBlock(cache->GetNumberOfBlocks(), copy);
    if (copy->GetNumberOfPoints() > 0)
    {
      bounds.AddBounds(copy->GetBounds());
    }
  };
  if (inputVector[0]->GetNumberOfInformationObjects() == 1)
  {
    vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
    if (auto* composite = vtkCompositeDataSet::SafeDownCast(input))
    {
      vtkSmartPointer<vtkCompositeDataIterator> leaves =
        vtk::TakeSmartPointer(composite->NewIterator());
      for (leaves->InitTraversal(); !leaves->IsDoneWithTraversal(); leaves->GoToNextItem())
      {
        addLeaf(vtkDataSet::SafeDownCast(leaves->GetCurrentDataObject()));
      }
    }
    else
    {
      addLeaf(vtkDataSet::SafeDownCast(input));
    }
  }
  if (bounds.IsValid())
  {
    bounds.GetBounds(this->DataBounds);
  }
  this->Cache = cache;
  return this->Superclass::RequestData(request, inputVector, outputVector);
}

vtkDataSet* vtkDTIIlluminatedLinesRepresentation::LinesToDraw(vtkDataObject* delivered)
{
  // Delivered: the flat multiblock built in RequestData (after collection from the data
  // server's ranks it may hold several leaves). One leaf is drawn as it is; several are merged
  // (vtkOriginalPointIds/CellIds then count in the merged set, as for any composite input).
  auto* blocks = vtkCompositeDataSet::SafeDownCast(delivered);
  if (!blocks)
  {
    return vtkDataSet::SafeDownCast(delivered);
  }
  std::vector<vtkDataSet*> leaves;
  vtkSmartPointer<vtkCompositeDataIterator> it = vtk::TakeSmartPointer(blocks->NewIterator());
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    auto* leaf = vtkDataSet::SafeDownCast(it->GetCurrentDataObject());
    if (leaf && leaf->GetNumberOfCells() > 0)
    {
      leaves.push_back(leaf);
    }
  }
  if (leaves.empty())
  {
    return nullptr;
  }
  if (leaves.size() == 1)
  {
    return leaves[0];
  }
  this->MergeBlocks->SetInputDataObject(delivered);
  this->MergeBlocks->Update();
  return vtkDataSet::SafeDownCast(this->MergeBlocks->GetOutputDataObject(0));
}

int vtkDTIIlluminatedLinesRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request_type, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request_type, inInfo, outInfo))
  {
    return 0;
  }
  if (request_type == vtkPVView::REQUEST_UPDATE())
  {
    vtkPVRenderView::SetPiece(inInfo, this, this->Cache);
    vtkPVRenderView::SetGeometryBounds(inInfo, this, this->DataBounds);
    if (this->Property->GetOpacity() < 1.0)
    {
      outInfo->Set(vtkPVRenderView::NEED_ORDERED_COMPOSITING(), 1);
    }
    vtkPVRenderView::SetOrderedCompositingConfiguration(
      inInfo, this, vtkPVRenderView::USE_BOUNDS_FOR_REDISTRIBUTION);
  }
  else if (request_type == vtkPVView::REQUEST_RENDER())
  {
    vtkDataObject* delivered = vtkPVView::GetDeliveredPiece(inInfo, this);
    // Resolve (and merge) only when a new piece arrived, not at every frame.
    if (delivered != this->LastDelivered ||
      (delivered && delivered->GetMTime() != this->LastDeliveredMTime))
    {
      this->LastDelivered = delivered;
      this->LastDeliveredMTime = delivered ? delivered->GetMTime() : 0;
      vtkDataSet* lines = this->LinesToDraw(delivered);
      if (lines != this->LineAttributes->GetInputDataObject(0, 0))
      {
        this->LineAttributes->SetInputDataObject(lines);
      }
      else if (lines)
      {
        this->LineAttributes->Modified();
      }
    }
    this->Actor->SetVisibility(
      this->GetVisibility() && this->LineAttributes->GetInputDataObject(0, 0) != nullptr);
    // Several processes rendering together share their lines' shadows.
    auto* view = vtkPVRenderView::SafeDownCast(inInfo->Get(vtkPVView::VIEW()));
    this->Mapper->SetDistributedShadows(view && view->GetUseDistributedRenderingForRender());
  }
  return 1;
}

bool vtkDTIIlluminatedLinesRepresentation::AddToView(vtkView* view)
{
  auto* renderView = vtkPVRenderView::SafeDownCast(view);
  if (!renderView)
  {
    return false;
  }
  renderView->GetRenderer()->AddActor(this->Actor);
  renderView->RegisterPropForHardwareSelection(this, this->Actor);
  // The view's shadow maps include these lines (and these lines look them up).
  this->Mapper->JoinView(renderView->GetRenderer(), this->Actor);
  return this->Superclass::AddToView(view);
}

bool vtkDTIIlluminatedLinesRepresentation::RemoveFromView(vtkView* view)
{
  auto* renderView = vtkPVRenderView::SafeDownCast(view);
  if (!renderView)
  {
    return false;
  }
  renderView->GetRenderer()->RemoveActor(this->Actor);
  renderView->UnRegisterPropForHardwareSelection(this, this->Actor);
  this->Mapper->LeaveView(renderView->GetRenderer());
  return this->Superclass::RemoveFromView(view);
}

void vtkDTIIlluminatedLinesRepresentation::SetVisibility(bool visible)
{
  this->Superclass::SetVisibility(visible);
  this->Actor->SetVisibility(visible ? 1 : 0);
  this->Mapper->SetCasterShown(visible);
}

void vtkDTIIlluminatedLinesRepresentation::UpdateLineAttributeSwitches()
{
  const bool tangents = this->Mapper->GetLineLighting() || this->Mapper->GetTangentColoring() ||
    this->Mapper->GetEnableShadows();
  this->LineAttributes->SetComputeTangents(tangents);
  this->LineAttributes->SetComputeFiberIds(this->Mapper->GetEnableShadows());
}

//------------------------------------------------------------------------------
// Colouring.
void vtkDTIIlluminatedLinesRepresentation::SetInputArrayToProcess(
  int idx, int port, int connection, int fieldAssociation, const char* name)
{
  this->Superclass::SetInputArrayToProcess(idx, port, connection, fieldAssociation, name);
  if (idx != 0)
  {
    return;
  }
  if (name && name[0])
  {
    this->Mapper->SetScalarVisibility(1);
    this->Mapper->SelectColorArray(name);
    this->Mapper->SetUseLookupTableScalarRange(1);
  }
  else
  {
    this->Mapper->SetScalarVisibility(0);
    this->Mapper->SelectColorArray(static_cast<const char*>(nullptr));
  }
  this->Mapper->SetScalarMode(fieldAssociation == vtkDataObject::FIELD_ASSOCIATION_CELLS
      ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA
      : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
}

void vtkDTIIlluminatedLinesRepresentation::SetLookupTable(vtkScalarsToColors* table)
{
  this->Mapper->SetLookupTable(table);
}

void vtkDTIIlluminatedLinesRepresentation::SetMapScalars(int mapScalars)
{
  this->Mapper->SetColorMode(
    mapScalars ? VTK_COLOR_MODE_MAP_SCALARS : VTK_COLOR_MODE_DIRECT_SCALARS);
}

void vtkDTIIlluminatedLinesRepresentation::SetInterpolateScalarsBeforeMapping(int interpolate)
{
  this->Mapper->SetInterpolateScalarsBeforeMapping(interpolate);
}

//------------------------------------------------------------------------------
// Property and actor. Python and state files can set any double: vtkProperty's clamps let a
// NaN through to the shaders (undefined colours, or no lines), so non-finite values are
// refused here with a warning.
bool vtkDTIIlluminatedLinesRepresentation::Finite(
  const char* property, std::initializer_list<double> values)
{
  for (const double value : values)
  {
    if (!std::isfinite(value))
    {
      vtkWarningMacro(<< property << " = " << value
                      << " is not a finite number: ignored, the previous value is kept.");
      return false;
    }
  }
  return true;
}

void vtkDTIIlluminatedLinesRepresentation::SetAmbientColor(double r, double g, double b)
{
  if (!this->Finite("AmbientColor", { r, g, b }))
  {
    return;
  }
  this->Property->SetAmbientColor(r, g, b);
}
void vtkDTIIlluminatedLinesRepresentation::SetDiffuseColor(double r, double g, double b)
{
  if (!this->Finite("DiffuseColor", { r, g, b }))
  {
    return;
  }
  this->Property->SetDiffuseColor(r, g, b);
}
void vtkDTIIlluminatedLinesRepresentation::SetSpecularColor(double r, double g, double b)
{
  if (!this->Finite("SpecularColor", { r, g, b }))
  {
    return;
  }
  this->Property->SetSpecularColor(r, g, b);
}
void vtkDTIIlluminatedLinesRepresentation::SetAmbient(double value)
{
  if (!this->Finite("Ambient", { value }))
  {
    return;
  }
  this->Property->SetAmbient(value);
}
void vtkDTIIlluminatedLinesRepresentation::SetDiffuse(double value)
{
  if (!this->Finite("Diffuse", { value }))
  {
    return;
  }
  this->Property->SetDiffuse(value);
}
void vtkDTIIlluminatedLinesRepresentation::SetSpecular(double value)
{
  if (!this->Finite("Specular", { value }))
  {
    return;
  }
  this->Property->SetSpecular(value);
}
void vtkDTIIlluminatedLinesRepresentation::SetSpecularPower(double value)
{
  if (!this->Finite("SpecularPower", { value }))
  {
    return;
  }
  this->Property->SetSpecularPower(value);
}
void vtkDTIIlluminatedLinesRepresentation::SetLineWidth(double width)
{
  if (!this->Finite("LineWidth", { width }))
  {
    return;
  }
  this->Property->SetLineWidth(static_cast<float>(width));
}
void vtkDTIIlluminatedLinesRepresentation::SetOpacity(double opacity)
{
  if (!this->Finite("Opacity", { opacity }))
  {
    return;
  }
  this->Property->SetOpacity(opacity);
}
void vtkDTIIlluminatedLinesRepresentation::SetPosition(double x, double y, double z)
{
  if (!this->Finite("Position", { x, y, z }))
  {
    return;
  }
  this->Actor->SetPosition(x, y, z);
}
void vtkDTIIlluminatedLinesRepresentation::SetScale(double x, double y, double z)
{
  if (!this->Finite("Scale", { x, y, z }))
  {
    return;
  }
  this->Actor->SetScale(x, y, z);
}
void vtkDTIIlluminatedLinesRepresentation::SetOrientation(double x, double y, double z)
{
  if (!this->Finite("Orientation", { x, y, z }))
  {
    return;
  }
  this->Actor->SetOrientation(x, y, z);
}
void vtkDTIIlluminatedLinesRepresentation::SetOrigin(double x, double y, double z)
{
  if (!this->Finite("Origin", { x, y, z }))
  {
    return;
  }
  this->Actor->SetOrigin(x, y, z);
}
void vtkDTIIlluminatedLinesRepresentation::SetUserTransform(const double matrix[16])
{
  for (int i = 0; i < 16; ++i)
  {
    if (!this->Finite("UserTransform", { matrix[i] }))
    {
      return;
    }
  }
  vtkNew<vtkTransform> transform;
  transform->SetMatrix(matrix);
  this->Actor->SetUserTransform(transform);
}
void vtkDTIIlluminatedLinesRepresentation::SetPickable(int pickable)
{
  this->Actor->SetPickable(pickable);
}

//------------------------------------------------------------------------------
// Mapper. Features change which arrays the line attributes carry.
void vtkDTIIlluminatedLinesRepresentation::SetLineLighting(bool on)
{
  this->Mapper->SetLineLighting(on);
  this->UpdateLineAttributeSwitches();
}
void vtkDTIIlluminatedLinesRepresentation::SetTangentColoring(bool on)
{
  this->Mapper->SetTangentColoring(on);
  this->UpdateLineAttributeSwitches();
}
void vtkDTIIlluminatedLinesRepresentation::SetEnableShadows(bool on)
{
  this->Mapper->SetEnableShadows(on);
  this->UpdateLineAttributeSwitches();
}
void vtkDTIIlluminatedLinesRepresentation::SetShadowMapSize(int size)
{
  // The property's range (IlluminatedShadowedLines.xml) holds only the GUI's slider: Python
  // and state files can set anything. Below the range (0 and negative sizes included) the map
  // is clamped to its smallest size, once per value set, with a warning.
  if (size < MinimumShadowMapSize)
  {
    vtkWarningMacro(<< "ShadowMapSize " << size << " is below the smallest shadow map, "
                    << MinimumShadowMapSize << " texels per side (expected "
                    << MinimumShadowMapSize << " to 16384): using " << MinimumShadowMapSize
                    << ".");
    size = MinimumShadowMapSize;
  }
  this->Mapper->SetShadowMapSize(size);
}
void vtkDTIIlluminatedLinesRepresentation::SetShadowLineWidthFactor(double factor)
{
  if (!this->Finite("ShadowLineWidthFactor", { factor }))
  {
    return;
  }
  this->Mapper->SetShadowLineWidthFactor(factor);
}
void vtkDTIIlluminatedLinesRepresentation::SetShadowStrength(double strength)
{
  if (!this->Finite("ShadowStrength", { strength }))
  {
    return;
  }
  this->Mapper->SetShadowStrength(strength);
}
void vtkDTIIlluminatedLinesRepresentation::SetLightMode(int mode)
{
  if (mode != 0 && mode != 1)
  {
    vtkWarningMacro(<< "LightMode " << mode
                    << " is unknown: expected 0 (Follow Camera) or 1 (Fixed in World); using 0.");
    mode = 0;
  }
  this->Mapper->SetLightMode(mode);
}
void vtkDTIIlluminatedLinesRepresentation::SetLightAzimuth(double degrees)
{
  if (!this->Finite("LightAzimuth", { degrees }))
  {
    return;
  }
  this->Mapper->SetLightAzimuth(degrees);
}
void vtkDTIIlluminatedLinesRepresentation::SetLightElevation(double degrees)
{
  if (!this->Finite("LightElevation", { degrees }))
  {
    return;
  }
  this->Mapper->SetLightElevation(degrees);
}
void vtkDTIIlluminatedLinesRepresentation::SetLightDirection(double x, double y, double z)
{
  this->Mapper->SetLightDirection(x, y, z);
}
int vtkDTIIlluminatedLinesRepresentation::GetShadowMapRenderCount()
{
  return this->Mapper->GetShadowMapRenderCount();
}

void vtkDTIIlluminatedLinesRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  this->Mapper->PrintSelf(os, indent.GetNextIndent());
}

vtkDTIIlluminatedLinesMapper* vtkDTIIlluminatedLinesRepresentation::GetMapper()
{
  return this->Mapper;
}
