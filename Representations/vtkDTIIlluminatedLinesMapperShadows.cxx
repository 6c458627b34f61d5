// vtkDTIIlluminatedLinesMapper's shadow map half (paper section 4.2): the size, the light's
// view of the lines and the width of the lines in the map, each frame; the map is re-rendered
// only when one of them, or the buffers, changed.
#include "vtkDTIIlluminatedLinesMapper.h"

#include "vtkDTILineAttributes.h"
#include "vtkDTILineShadowMap.h"

#include <vtkActor.h>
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

namespace
{
const char* const kFiberIdAttribute = "dtiFiberIdsMC";
} // namespace

void vtkDTIIlluminatedLinesMapper::ShadowsFailed(const std::string& why)
{
  vtkWarningMacro(<< "Illuminated lines: drawing the lines lit, without shadows, because "
                  << why << ".");
  this->ShadowsUnavailable = true;
  this->ShadowMapValid = false;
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

void vtkDTIIlluminatedLinesMapper::ComputeModelToLight(
  vtkActor* actor, const double center[3], double radius)
{
  // Model (VBO) -> light clip: world -> light, model -> world, VBO -> model (VTK may store
  // the points shifted and scaled).
  vtkNew<vtkMatrix4x4> toLight;
  vtkDTILineShadowMap::WorldToLight(this->LightWorld, center, radius, toLight);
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
      this->ModelToLight[4 * c + r] = static_cast<float>(toLight->GetElement(r, c));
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

bool vtkDTIIlluminatedLinesMapper::UpdateShadowMap(vtkRenderer* ren, vtkActor* actor)
{
  auto* renWin = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  std::string why;
  if (!vtkDTILineShadowMap::IsSupported(renWin, 16, why))
  {
    this->ShadowsFailed(why);
    return false;
  }
  const int size = this->ShadowMapSizeFor(renWin);
  if (!this->VBOs->GetVBO(kFiberIdAttribute))
  {
    this->ShadowsFailed("the input has no \"dtiFiberIds\" array (feed the mapper through "
                        "vtkDTILineAttributes with ComputeFiberIds on)");
    return false;
  }

  // The map covers the bounding sphere of the lines in world coordinates.
  double bounds[6];
  actor->GetBounds(bounds);
  if (!vtkMath::AreBoundsInitialized(bounds))
  {
    return false;
  }
  const double center[3] = { 0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
    0.5 * (bounds[4] + bounds[5]) };
  double radius = 0.5 *
    std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
      (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) +
      (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));
  radius = radius > 0.0 ? 1.02 * radius : 1.0; // margin for the width of the lines
  this->ComputeModelToLight(actor, center, radius);
  const double width = this->ShadowLineWidthFor(ren, actor, center, radius, size);
  this->ShadowLineWidth = width;
  this->SegmentLength = 0.0f;
  vtkDataArray* segment = this->CurrentInput->GetFieldData()->GetArray(
    vtkDTILineAttributes::SegmentLengthArrayName());
  if (segment && segment->GetNumberOfTuples() > 0)
  {
    this->SegmentLength = static_cast<float>(segment->GetTuple1(0));
  }

  std::array<float, 16> key;
  std::copy(this->ModelToLight, this->ModelToLight + 16, key.begin());
  if (this->ShadowMapValid && key == this->MapModelToLight && size == this->MapSize &&
    width == this->MapLineWidth && this->VBOBuildTime.GetMTime() == this->MapBuffersTime)
  {
    return true;
  }

  vtkOpenGLIndexBufferObject* lines = this->Primitives[PrimitiveLines].IBO;
  const int vertices = this->VBOs->GetNumberOfTuples("vertexMC");
  if (!this->ShadowMap->Render(renWin, this->VBOs, lines, vertices, this->ModelToLight, size,
        static_cast<float>(width), why))
  {
    this->ShadowsFailed(why);
    return false;
  }
  ++this->ShadowMapRenderCount;
  this->ShadowMapValid = true;
  this->MapModelToLight = key;
  this->MapSize = size;
  this->MapLineWidth = width;
  this->MapBuffersTime = this->VBOBuildTime.GetMTime();
  return true;
}
