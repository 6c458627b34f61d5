/**
 * @class vtkDTIIlluminatedLinesMapper
 * @brief Draws polylines lit as lines (Peeters et al. 2006, Eqs. 2-4) and shadowed by an id
 * shadow map (section 4.2).
 *
 * A vtkOpenGLPolyDataMapper subclass rather than a bare vtkMapper: the lines go through VTK's
 * own shader pipeline, so colouring by any point or cell array through the lookup table,
 * opacity and depth peeling, hardware picking and selection, clipping planes and the depth
 * buffer (the lines composite with slices and surfaces) keep working unchanged; this class
 * only replaces the lighting code, adds tangent colouring, and renders the shadow map in a
 * pre-pass from the same vertex buffers. The map is shared by every mapper of the renderer
 * (vtkDTILineShadowCasters): one per view and light, drawn from all their lines, fiber ids
 * made unique across them by an offset per mapper.
 *
 * Input: the output of vtkDTILineAttributes (one polyline per fiber, unshared points), with
 * "dtiTangent" when LineLighting, TangentColoring or EnableShadows is on, and "dtiFiberIds" when
 * EnableShadows is on.
 *
 * The light is directional and white, intensity 1. LightMode FollowCamera: it sits near the
 * camera, LightAzimuth degrees to the right and LightElevation degrees above the view direction
 * (the paper's setting; the shadow map is re-rendered whenever the camera moves). FixedInWorld:
 * it shines from LightDirection (world coordinates, toward the light); the shadow map depends
 * on the data only and is re-rendered when the geometry, the light or the shadow settings
 * change. Shadows are opaque: translucent lines cast full shadows and are shadowed like the
 * others (the map holds one line per texel).
 *
 * What is off costs nothing: no tangent or id buffers, no shadow textures or pass and no
 * shader code for the features not in use. Where the context cannot do the shadow pass, the
 * lines are drawn lit without shadows after one warning.
 */
#pragma once

#include "DTIFibersRepresentationsModule.h" // for export macro

#include <vtkNew.h>
#include <vtkOpenGLPolyDataMapper.h>

#include <vtkSmartPointer.h>

#include <array>
#include <vector>

class vtkDTILineShadowMap;
class vtkMultiProcessController;
class vtkOpenGLRenderWindow;

class DTIFIBERSREPRESENTATIONS_EXPORT vtkDTIIlluminatedLinesMapper : public vtkOpenGLPolyDataMapper
{
public:
  static vtkDTIIlluminatedLinesMapper* New();
  vtkTypeMacro(vtkDTIIlluminatedLinesMapper, vtkOpenGLPolyDataMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum LightModes
  {
    LIGHT_FOLLOWS_CAMERA = 0,
    LIGHT_FIXED_IN_WORLD = 1
  };

  ///@{
  /// Features: each changes the shaders and the vertex buffers.
  void SetLineLighting(bool on);
  vtkGetMacro(LineLighting, bool);
  /// Colour by the local tangent, |T| as RGB (paper Fig. 2), instead of the colour array.
  void SetTangentColoring(bool on);
  vtkGetMacro(TangentColoring, bool);
  void SetEnableShadows(bool on);
  vtkGetMacro(EnableShadows, bool);
  ///@}

  ///@{
  /// Shadow parameters: uniforms and the shadow map only, no shader rebuild.
  /// Texels per side of the square shadow map (clamped to the GL's maximum texture size).
  void SetShadowMapSize(int size);
  vtkGetMacro(ShadowMapSize, int);
  /// The paper's r, relative: 1 draws lines into the map as wide as their shadows must be to be
  /// as thick as the lines on screen; larger values cast thicker shadows.
  void SetShadowLineWidthFactor(double factor);
  vtkGetMacro(ShadowLineWidthFactor, double);
  /// 0: shadows invisible; 1: shadowed parts keep only the ambient term.
  void SetShadowStrength(double strength);
  vtkGetMacro(ShadowStrength, double);
  ///@}

  ///@{
  /// Where the light is (see the class description).
  void SetLightMode(int mode);
  vtkGetMacro(LightMode, int);
  void SetLightAzimuth(double degrees);
  vtkGetMacro(LightAzimuth, double);
  void SetLightElevation(double degrees);
  vtkGetMacro(LightElevation, double);
  void SetLightDirection(double x, double y, double z);
  void GetLightDirection(double direction[3]) const;
  ///@}

  ///@{
  /// Diagnostics (tests, benchmarks): how often the shadow map was rendered, whether shadows
  /// were drawn in the last frame, and the width of the lines in the map, in texels.
  /// Maps drawn with this mapper's lines in them (a map shared by several casters counts for
  /// each).
  vtkGetMacro(ShadowMapRenderCount, int);
  vtkGetMacro(ShadowsDrawn, bool);
  vtkGetMacro(ShadowLineWidth, double);
  ///@}

  ///@{
  /// The view: the mapper joins (or leaves) the casters of the view's renderer, whose shadow
  /// maps it shares (vtkDTILineShadowCasters).
  void JoinView(vtkRenderer* ren, vtkActor* actor);
  void LeaveView(vtkRenderer* ren);
  /// Whether the view renders with several processes together (vtkPVRenderView's
  /// UseDistributedRenderingForRender): the maps then hold every process's lines.
  vtkSetMacro(DistributedShadows, bool);
  /// Whether the representation is shown (its lines cast shadows even on a process that has
  /// none of them, where the actor is hidden).
  vtkSetMacro(CasterShown, bool);
  ///@}

  void ReleaseGraphicsResources(vtkWindow* win) override;

protected:
  vtkDTIIlluminatedLinesMapper();
  ~vtkDTIIlluminatedLinesMapper() override;

  void RenderPieceStart(vtkRenderer* ren, vtkActor* actor) override;
  void RenderPieceFinish(vtkRenderer* ren, vtkActor* actor) override;

  void ReplaceShaderColor(
    std::map<vtkShader::Type, vtkShader*> shaders, vtkRenderer* ren, vtkActor* actor) override;
  void ReplaceShaderNormal(
    std::map<vtkShader::Type, vtkShader*> shaders, vtkRenderer* ren, vtkActor* actor) override;
  void ReplaceShaderLight(
    std::map<vtkShader::Type, vtkShader*> shaders, vtkRenderer* ren, vtkActor* actor) override;
  /// A constant coincident-topology offset moves the vertices instead of writing gl_FragDepth.
  void ReplaceShaderCoincidentOffset(
    std::map<vtkShader::Type, vtkShader*> shaders, vtkRenderer* ren, vtkActor* actor) override;
  void SetCameraShaderParameters(
    vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* actor) override;

private:
  vtkDTIIlluminatedLinesMapper(const vtkDTIIlluminatedLinesMapper&) = delete;
  void operator=(const vtkDTIIlluminatedLinesMapper&) = delete;

  /// Shader code the current features need.
  bool NeedsLineFrame() const { return this->LineLighting || this->ShadowCode(); }
  bool NeedsTangents() const
  {
    return this->LineLighting || this->TangentColoring || this->EnableShadows;
  }
  bool ShadowCode() const { return this->EnableShadows && !this->ShadowsUnavailable; }
  void UpdateAttributeMappings();
  /// Light direction (world and view coordinates) for this frame.
  void ComputeLight(vtkRenderer* ren);
  /// Brings the view's shared shadow map of this mapper's light up to date (redrawn if any
  /// caster or the light changed); false if it cannot.
  bool UpdateShadowMap(vtkRenderer* ren, vtkActor* actor);
  /// A mapper whose lines are drawn into the view's shadow maps, and its matrix for one map.
  struct ShadowCaster
  {
    vtkDTIIlluminatedLinesMapper* Mapper;
    vtkActor* Actor;
    float ModelToLight[16];
  };
  /// The visible, shadowed casters of the renderer (this one included, first if it is not
  /// registered), their buffers and lights up to date; `lightsInUse` gets their lights.
  std::vector<ShadowCaster> Casters(
    vtkRenderer* ren, vtkActor* actor, std::vector<std::array<double, 3>>& lightsInUse);
  /// Another mapper's buffers, brought up to date outside its own render; false if it has no
  /// lines with ids to cast.
  bool PrepareCaster(vtkRenderer* ren, vtkActor* actor);
  /// Draws every caster's lines into this mapper's (shared) ShadowMap.
  bool DrawShadowMap(vtkOpenGLRenderWindow* renWin, const std::vector<ShadowCaster>& casters,
    int size, std::string& why, std::vector<unsigned int>* texels = nullptr);
  // The data-parallel half (vtkDTIIlluminatedLinesMapperParallel.cxx).
  bool DistributedMapsInUse() const;
  /// The map prepared at the renderer's StartEvent, with this mapper's matrix for it.
  bool UseDistributedMap(vtkActor* actor, vtkRenderer* ren);
  /// At the renderer's StartEvent of a data-parallel render: every map of the view with every
  /// process's lines (collective: every rendering process calls it).
  static void UpdateDistributedMaps(vtkRenderer* ren);
  void UpdateDistributedMap(vtkRenderer* ren, vtkMultiProcessController* controller,
    std::vector<ShadowCaster>& casters, const std::vector<bool>& hasLines,
    const std::array<double, 3>& light, const std::vector<std::array<double, 3>>& lights,
    const double center[3], double radius, int size);
  /// Gives back the memory of maps whose light no shadowed caster uses any more.
  void DropUnusedMaps(vtkRenderer* ren);
  void ShadowsFailed(const std::string& why);
  // UpdateShadowMap's stages (vtkDTIIlluminatedLinesMapperShadows.cxx):
  /// ShadowMapSize within the GL's texture limit and the memory budget (warns once each).
  int ShadowMapSizeFor(vtkOpenGLRenderWindow* renWin);
  /// Model -> light clip matrix (GL order) of `actor`'s lines for a light toward
  /// `towardLight` looking at the bounding sphere (center, radius).
  void ComputeModelToLight(vtkActor* actor, const double towardLight[3], const double center[3],
    double radius, float result[16]);
  /// The lines' width in map texels (and SelfReach) for a `size` map of that sphere.
  double ShadowLineWidthFor(
    vtkRenderer* ren, vtkActor* actor, const double center[3], double radius, int size);

  bool LineLighting = true;
  bool TangentColoring = false;
  bool EnableShadows = false;
  int ShadowMapSize = 2048;
  double ShadowLineWidthFactor = 1.0;
  double ShadowStrength = 0.6;
  int LightMode = LIGHT_FOLLOWS_CAMERA;
  double LightAzimuth = 20.0;
  double LightElevation = 20.0;
  double LightDirection[3] = { 1.0, 1.0, 1.0 };

  // Per frame.
  double LightWorld[3] = { 0, 0, 1 }; // toward the light
  float LightView[3] = { 0, 0, 1 };
  float ModelToLight[16] = {};        // GL (column-major) order
  float SelfReach = 0;
  float SegmentLength = 0;
  bool ShadowsDrawn = false;
  double ShadowLineWidth = 0;

  // Shadow map state. The map is the view's, shared with the other casters of this light
  // (vtkDTILineShadowCasters); this mapper's fibers are ids FiberIdOffset + 1 ... in it.
  vtkSmartPointer<vtkDTILineShadowMap> ShadowMap;
  unsigned int FiberIdOffset = 0;
  bool DistributedShadows = false;
  bool CasterShown = true;
  bool ShadowsUnavailable = false; // this context cannot: drawn lit without shadows
  int ShadowMapRenderCount = 0;
  int WarnedSize = 0;
  int WarnedMemorySize = 0; // the ShadowMapSize last reduced to fit the memory, with a warning
  int FittedRequest = 0;    // the size last checked against the memory budget ...
  int FittedSize = 0;       // ... and what fitted
  /// Whether the clamp to vtkDTILineShadowMap::MaximumLineWidth was reported.
  bool WarnedLineWidth = false;
};
