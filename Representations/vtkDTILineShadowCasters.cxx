#include "vtkDTILineShadowCasters.h"

#include "vtkDTILineShadowMap.h"

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTextureObject.h>
#include <vtkWindow.h>

#include <algorithm>

namespace
{
struct RendererCasters
{
  vtkWeakPointer<vtkRenderer> Renderer;
  vtkRenderer* Key; // the address it was registered with (the weak pointer may be null now)
  std::vector<vtkDTILineShadowCasters::Caster> Casters;
  std::vector<vtkDTILineShadowCasters::SharedMap> Maps;
  vtkDTILineShadowCasters::StartRenderCallback OnStartRender = nullptr;
  unsigned long ObserverTag = 0;
};

void StartRender(vtkObject* caller, unsigned long, void* clientData, void*)
{
  auto callback = reinterpret_cast<vtkDTILineShadowCasters::StartRenderCallback>(clientData);
  callback(static_cast<vtkRenderer*>(caller));
}

void StopObserving(RendererCasters& entry)
{
  if (entry.ObserverTag && entry.Renderer)
  {
    entry.Renderer->RemoveObserver(entry.ObserverTag);
  }
  entry.ObserverTag = 0;
}

std::vector<RendererCasters>& Registry()
{
  static std::vector<RendererCasters> registry;
  return registry;
}

// The entry of `renderer`, created on demand; entries of deleted renderers are dropped first.
RendererCasters* EntryOf(vtkRenderer* renderer, bool create)
{
  auto& registry = Registry();
  registry.erase(std::remove_if(registry.begin(), registry.end(),
                   [](const RendererCasters& e) { return e.Renderer == nullptr; }),
    registry.end());
  for (RendererCasters& entry : registry)
  {
    if (entry.Key == renderer)
    {
      return &entry;
    }
  }
  if (!create)
  {
    return nullptr;
  }
  registry.push_back({ renderer, renderer, {}, {}, nullptr, 0 });
  return &registry.back();
}
} // namespace

void vtkDTILineShadowCasters::Add(vtkRenderer* renderer, vtkDTIIlluminatedLinesMapper* mapper,
  vtkActor* actor, StartRenderCallback onStartRender)
{
  if (!renderer || !mapper)
  {
    return;
  }
  RendererCasters* entry = EntryOf(renderer, true);
  if (onStartRender && !entry->ObserverTag)
  {
    vtkNew<vtkCallbackCommand> command;
    command->SetCallback(StartRender);
    command->SetClientData(reinterpret_cast<void*>(onStartRender));
    entry->OnStartRender = onStartRender;
    // After the observers of default priority, such as the one that synchronizes the camera
    // across the processes.
    entry->ObserverTag = renderer->AddObserver(vtkCommand::StartEvent, command, -10.0f);
  }
  for (Caster& caster : entry->Casters)
  {
    if (caster.Mapper == mapper)
    {
      caster.Actor = actor;
      return;
    }
  }
  entry->Casters.push_back({ mapper, actor });
}

void vtkDTILineShadowCasters::Remove(vtkRenderer* renderer, vtkDTIIlluminatedLinesMapper* mapper)
{
  for (RendererCasters& entry : Registry())
  {
    if (renderer && entry.Key != renderer)
    {
      continue;
    }
    auto& casters = entry.Casters;
    casters.erase(std::remove_if(casters.begin(), casters.end(),
                    [mapper](const Caster& c) { return c.Mapper == mapper; }),
      casters.end());
    // The maps were drawn with this caster's lines: redraw them at the next frame.
    for (SharedMap& map : entry.Maps)
    {
      map.Key.clear();
    }
  }
  // Renderers without casters keep nothing (their maps' memory is given back).
  auto& registry = Registry();
  for (RendererCasters& entry : registry)
  {
    if (entry.Casters.empty())
    {
      StopObserving(entry);
    }
  }
  registry.erase(std::remove_if(registry.begin(), registry.end(),
                   [](const RendererCasters& e) { return e.Casters.empty(); }),
    registry.end());
}

std::vector<vtkDTILineShadowCasters::Caster> vtkDTILineShadowCasters::CastersOf(
  vtkRenderer* renderer)
{
  std::vector<Caster> result;
  if (RendererCasters* entry = EntryOf(renderer, false))
  {
    for (const Caster& caster : entry->Casters)
    {
      if (caster.Actor)
      {
        result.push_back(caster);
      }
    }
  }
  return result;
}

vtkDTILineShadowCasters::SharedMap& vtkDTILineShadowCasters::MapFor(vtkRenderer* renderer,
  const double towardLight[3], const std::vector<std::array<double, 3>>& lightsInUse)
{
  RendererCasters* entry = EntryOf(renderer, true);
  const std::array<double, 3> light = { towardLight[0], towardLight[1], towardLight[2] };
  auto unused = [&](const SharedMap& map) {
    return std::find(lightsInUse.begin(), lightsInUse.end(), map.Light) == lightsInUse.end();
  };
  // Keep the maps of lights in use and, when this light has none, one unused map to reuse.
  std::vector<SharedMap> kept;
  bool found = false;
  for (SharedMap& map : entry->Maps)
  {
    found = found || map.Light == light;
  }
  bool reused = found;
  for (SharedMap& map : entry->Maps)
  {
    if (!unused(map) || map.Light == light)
    {
      kept.push_back(std::move(map));
    }
    else if (!reused)
    {
      map.Light = light;
      map.Key.clear();
      kept.push_back(std::move(map));
      reused = true;
    }
  }
  if (!reused)
  {
    SharedMap created;
    created.Light = light;
    created.Map = vtkSmartPointer<vtkDTILineShadowMap>::New();
    kept.push_back(std::move(created));
  }
  entry->Maps = std::move(kept);
  for (SharedMap& map : entry->Maps)
  {
    if (map.Light == light)
    {
      return map;
    }
  }
  return entry->Maps.back(); // not reached: the light's map was kept or added above
}

vtkDTILineShadowCasters::SharedMap* vtkDTILineShadowCasters::Find(
  vtkRenderer* renderer, const double towardLight[3])
{
  RendererCasters* entry = EntryOf(renderer, false);
  const std::array<double, 3> light = { towardLight[0], towardLight[1], towardLight[2] };
  if (entry)
  {
    for (SharedMap& map : entry->Maps)
    {
      if (map.Light == light)
      {
        return &map;
      }
    }
  }
  return nullptr;
}

void vtkDTILineShadowCasters::KeepMapsFor(
  vtkRenderer* renderer, const std::vector<std::array<double, 3>>& lights)
{
  RendererCasters* entry = EntryOf(renderer, false);
  if (!entry)
  {
    return;
  }
  auto& maps = entry->Maps;
  maps.erase(std::remove_if(maps.begin(), maps.end(),
               [&](const SharedMap& map) {
                 return std::find(lights.begin(), lights.end(), map.Light) == lights.end();
               }),
    maps.end());
}

void vtkDTILineShadowCasters::ReleaseGraphicsResources(vtkWindow* window)
{
  for (RendererCasters& entry : Registry())
  {
    for (SharedMap& map : entry.Maps)
    {
      vtkTextureObject* ids = map.Map->GetIdTexture();
      if (!ids || !window || static_cast<vtkWindow*>(ids->GetContext()) == window)
      {
        map.Map->ReleaseGraphicsResources(window);
        map.Key.clear();
      }
    }
  }
}
