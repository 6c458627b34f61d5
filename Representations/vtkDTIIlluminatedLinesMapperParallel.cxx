// vtkDTIIlluminatedLinesMapper's data-parallel half: when several processes render one view
// together (pvbatch or a pvserver on N ranks, IceT compositing their images), the shadow map of
// each view and light holds the lines of every process, so lines on one rank shadow lines on
// another. The map is prepared at the renderer's StartEvent, which every rendering process
// passes in step whether or not it has lines of its own: fiber ids are made global by an
// exclusive scan of the line counts (caster by caster, rank by rank), the map covers the
// bounding sphere of all ranks' lines, and after each process drew its own lines, the maps are
// composited by keeping, per texel, the line nearest the light (MPI_Allreduce with MIN on a
// packed 64-bit key: depth in the high bits). Every step is collective, so every process takes
// every branch that communicates.
#include "vtkDTIIlluminatedLinesMapper.h"

#include "vtkDTILineAttributes.h"
#include "vtkDTILineShadowCasters.h"
#include "vtkDTILineShadowMap.h"

#include <vtkActor.h>
#include <vtkBoundingBox.h>
#include <vtkCommunicator.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkMath.h>
#include <vtkMultiProcessController.h>
#include <vtkOpenGLIndexBufferObject.h>
#include <vtkTextureObject.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkOpenGLVertexBufferObjectGroup.h>
#include <vtkPolyData.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cstdint>
#include <limits>

namespace
{
vtkMultiProcessController* ParallelController()
{
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  return controller && controller->GetNumberOfProcesses() > 1 ? controller : nullptr;
}

// Per texel, the line nearest the light over all processes. The key orders by the 16-bit depth
// first, then by the ids (ties: the smaller global fiber id, the same on every process); an
// empty texel is the largest key.
void CompositeNearest(vtkMultiProcessController* controller, std::vector<unsigned int>& texels)
{
  const std::size_t n = texels.size() / 2;
  const unsigned long long empty = std::numeric_limits<unsigned long long>::max();
  std::vector<unsigned long long> local(n);
  std::vector<unsigned long long> global(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const unsigned long long fiber = texels[2 * i];
    const unsigned long long packed = texels[2 * i + 1]; // segment << 16 | depth16
    local[i] = fiber == 0 ? empty : ((packed & 0xffffu) << 48) | (fiber << 16) | (packed >> 16);
  }
  controller->GetCommunicator()->AllReduce(
    local.data(), global.data(), static_cast<vtkIdType>(n), vtkCommunicator::MIN_OP);
  for (std::size_t i = 0; i < n; ++i)
  {
    const unsigned long long key = global[i];
    texels[2 * i] = key == empty ? 0u : static_cast<unsigned int>((key >> 16) & 0xffffffffu);
    texels[2 * i + 1] =
      key == empty ? 0u : static_cast<unsigned int>(((key & 0xffffu) << 16) | (key >> 48));
  }
}
} // namespace

void vtkDTIIlluminatedLinesMapper::JoinView(vtkRenderer* ren, vtkActor* actor)
{
  vtkDTILineShadowCasters::Add(
    ren, this, actor, ParallelController() ? &UpdateDistributedMaps : nullptr);
}

void vtkDTIIlluminatedLinesMapper::LeaveView(vtkRenderer* ren)
{
  vtkDTILineShadowCasters::Remove(ren, this);
}

bool vtkDTIIlluminatedLinesMapper::DistributedMapsInUse() const
{
  return this->DistributedShadows && ParallelController() != nullptr;
}

bool vtkDTIIlluminatedLinesMapper::UseDistributedMap(vtkActor* actor, vtkRenderer* ren)
{
  vtkDTILineShadowCasters::SharedMap* map = vtkDTILineShadowCasters::Find(ren, this->LightWorld);
  if (!map || map->Key.empty())
  {
    return false;
  }
  this->ComputeModelToLight(actor, this->LightWorld, map->Center, map->Radius, this->ModelToLight);
  this->SegmentLength = 0.0f;
  vtkDataArray* segment = this->CurrentInput->GetFieldData()->GetArray(
    vtkDTILineAttributes::SegmentLengthArrayName());
  if (segment && segment->GetNumberOfTuples() > 0)
  {
    this->SegmentLength = static_cast<float>(segment->GetTuple1(0));
  }
  this->ShadowMap = map->Map;
  return true;
}

void vtkDTIIlluminatedLinesMapper::UpdateDistributedMaps(vtkRenderer* ren)
{
  vtkMultiProcessController* controller = ParallelController();
  auto* renWin = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  if (!controller || !renWin)
  {
    return;
  }
  // The same casters in the same order on every process (shown, shadowed), whether or not this
  // process has lines for them.
  std::vector<ShadowCaster> casters;
  std::vector<std::array<double, 3>> lights;
  for (const vtkDTILineShadowCasters::Caster& caster : vtkDTILineShadowCasters::CastersOf(ren))
  {
    vtkDTIIlluminatedLinesMapper* mapper = caster.Mapper;
    if (mapper->DistributedShadows && mapper->EnableShadows && mapper->CasterShown)
    {
      mapper->ComputeLight(ren);
      casters.push_back({ mapper, caster.Actor, {} });
      const std::array<double, 3> light = { mapper->LightWorld[0], mapper->LightWorld[1],
        mapper->LightWorld[2] };
      if (std::find(lights.begin(), lights.end(), light) == lights.end())
      {
        lights.push_back(light);
      }
    }
  }
  if (casters.empty())
  {
    return;
  }
  const int n = static_cast<int>(casters.size());
  const int processes = controller->GetNumberOfProcesses();
  const int rank = controller->GetLocalProcessId();

  // This process's lines: counts, bounds and the map size they ask for.
  std::vector<int> counts(n, 0);
  std::vector<bool> hasLines(n, false);
  vtkBoundingBox box;
  int size = std::numeric_limits<int>::max();
  for (int i = 0; i < n; ++i)
  {
    vtkDTIIlluminatedLinesMapper* mapper = casters[i].Mapper;
    vtkActor* actor = casters[i].Actor;
    size = std::min(size, mapper->ShadowMapSizeFor(renWin));
    hasLines[i] = actor->GetMapper() == mapper && mapper->PrepareCaster(ren, actor) &&
      mapper->CurrentInput->GetNumberOfLines() > 0 &&
      mapper->Primitives[PrimitiveLines].IBO->IndexCount > 0;
    if (hasLines[i])
    {
      counts[i] = static_cast<int>(mapper->CurrentInput->GetNumberOfLines());
      double bounds[6];
      actor->GetBounds(bounds);
      if (vtkMath::AreBoundsInitialized(bounds))
      {
        box.AddBounds(bounds);
      }
    }
  }
  // Over all processes: the bounds, the smallest size that fits everywhere, the line counts.
  const double inf = std::numeric_limits<double>::infinity();
  double localBounds[6] = { inf, inf, inf, inf, inf, inf }; // min x, -max x, ...
  if (box.IsValid())
  {
    for (int a = 0; a < 3; ++a)
    {
      localBounds[2 * a] = box.GetBound(2 * a);
      localBounds[2 * a + 1] = -box.GetBound(2 * a + 1);
    }
  }
  double globalBounds[6];
  controller->AllReduce(localBounds, globalBounds, 6, vtkCommunicator::MIN_OP);
  int globalSize = size;
  controller->AllReduce(&size, &globalSize, 1, vtkCommunicator::MIN_OP);
  std::vector<int> allCounts(static_cast<std::size_t>(n) * processes);
  controller->AllGather(counts.data(), allCounts.data(), n);
  if (!(globalBounds[0] <= -globalBounds[1])) // no lines on any process
  {
    return;
  }
  const vtkBoundingBox all(globalBounds[0], -globalBounds[1], globalBounds[2], -globalBounds[3],
    globalBounds[4], -globalBounds[5]);
  double center[3];
  all.GetCenter(center);
  double radius = 0.5 * all.GetDiagonalLength();
  radius = radius > 0.0 ? 1.02 * radius : 1.0;

  // Global fiber ids: caster by caster, rank by rank (an exclusive scan of the counts).
  unsigned int running = 0;
  for (int i = 0; i < n; ++i)
  {
    for (int r = 0; r < processes; ++r)
    {
      if (r == rank)
      {
        casters[i].Mapper->FiberIdOffset = running;
      }
      running += static_cast<unsigned int>(allCounts[static_cast<std::size_t>(r) * n + i]);
    }
    casters[i].Mapper->ShadowLineWidth =
      casters[i].Mapper->ShadowLineWidthFor(ren, casters[i].Actor, center, radius, globalSize);
  }
  for (const std::array<double, 3>& light : lights)
  {
    casters[0].Mapper->UpdateDistributedMap(
      ren, controller, casters, hasLines, light, lights, center, radius, globalSize);
  }
}

void vtkDTIIlluminatedLinesMapper::UpdateDistributedMap(vtkRenderer* ren,
  vtkMultiProcessController* controller, std::vector<ShadowCaster>& casters,
  const std::vector<bool>& hasLines, const std::array<double, 3>& light,
  const std::vector<std::array<double, 3>>& lights, const double center[3], double radius,
  int size)
{
  std::vector<double> key = { static_cast<double>(size), center[0], center[1], center[2], radius,
    light[0], light[1], light[2] };
  std::vector<ShadowCaster> local;
  for (std::size_t i = 0; i < casters.size(); ++i)
  {
    if (!hasLines[i])
    {
      continue;
    }
    ShadowCaster caster = casters[i];
    vtkDTIIlluminatedLinesMapper* mapper = caster.Mapper;
    mapper->ComputeModelToLight(caster.Actor, light.data(), center, radius, caster.ModelToLight);
    key.push_back(static_cast<double>(reinterpret_cast<std::uintptr_t>(mapper)));
    key.push_back(static_cast<double>(mapper->VBOBuildTime.GetMTime()));
    key.insert(key.end(), caster.ModelToLight, caster.ModelToLight + 16);
    key.push_back(mapper->ShadowLineWidth);
    key.push_back(mapper->FiberIdOffset);
    local.push_back(caster);
  }
  vtkDTILineShadowCasters::SharedMap& shared =
    vtkDTILineShadowCasters::MapFor(ren, light.data(), lights);
  int changed = shared.Key == key ? 0 : 1;
  int anyChanged = changed;
  controller->AllReduce(&changed, &anyChanged, 1, vtkCommunicator::MAX_OP);
  if (!anyChanged)
  {
    return;
  }
  // Every process composites, also one whose own drawing failed (it adds an empty map).
  auto* renWin = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  std::string why;
  std::vector<unsigned int> texels;
  this->ShadowMap = shared.Map;
  const bool ok = this->DrawShadowMap(renWin, local, size, why, &texels);
  if (!ok || texels.empty())
  {
    vtkWarningMacro(<< "Illuminated lines: this process's lines are missing from the shared "
                       "shadow map, because "
                    << why << ".");
    texels.assign(2 * static_cast<std::size_t>(size) * static_cast<std::size_t>(size), 0u);
  }
  CompositeNearest(controller, texels);
  shared.Map->Upload(texels);
  shared.Key = ok ? key : std::vector<double>();
  std::copy(center, center + 3, shared.Center);
  shared.Radius = radius;
  for (const ShadowCaster& caster : local)
  {
    ++caster.Mapper->ShadowMapRenderCount;
  }
}
