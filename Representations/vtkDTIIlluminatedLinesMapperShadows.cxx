// vtkDTIIlluminatedLinesMapper's shadow map half (paper section 4.2): the size, the light's
// view of the lines and the width of the lines in the map, each frame; the map is re-rendered
// only when one of them, or the buffers, changed.
#include "vtkDTIIlluminatedLinesMapper.h"

#include "vtkDTILineAttributes.h"
#include "vtkDTILineShadowMap.h"

#include "vtkDTILineShadowCasters.h"

#include <vtkActor.h>
#include <vtkBoundingBox.h>
#include <vtkCamera.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkMath.h>
#include <vtkMatrix4x4.h>
#include <vtkOpenGLIndexBufferObject.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkOpenGLVertexBufferObject.h>
#include <vtkOpenGLVertexBufferObjectGroup.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkTextureObject.h>
#include <vtkTransform.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace
{
const char* const kFiberIdAttribute = "dtiFiberIdsMC";
} // namespace

void vtkDTIIlluminatedLinesMapper::ShadowsFailed(const std::string& why)
{
  vtkWarningMacro(<< "Illuminated lines: drawing the lines lit, without shadows, because "
                  << why << ".");
  this->ShadowsUnavailable = true;
  this->ShadowMap = nullptr;
  this->ShadowsDrawn = false;
  this->Modified(); // rebuild the shaders without the shadow code
}

int vtkDTIIlluminatedLinesMapper::ShadowMapSizeFor(vtkOpenGLRenderWindow* renWin)
{
  int size = this->ShadowMapSize;
  const int maxSize = vtkTextureObject::GetMaximumTextureSize(renWin);
  if (maxSize > 0 && size > maxSize)
  {
    if (this->WarnedSize != size)
    {
      vtkWarningMacro(<< "ShadowMapSize " << size << " exceeds this GL's maximum texture size "
                      << maxSize << "; using " << maxSize << ".");
      this->WarnedSize = size;
    }
    size = maxSize;
  }
  // Checked when the requested size changes, not at every redraw: reading /proc each frame
  // would be wasted, and the map's own textures, once allocated, would make a size that fitted
  // look too big at the next frame.
  if (this->FittedRequest != size)
  {
    this->FittedRequest = size;
    this->FittedSize = vtkDTILineShadowMap::SizeThatFits(size, 256);
  }
  const int fits = this->FittedSize;
  if (fits < size)
  {
    if (this->WarnedMemorySize != size)
    {
      vtkWarningMacro(<< "ShadowMapSize " << size << " needs "
                      << vtkDTILineShadowMap::BytesFor(size) / 1073741824.0
                      << " GiB of textures, more than this process can get now; using " << fits
                      << " (" << vtkDTILineShadowMap::BytesFor(fits) / 1073741824.0 << " GiB).");
      this->WarnedMemorySize = size;
    }
    size = fits;
  }
  return size;
}

void vtkDTIIlluminatedLinesMapper::ComputeModelToLight(vtkActor* actor,
  const double towardLight[3], const double center[3], double radius, float result[16])
{
  // Model (VBO) -> light clip: world -> light, model -> world, VBO -> model (VTK may store
  // the points shifted and scaled).
  vtkNew<vtkMatrix4x4> toLight;
  vtkDTILineShadowMap::WorldToLight(towardLight, center, radius, toLight);
  vtkMatrix4x4::Multiply4x4(toLight, actor->GetMatrix(), toLight);
  vtkOpenGLVertexBufferObject* positions = this->VBOs->GetVBO("vertexMC");
  if (positions && positions->GetCoordShiftAndScaleEnabled())
  {
    vtkMatrix4x4::Multiply4x4(toLight, this->VBOInverseTransform->GetMatrix(), toLight);
  }
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      result[4 * c + r] = static_cast<float>(toLight->GetElement(r, c));
    }
  }
}

double vtkDTIIlluminatedLinesMapper::ShadowLineWidthFor(
  vtkRenderer* ren, vtkActor* actor, const double center[3], double radius, int size)
{
  // Width of the lines in the map such that a shadow is as thick, in world units, as the line
  // on screen near the data's centre (the paper's r), times ShadowLineWidthFactor.
  vtkCamera* camera = ren->GetActiveCamera();
  const int* viewport = ren->GetSize();
  const double height = std::max(1, viewport[1]);
  double worldPerPixel;
  if (camera->GetParallelProjection())
  {
    worldPerPixel = 2.0 * camera->GetParallelScale() / height;
  }
  else
  {
    double position[3];
    double direction[3];
    camera->GetPosition(position);
    camera->GetDirectionOfProjection(direction);
    const double toCenter[3] = { center[0] - position[0], center[1] - position[1],
      center[2] - position[2] };
    const double depth = std::max(1e-6 * radius, vtkMath::Dot(toCenter, direction));
    worldPerPixel =
      2.0 * depth * std::tan(0.5 * vtkMath::RadiansFromDegrees(camera->GetViewAngle())) / height;
  }
  const double worldPerTexel = 2.0 * radius / size;
  const double maxWidth = vtkDTILineShadowMap::MaximumLineWidth;
  double width = this->ShadowLineWidthFactor * actor->GetProperty()->GetLineWidth() *
    worldPerPixel / worldPerTexel;
  if (width > maxWidth && !this->WarnedLineWidth)
  {
    vtkWarningMacro(<< "Shadows are thinner than asked for: the shadow map needs lines " << width
                    << " texels wide, at most " << maxWidth
                    << " are drawn (a smaller ShadowMapSize gives thicker shadows).");
    this->WarnedLineWidth = true;
  }
  width = std::min(maxWidth, std::max(1.0, width));
  // Quantized, so that a camera move that keeps the distance (orbiting) keeps the map.
  width = std::round(width * 8.0) / 8.0;
  this->SelfReach = static_cast<float>((0.5 * width + 1.5) * worldPerTexel);
  return width;
}

bool vtkDTIIlluminatedLinesMapper::PrepareCaster(vtkRenderer* ren, vtkActor* actor)
{
  // What RenderPiece does before RenderPieceStart, so that the shadow map can draw this
  // mapper's current buffers before this mapper renders in the frame.
  this->CurrentInput = this->GetInput();
  if (!this->CurrentInput)
  {
    return false;
  }
  if (!this->Static)
  {
    this->GetInputAlgorithm()->Update();
  }
  if (!this->CurrentInput->GetPoints())
  {
    return false;
  }
  this->UpdateCameraShiftScale(ren, actor);
  this->UpdateBufferObjects(ren, actor);
  return this->VBOs->GetVBO(kFiberIdAttribute) != nullptr;
}

std::vector<vtkDTIIlluminatedLinesMapper::ShadowCaster> vtkDTIIlluminatedLinesMapper::Casters(
  vtkRenderer* ren, vtkActor* actor, std::vector<std::array<double, 3>>& lightsInUse)
{
  std::vector<ShadowCaster> casters;
  bool self = false;
  for (const vtkDTILineShadowCasters::Caster& caster : vtkDTILineShadowCasters::CastersOf(ren))
  {
    vtkDTIIlluminatedLinesMapper* mapper = caster.Mapper;
    vtkActor* other = caster.Actor;
    if (mapper == this)
    {
      self = true;
    }
    else if (!other->GetVisibility() || !mapper->ShadowCode() || other->GetMapper() != mapper)
    {
      continue;
    }
    else
    {
      mapper->ComputeLight(ren);
      if (!mapper->PrepareCaster(ren, other))
      {
        continue;
      }
    }
    ShadowCaster c;
    c.Mapper = mapper;
    c.Actor = mapper == this ? actor : other;
    casters.push_back(c);
    lightsInUse.push_back({ mapper->LightWorld[0], mapper->LightWorld[1], mapper->LightWorld[2] });
  }
  if (!self) // not registered (a mapper used outside the representation): it casts alone
  {
    ShadowCaster c;
    c.Mapper = this;
    c.Actor = actor;
    casters.push_back(c);
    lightsInUse.push_back({ this->LightWorld[0], this->LightWorld[1], this->LightWorld[2] });
  }
  return casters;
}

void vtkDTIIlluminatedLinesMapper::DropUnusedMaps(vtkRenderer* ren)
{
  std::vector<std::array<double, 3>> lights;
  for (const vtkDTILineShadowCasters::Caster& caster : vtkDTILineShadowCasters::CastersOf(ren))
  {
    if (caster.Mapper != this && caster.Mapper->ShadowCode() && caster.Actor->GetVisibility())
    {
      caster.Mapper->ComputeLight(ren);
      lights.push_back({ caster.Mapper->LightWorld[0], caster.Mapper->LightWorld[1],
        caster.Mapper->LightWorld[2] });
    }
  }
  vtkDTILineShadowCasters::KeepMapsFor(ren, lights);
}

bool vtkDTIIlluminatedLinesMapper::UpdateShadowMap(vtkRenderer* ren, vtkActor* actor)
{
  auto* renWin = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  std::string why;
  if (!vtkDTILineShadowMap::IsSupported(renWin, 16, why))
  {
    this->ShadowsFailed(why);
    return false;
  }
  if (!this->VBOs->GetVBO(kFiberIdAttribute))
  {
    this->ShadowsFailed("the input has no \"dtiFiberIds\" array (feed the mapper through "
                        "vtkDTILineAttributes with ComputeFiberIds on)");
    return false;
  }

  if (this->DistributedMapsInUse())
  {
    // Prepared with every process's lines at the renderer's StartEvent (...Parallel.cxx).
    return this->UseDistributedMap(actor, ren);
  }

  // One map per view and light: the lines of every shadowed caster in the view, whatever light
  // lights them, inside the bounding sphere of them all (world coordinates), at the largest
  // size any of them asks for.
  std::vector<std::array<double, 3>> lightsInUse;
  std::vector<ShadowCaster> casters = this->Casters(ren, actor, lightsInUse);
  vtkBoundingBox box;
  int size = 0;
  for (const ShadowCaster& caster : casters)
  {
    double bounds[6];
    caster.Actor->GetBounds(bounds);
    if (vtkMath::AreBoundsInitialized(bounds))
    {
      box.AddBounds(bounds);
    }
    size = std::max(size, caster.Mapper->ShadowMapSizeFor(renWin));
  }
  if (!box.IsValid())
  {
    return false;
  }
  double center[3];
  box.GetCenter(center);
  double radius = 0.5 * box.GetDiagonalLength();
  radius = radius > 0.0 ? 1.02 * radius : 1.0; // margin for the width of the lines

  // Each caster in this light's map (its matrix, width, id offset), and what the map depends
  // on. The widths and offsets do not depend on the light: every map of the view agrees.
  std::vector<double> key = { static_cast<double>(size), center[0], center[1], center[2],
    radius, this->LightWorld[0], this->LightWorld[1], this->LightWorld[2] };
  unsigned int offset = 0;
  for (ShadowCaster& caster : casters)
  {
    vtkDTIIlluminatedLinesMapper* mapper = caster.Mapper;
    mapper->ComputeModelToLight(
      caster.Actor, this->LightWorld, center, radius, caster.ModelToLight);
    mapper->ShadowLineWidth = mapper->ShadowLineWidthFor(ren, caster.Actor, center, radius, size);
    mapper->FiberIdOffset = offset;
    offset += static_cast<unsigned int>(mapper->CurrentInput->GetNumberOfLines());
    key.push_back(static_cast<double>(reinterpret_cast<std::uintptr_t>(mapper)));
    key.push_back(static_cast<double>(mapper->VBOBuildTime.GetMTime()));
    key.insert(key.end(), caster.ModelToLight, caster.ModelToLight + 16);
    key.push_back(mapper->ShadowLineWidth);
    key.push_back(mapper->FiberIdOffset);
    if (mapper == this)
    {
      std::copy(caster.ModelToLight, caster.ModelToLight + 16, this->ModelToLight);
    }
  }
  this->SegmentLength = 0.0f;
  vtkDataArray* segment = this->CurrentInput->GetFieldData()->GetArray(
    vtkDTILineAttributes::SegmentLengthArrayName());
  if (segment && segment->GetNumberOfTuples() > 0)
  {
    this->SegmentLength = static_cast<float>(segment->GetTuple1(0));
  }

  vtkDTILineShadowCasters::SharedMap& shared =
    vtkDTILineShadowCasters::MapFor(ren, this->LightWorld, lightsInUse);
  this->ShadowMap = shared.Map;
  if (shared.Key == key)
  {
    return true; // drawn already, by this mapper or another caster
  }
  if (!this->DrawShadowMap(renWin, casters, size, why))
  {
    shared.Key.clear();
    this->ShadowsFailed(why);
    return false;
  }
  shared.Key = key;
  for (const ShadowCaster& caster : casters)
  {
    ++caster.Mapper->ShadowMapRenderCount;
  }
  return true;
}

bool vtkDTIIlluminatedLinesMapper::DrawShadowMap(vtkOpenGLRenderWindow* renWin,
  const std::vector<ShadowCaster>& casters, int size, std::string& why,
  std::vector<unsigned int>* texels)
{
  if (!this->ShadowMap->Begin(renWin, size, why))
  {
    return false;
  }
  bool ok = true;
  for (const ShadowCaster& caster : casters)
  {
    vtkDTIIlluminatedLinesMapper* mapper = caster.Mapper;
    ok = ok &&
      this->ShadowMap->Draw(mapper->VBOs, mapper->Primitives[PrimitiveLines].IBO,
        mapper->VBOs->GetNumberOfTuples("vertexMC"), caster.ModelToLight,
        static_cast<float>(mapper->ShadowLineWidth), mapper->FiberIdOffset, why);
  }
  this->ShadowMap->End(texels);
  return ok;
}
