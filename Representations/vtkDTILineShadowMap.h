/**
 * @class vtkDTILineShadowMap
 * @brief The id shadow map of Peeters et al. 2006, section 4.2: the lines seen from the light,
 * each texel holding the id of the nearest line (fiber id + 1, segment id; 0 = empty).
 *
 * Private helper of vtkDTIIlluminatedLinesMapper. The light is directional: the map is an
 * orthographic view along the light direction fitted to the bounding sphere of the data, so
 * its resolution changes the shadows' sharpness, never their position. Colour attachment:
 * GL_RG32UI (exact integers, far beyond the 2^24 that a float encoding could hold): R = fiber
 * id + 1, G = (segment id mod 2^16) << 16 | depth along the light in 16 bits, so that the main
 * pass learns whose line is nearest the light and whether it is in front from one 8-byte read
 * (the ids alone decide self-shadowing, so no depth bias is involved). Depth attachment:
 * GL_DEPTH_COMPONENT32F, for the depth test of this pass only.
 */
#pragma once

#include <vtkNew.h>
#include <vtkObject.h>
#include <vtkSmartPointer.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

class vtkMatrix4x4;
class vtkOpenGLFramebufferObject;
class vtkOpenGLIndexBufferObject;
class vtkOpenGLRenderWindow;
class vtkOpenGLVertexArrayObject;
class vtkOpenGLVertexBufferObjectGroup;
class vtkShaderProgram;
class vtkTextureObject;
class vtkWindow;

class vtkDTILineShadowMap : public vtkObject
{
public:
  static vtkDTILineShadowMap* New();
  vtkTypeMacro(vtkDTILineShadowMap, vtkObject);

  /// Whether this context can hold a map of `size`^2 texels; if not, `why` says what is missing.
  static bool IsSupported(vtkOpenGLRenderWindow* renWin, int size, std::string& why);

  /// Bytes of the map's textures at `size`^2 texels (two 32-bit ids and a 32-bit depth each).
  static double BytesFor(int size);

  /**
   * The largest size <= `size` (halving, not below `smallest`) whose textures fit in the memory
   * this process can still get (dti::MemoryBudget, DTIMemoryBudget.h: with a software GL such as
   * Mesa's llvmpipe textures are process memory, and a 16384^2 map is 3 GiB whatever the
   * data). `size` itself when it fits or when nothing is known (no /proc).
   */
  static int SizeThatFits(int size, int smallest);

  /**
   * The widest shadow line, in texels. Lines wider than one texel are quads from a geometry
   * stage, so the GL's line width limit does not apply (ParaView's GUI context allows only 1);
   * this bound keeps a huge ShadowLineWidthFactor from turning every segment into a
   * map-filling quad.
   */
  static constexpr float MaximumLineWidth = 256.0f;

  /**
   * World -> light clip coordinates (row-major, column vectors) for a light in the direction
   * `towardLight` (unit) and data inside the sphere (`center`, `radius`): x, y across the
   * light beam, z along it (-1 nearest the light), all in [-1, 1] inside the sphere.
   */
  static void WorldToLight(
    const double towardLight[3], const double center[3], double radius, vtkMatrix4x4* result);

  ///@{
  /**
   * Draws a map: Begin() allocates `size`^2 texels and clears them; Draw() adds the lines of one
   * caster (GL_LINES of `ibo` over the attributes "vertexMC" and "dtiFiberIdsMC" of `vbos`),
   * `lineWidth` texels wide, its fiber ids shifted by `fiberIdOffset` (ids unique across the
   * casters of a view); End() restores the GL state. `modelToLight` is the caster's matrix
   * (already transposed for GL). Begin() and Draw() return false, with `error` set, when the
   * framebuffer cannot be completed or the shaders do not compile; End() is still due after a
   * failed Draw(), not after a failed Begin().
   */
  bool Begin(vtkOpenGLRenderWindow* renWin, int size, std::string& error);
  bool Draw(vtkOpenGLVertexBufferObjectGroup* vbos, vtkOpenGLIndexBufferObject* ibo,
    int numberOfVertices, const float modelToLight[16], float lineWidth,
    unsigned int fiberIdOffset, std::string& error);
  /// `texels` (optional) receives the map's two ids per texel, rows from the bottom.
  void End(std::vector<unsigned int>* texels = nullptr);
  ///@}

  /// Replaces the map's ids (2 per texel, as End() reads them), e.g. after compositing the maps
  /// of several processes.
  void Upload(const std::vector<unsigned int>& texels);

  vtkTextureObject* GetIdTexture() { return this->IdTexture; }
  vtkTextureObject* GetDepthTexture() { return this->DepthTexture; }
  int GetSize() const { return this->Size; }

  void ReleaseGraphicsResources(vtkWindow* win);

protected:
  vtkDTILineShadowMap();
  ~vtkDTILineShadowMap() override;

private:
  vtkDTILineShadowMap(const vtkDTILineShadowMap&) = delete;
  void operator=(const vtkDTILineShadowMap&) = delete;

  bool Allocate(vtkOpenGLRenderWindow* renWin, int size, std::string& error);

  vtkNew<vtkOpenGLFramebufferObject> Framebuffer;
  vtkSmartPointer<vtkTextureObject> IdTexture;
  vtkSmartPointer<vtkTextureObject> DepthTexture;
  vtkNew<vtkOpenGLVertexArrayObject> VAO;
  vtkShaderProgram* Program = nullptr; // owned by the window's shader cache
  vtkOpenGLRenderWindow* Window = nullptr; // between Begin() and End()
  struct SavedState;
  std::unique_ptr<SavedState> Saved;
  bool Drawing = false;
  int Size = 0;
};
