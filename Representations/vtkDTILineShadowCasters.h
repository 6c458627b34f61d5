/**
 * @class vtkDTILineShadowCasters
 * @brief The shadow casters of each renderer and their shared id shadow maps: one map per view
 * and light, drawn from the lines of every Illuminated Shadowed Lines mapper in the view.
 *
 * Private helper of vtkDTIIlluminatedLinesMapper. A registry keyed by vtkRenderer rather than
 * a view-level render pass: the representations feed it (vtkDTIIlluminatedLinesRepresentation
 * adds its mapper and actor when it is added to a view), so it works in ParaView's own render
 * view, in state files and client/server sessions of today, and in plain VTK, with no view
 * plugin (docs/rendering.md says why). The first mapper that renders in a frame brings every
 * caster of its light up to date and redraws the map if any of them (or the light) changed;
 * the others find the map current. Casters are kept in the order they were added, so the
 * fiber id offsets that make ids unique across them do not depend on the render order.
 *
 * Rendering is single-threaded (one GL context per window), and so is this registry.
 */
#pragma once

#include <vtkSmartPointer.h>
#include <vtkWeakPointer.h>

#include <array>
#include <vector>

class vtkActor;
class vtkDTIIlluminatedLinesMapper;
class vtkDTILineShadowMap;
class vtkRenderer;
class vtkWindow;

class vtkDTILineShadowCasters
{
public:
  struct Caster
  {
    vtkDTIIlluminatedLinesMapper* Mapper; ///< removes itself when deleted
    vtkWeakPointer<vtkActor> Actor;
  };

  /// A map shared by the casters of one light in one renderer, and what it was drawn from.
  struct SharedMap
  {
    std::array<double, 3> Light; ///< world direction toward the light
    vtkSmartPointer<vtkDTILineShadowMap> Map;
    std::vector<double> Key; ///< the inputs of the last drawing; empty: not drawn yet
    /// The sphere it covers (world) and its size, for the casters' lookups (data-parallel).
    double Center[3] = { 0, 0, 0 };
    double Radius = 1;
  };

  /// Called at every StartEvent of a renderer with casters, before any of them renders.
  using StartRenderCallback = void (*)(vtkRenderer*);

  /// Adds (mapper, actor) to the casters of `renderer` (nothing if already there);
  /// `onStartRender` (may be null) observes the renderer's StartEvent while it has casters.
  static void Add(vtkRenderer* renderer, vtkDTIIlluminatedLinesMapper* mapper, vtkActor* actor,
    StartRenderCallback onStartRender = nullptr);
  /// Removes `mapper` from the casters of `renderer` (nullptr: of every renderer).
  static void Remove(vtkRenderer* renderer, vtkDTIIlluminatedLinesMapper* mapper);
  /// The casters of `renderer` whose actor still exists, in the order they were added.
  static std::vector<Caster> CastersOf(vtkRenderer* renderer);
  /**
   * The map of `renderer` for the light `towardLight`. A light not seen before takes over the
   * map of a light that no caster uses any more (`lightsInUse`: every shadowed caster's light
   * this frame), keeping its textures: a camera-following light changes at every camera move.
   * Maps of other unused lights are dropped.
   */
  static SharedMap& MapFor(vtkRenderer* renderer, const double towardLight[3],
    const std::vector<std::array<double, 3>>& lightsInUse);
  /// The map of `renderer` for `towardLight`, or nullptr.
  static SharedMap* Find(vtkRenderer* renderer, const double towardLight[3]);
  /// Drops the maps of `renderer` whose light no caster uses (their memory is given back).
  static void KeepMapsFor(vtkRenderer* renderer, const std::vector<std::array<double, 3>>& lights);
  /// Releases the textures of every map drawn in `window` (they are redrawn when next used).
  static void ReleaseGraphicsResources(vtkWindow* window);
};
