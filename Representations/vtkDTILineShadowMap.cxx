#include "vtkDTILineShadowMap.h"

#include "dtiShadowMapFS.h"
#include "dtiShadowMapGS.h"
#include "dtiFiberIds.h"
#include "dtiShadowMapVS.h"

#include <vtkMatrix4x4.h>
#include <vtkObjectFactory.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLIndexBufferObject.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkOpenGLShaderCache.h>
#include <vtkOpenGLState.h>
#include <vtkOpenGLVertexArrayObject.h>
#include <vtkOpenGLVertexBufferObjectGroup.h>
#include <vtkShaderProgram.h>
#include <vtkTextureObject.h>
#include <vtk_glew.h>

#include "DTIMemoryBudget.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace
{
// The shadow-map vertex shader with the id packing it shares with the main pass.
std::string ShadowMapVS()
{
  std::string vs = dtiShadowMapVS;
  vtkShaderProgram::Substitute(vs, "//DTI::FiberIds", dtiFiberIds, false);
  return vs;
}
} // namespace

vtkStandardNewMacro(vtkDTILineShadowMap);

// The GL state the pass changes, saved by Begin() and restored by End().
struct vtkDTILineShadowMap::SavedState
{
  explicit SavedState(vtkOpenGLState* state)
    : Viewport(state)
    , DepthMask(state)
    , DepthFunc(state)
    , ColorMask(state)
    , DepthTest(state, GL_DEPTH_TEST)
    , Blend(state, GL_BLEND)
    , Scissor(state, GL_SCISSOR_TEST)
    , Cull(state, GL_CULL_FACE)
  {
  }
  vtkOpenGLState::ScopedglViewport Viewport;
  vtkOpenGLState::ScopedglDepthMask DepthMask;
  vtkOpenGLState::ScopedglDepthFunc DepthFunc;
  vtkOpenGLState::ScopedglColorMask ColorMask;
  vtkOpenGLState::ScopedglEnableDisable DepthTest, Blend, Scissor, Cull;
};

vtkDTILineShadowMap::vtkDTILineShadowMap() = default;

vtkDTILineShadowMap::~vtkDTILineShadowMap() = default;

bool vtkDTILineShadowMap::IsSupported(vtkOpenGLRenderWindow* renWin, int size, std::string& why)
{
  if (!renWin)
  {
    why = "no OpenGL render window";
    return false;
  }
  // Integer colour attachments, texelFetch and flat integer varyings are core in OpenGL 3.0 /
  // GLSL 1.30; VTK asks for 3.2, but a context may still be older (or ES 3.0 lacks
  // GL_RG32UI as a render target on some drivers).
  int major = 0;
  int minor = 0;
  renWin->GetOpenGLVersion(major, minor);
  if (major < 3)
  {
    why = "OpenGL " + std::to_string(major) + "." + std::to_string(minor) +
      " has no integer textures (3.0 needed)";
    return false;
  }
  const int maxSize = vtkTextureObject::GetMaximumTextureSize(renWin);
  if (maxSize > 0 && size > maxSize)
  {
    why = "a shadow map of " + std::to_string(size) + "^2 texels exceeds this GL's maximum " +
      "texture size " + std::to_string(maxSize);
    return false;
  }
  return true;
}

void vtkDTILineShadowMap::WorldToLight(
  const double towardLight[3], const double center[3], double radius, vtkMatrix4x4* result)
{
  // Light frame: w toward the light, u and v across the beam. u is built from the world axis
  // least aligned with w, so the frame depends on the light direction only (a world-fixed light
  // gives the same map whatever the camera does).
  const double* w = towardLight;
  double axis[3] = { 0, 0, 0 };
  int least = 0;
  for (int i = 1; i < 3; ++i)
  {
    if (std::abs(w[i]) < std::abs(w[least]))
    {
      least = i;
    }
  }
  axis[least] = 1;
  double u[3] = { axis[1] * w[2] - axis[2] * w[1], axis[2] * w[0] - axis[0] * w[2],
    axis[0] * w[1] - axis[1] * w[0] };
  const double un = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  for (double& c : u)
  {
    c /= un;
  }
  const double v[3] = { w[1] * u[2] - w[2] * u[1], w[2] * u[0] - w[0] * u[2],
    w[0] * u[1] - w[1] * u[0] };
  const double s = 1.0 / radius;
  const double* rows[3] = { u, v, w };
  const double signs[3] = { 1.0, 1.0, -1.0 }; // depth grows away from the light
  result->Identity();
  for (int r = 0; r < 3; ++r)
  {
    double offset = 0;
    for (int c = 0; c < 3; ++c)
    {
      result->SetElement(r, c, signs[r] * s * rows[r][c]);
      offset += rows[r][c] * center[c];
    }
    result->SetElement(r, 3, -signs[r] * s * offset);
  }
}

double vtkDTILineShadowMap::BytesFor(int size)
{
  return 12.0 * static_cast<double>(size) * static_cast<double>(size);
}

int vtkDTILineShadowMap::SizeThatFits(int size, int smallest)
{
  // The plugin's one memory budget (MemAvailable, RLIMIT_AS, DTIFIBERS_MEMORY_LIMIT_MB): with a
  // software GL such as llvmpipe textures are process memory.
  const double room = static_cast<double>(dti::MemoryBudget());
  while (size > smallest && BytesFor(size) > room)
  {
    size = std::max(smallest, size / 2);
  }
  return size;
}

bool vtkDTILineShadowMap::Allocate(vtkOpenGLRenderWindow* renWin, int size, std::string& error)
{
  if (this->IdTexture && this->Size == size && this->IdTexture->GetContext() == renWin)
  {
    return true;
  }
  this->IdTexture = vtkSmartPointer<vtkTextureObject>::New();
  this->IdTexture->SetContext(renWin);
  this->IdTexture->SetInternalFormat(GL_RG32UI);
  this->IdTexture->SetFormat(GL_RG_INTEGER);
  this->IdTexture->SetDataType(GL_UNSIGNED_INT);
  this->IdTexture->SetMinificationFilter(vtkTextureObject::Nearest);
  this->IdTexture->SetMagnificationFilter(vtkTextureObject::Nearest);
  this->IdTexture->SetWrapS(vtkTextureObject::ClampToEdge);
  this->IdTexture->SetWrapT(vtkTextureObject::ClampToEdge);
  this->DepthTexture = vtkSmartPointer<vtkTextureObject>::New();
  this->DepthTexture->SetContext(renWin);
  this->DepthTexture->SetMinificationFilter(vtkTextureObject::Nearest);
  this->DepthTexture->SetMagnificationFilter(vtkTextureObject::Nearest);
  this->DepthTexture->SetWrapS(vtkTextureObject::ClampToEdge);
  this->DepthTexture->SetWrapT(vtkTextureObject::ClampToEdge);
  const auto n = static_cast<unsigned int>(size);
  if (!this->IdTexture->Allocate2D(n, n, 2, VTK_UNSIGNED_INT) ||
    !this->DepthTexture->AllocateDepth(n, n, vtkTextureObject::Float32))
  {
    error = "could not allocate the " + std::to_string(size) +
      "^2 shadow map textures (a smaller ShadowMapSize needs less memory)";
    this->IdTexture = nullptr;
    this->DepthTexture = nullptr;
    this->Size = 0;
    return false;
  }
  this->Size = size;
  return true;
}

bool vtkDTILineShadowMap::Begin(vtkOpenGLRenderWindow* renWin, int size, std::string& error)
{
  if (!this->Allocate(renWin, size, error))
  {
    return false;
  }
  this->Window = renWin;
  vtkOpenGLState* state = renWin->GetState();
  // The GL state this pass changes, restored by End().
  this->Saved.reset(new SavedState(state));
  this->Framebuffer->SetContext(renWin);
  this->Framebuffer->SaveCurrentBindingsAndBuffers();
  this->Framebuffer->Bind();
  this->Framebuffer->AddColorAttachment(0, this->IdTexture);
  this->Framebuffer->AddDepthAttachment(this->DepthTexture);
  this->Framebuffer->ActivateDrawBuffers(1);
  const char* status = nullptr;
  if (!vtkOpenGLFramebufferObject::GetFrameBufferStatus(GL_FRAMEBUFFER, status))
  {
    error = std::string("the shadow map framebuffer (GL_RG32UI + depth) is incomplete: ") +
      (status ? status : "unknown reason");
    this->End();
    return false;
  }
  this->Framebuffer->Start(size, size); // viewport; also disables blending and depth test
  state->vtkglEnable(GL_DEPTH_TEST);
  state->vtkglDepthFunc(GL_LESS);
  state->vtkglDepthMask(GL_TRUE);
  state->vtkglColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  state->vtkglDisable(GL_CULL_FACE);
  state->vtkglDisable(GL_SCISSOR_TEST);
  state->vtkglDisable(GL_BLEND);
  state->vtkglLineWidth(1.0f);
  // Integer attachments must be cleared with glClearBufferuiv (glClear's float colour is
  // undefined for them); 0 means "no line here".
  const GLuint noLine[4] = { 0, 0, 0, 0 };
  const GLfloat farthest = 1.0f;
  glClearBufferuiv(GL_COLOR, 0, noLine);
  glClearBufferfv(GL_DEPTH, 0, &farthest);
  this->Drawing = true;
  return true;
}

bool vtkDTILineShadowMap::Draw(vtkOpenGLVertexBufferObjectGroup* vbos,
  vtkOpenGLIndexBufferObject* ibo, int numberOfVertices, const float modelToLight[16],
  float lineWidth, unsigned int fiberIdOffset, std::string& error)
{
  if (!this->Drawing || !ibo || ibo->IndexCount == 0 || numberOfVertices <= 0)
  {
    return this->Drawing;
  }
  // Lines one texel wide come from the rasterizer; wider ones from the geometry stage (the
  // GUI's core profile context refuses glLineWidth > 1), compiled in only then.
  const bool wide = lineWidth > 1.0f;
  if (wide)
  {
    // The define goes after the first line, which the shader cache turns into #version.
    static const std::string wideVS = []() {
      std::string vs = ShadowMapVS();
      vs.insert(vs.find('\n') + 1, "#define DTI_WIDE_LINES\n");
      return vs;
    }();
    this->Program = this->Window->GetShaderCache()->ReadyShaderProgram(
      wideVS.c_str(), dtiShadowMapFS, dtiShadowMapGS);
  }
  else
  {
    static const std::string narrowVS = ShadowMapVS();
    this->Program =
      this->Window->GetShaderCache()->ReadyShaderProgram(narrowVS.c_str(), dtiShadowMapFS, "");
  }
  if (!this->Program)
  {
    error = "the shadow map shaders did not compile";
    return false;
  }
  this->Program->SetUniformMatrix4x4("dtiMCLightMatrix", const_cast<float*>(modelToLight));
  this->Program->SetUniformi("dtiFiberIdOffset", static_cast<int>(fiberIdOffset));
  if (wide)
  {
    // One texel is 2 / size in the map's normalized device coordinates.
    this->Program->SetUniformf("dtiHalfWidthNDC", lineWidth / static_cast<float>(this->Size));
  }
  // Each caster has its own buffers, which may have been rebuilt since the last map: bind
  // them afresh.
  this->VAO->ReleaseGraphicsResources();
  this->VAO->Bind();
  vbos->AddAllAttributesToVAO(this->Program, this->VAO);
  ibo->Bind();
  glDrawRangeElements(GL_LINES, 0, static_cast<GLuint>(numberOfVertices - 1),
    static_cast<GLsizei>(ibo->IndexCount), GL_UNSIGNED_INT, nullptr);
  ibo->Release();
  this->VAO->Release();
  return true;
}

void vtkDTILineShadowMap::End(std::vector<unsigned int>* texels)
{
  if (texels && this->Drawing)
  {
    // Both ids of every texel, row by row from the bottom (GL_RG_INTEGER), before the
    // attachment goes.
    texels->resize(2 * static_cast<std::size_t>(this->Size) * static_cast<std::size_t>(this->Size));
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, this->Size, this->Size, GL_RG_INTEGER, GL_UNSIGNED_INT, texels->data());
  }
  this->Framebuffer->RemoveColorAttachment(0);
  this->Framebuffer->RemoveDepthAttachment();
  this->Framebuffer->UnBind();
  this->Framebuffer->RestorePreviousBindingsAndBuffers();
  this->Saved.reset(); // restores the viewport, depth, colour mask, blend, scissor, cull state
  this->Drawing = false;
}

void vtkDTILineShadowMap::Upload(const std::vector<unsigned int>& texels)
{
  const auto texelCount = static_cast<std::size_t>(this->Size) * static_cast<std::size_t>(this->Size);
  if (!this->IdTexture || texels.size() != 2 * texelCount)
  {
    return;
  }
  this->IdTexture->Activate();
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, this->Size, this->Size, GL_RG_INTEGER, GL_UNSIGNED_INT,
    texels.data());
  this->IdTexture->Deactivate();
}

void vtkDTILineShadowMap::ReleaseGraphicsResources(vtkWindow* win)
{
  this->Framebuffer->ReleaseGraphicsResources(win);
  if (this->IdTexture)
  {
    this->IdTexture->ReleaseGraphicsResources(win);
  }
  if (this->DepthTexture)
  {
    this->DepthTexture->ReleaseGraphicsResources(win);
  }
  this->IdTexture = nullptr;
  this->DepthTexture = nullptr;
  this->VAO->ReleaseGraphicsResources();
  this->Program = nullptr;
  this->Size = 0;
}
