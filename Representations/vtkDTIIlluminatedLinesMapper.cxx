#include "vtkDTIIlluminatedLinesMapper.h"

#include "dtiFiberIds.h"
#include "dtiFlatLightFS.h"
#include "dtiLineFrameFS.h"
#include "dtiLineFrameVS.h"
#include "dtiLineLightingFS.h"
#include "dtiShadowLookupFS.h"
#include "dtiShadowVS.h"
#include "dtiShadowedLightFS.h"
#include "dtiTangentColorFS.h"
#include "dtiTangentColorVS.h"
#include "dtiTangentVS.h"
#include "vtkDTILineAttributes.h"
#include "vtkDTILineShadowCasters.h"
#include "vtkDTILineShadowMap.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkDataArray.h>
#include <vtkDataObject.h>
#include <vtkFieldData.h>
#include <vtkMath.h>
#include <vtkMatrix3x3.h>
#include <vtkMatrix4x4.h>
#include <vtkObjectFactory.h>
#include <vtkOpenGLActor.h>
#include <vtkOpenGLCamera.h>
#include <vtkOpenGLHelper.h>
#include <vtkOpenGLIndexBufferObject.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkOpenGLVertexBufferObject.h>
#include <vtkOpenGLVertexBufferObjectGroup.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkShaderProgram.h>
#include <vtkTextureObject.h>
#include <vtkTransform.h>

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkDTIIlluminatedLinesMapper);

namespace
{
// The vertex attributes of the snippets (shaders/dtiTangentVS.glsl, dtiShadowVS.glsl).
const char* const kTangentAttribute = "dtiTangentMC";
const char* const kFiberIdAttribute = "dtiFiberIdsMC";

// A varying passed from the vertex shader through the wide-line geometry shader (when VTK uses
// one) to the fragment shader; VTK renames "VSOutput" to "GSOutput" in the fragment shader
// when a geometry shader is present.
struct Varying
{
  const char* Type;
  const char* Name; // without the VSOutput/GSOutput suffix
  bool Flat;
};

void Append(std::string& source, const std::string& tag, const std::string& code)
{
  if (!code.empty())
  {
    vtkShaderProgram::Substitute(source, tag, tag + "\n" + code, false);
  }
}

// The declarations and the code of the snippets a shader gets. A snippet (shaders/*.glsl) has
// a "//DTI::Dec" part and a "//DTI::Impl" part (either may be missing; no marker: all code);
// "//DTI::FiberIds" in a declaration part stands for dtiFiberIds.glsl, the id packing that the
// shadow-map pass shares.
struct ShaderParts
{
  enum Use
  {
    Both,
    DeclarationsOnly
  };
  std::string declarations, code;

  void Add(const char* snippet, Use use = Both)
  {
    this->declarations += DeclarationsOf(snippet);
    if (use == Both)
    {
      this->code += CodeOf(snippet);
    }
  }
  static std::string DeclarationsOf(const std::string& snippet)
  {
    const std::size_t dec = snippet.find("//DTI::Dec\n");
    if (dec == std::string::npos)
    {
      return "";
    }
    const std::size_t begin = dec + std::string("//DTI::Dec\n").size();
    const std::size_t end = snippet.find("//DTI::Impl\n", begin);
    std::string part = snippet.substr(begin, end == std::string::npos ? end : end - begin);
    vtkShaderProgram::Substitute(part, "//DTI::FiberIds", dtiFiberIds, false);
    return part;
  }
  static std::string CodeOf(const std::string& snippet)
  {
    const std::size_t impl = snippet.find("//DTI::Impl\n");
    if (impl != std::string::npos)
    {
      return snippet.substr(impl + std::string("//DTI::Impl\n").size());
    }
    return snippet.find("//DTI::Dec\n") == std::string::npos ? snippet : "";
  }
};
} // namespace

vtkDTIIlluminatedLinesMapper::vtkDTIIlluminatedLinesMapper()
{
  this->UpdateAttributeMappings();
}

vtkDTIIlluminatedLinesMapper::~vtkDTIIlluminatedLinesMapper()
{
  vtkDTILineShadowCasters::Remove(nullptr, this);
}

//------------------------------------------------------------------------------
// Setters. Features rebuild shaders and buffers (Modified); parameters are uniforms or shadow
// map inputs, compared each frame, so they do not touch the mapper's modification time.
void vtkDTIIlluminatedLinesMapper::SetLineLighting(bool on)
{
  if (this->LineLighting != on)
  {
    this->LineLighting = on;
    this->UpdateAttributeMappings();
    this->Modified();
  }
}

void vtkDTIIlluminatedLinesMapper::SetTangentColoring(bool on)
{
  if (this->TangentColoring != on)
  {
    this->TangentColoring = on;
    this->UpdateAttributeMappings();
    this->Modified();
  }
}

void vtkDTIIlluminatedLinesMapper::SetEnableShadows(bool on)
{
  if (this->EnableShadows != on)
  {
    this->EnableShadows = on;
    this->ShadowsUnavailable = false; // let a new attempt warn again if it fails
    this->UpdateAttributeMappings();
    this->Modified();
  }
}

void vtkDTIIlluminatedLinesMapper::SetShadowMapSize(int size)
{
  size = std::max(16, size);
  if (this->ShadowMapSize != size)
  {
    this->ShadowMapSize = size;
    if (this->ShadowsUnavailable && this->EnableShadows)
    {
      this->ShadowsUnavailable = false;
      this->Modified();
    }
  }
}

void vtkDTIIlluminatedLinesMapper::SetShadowLineWidthFactor(double factor)
{
  this->ShadowLineWidthFactor = std::isfinite(factor) ? std::max(0.01, factor) : 1.0;
}

void vtkDTIIlluminatedLinesMapper::SetShadowStrength(double strength)
{
  this->ShadowStrength = std::isfinite(strength) ? std::min(1.0, std::max(0.0, strength)) : 0.0;
}

void vtkDTIIlluminatedLinesMapper::SetLightMode(int mode)
{
  this->LightMode = mode == LIGHT_FIXED_IN_WORLD ? LIGHT_FIXED_IN_WORLD : LIGHT_FOLLOWS_CAMERA;
}

void vtkDTIIlluminatedLinesMapper::SetLightAzimuth(double degrees)
{
  this->LightAzimuth = std::isfinite(degrees) ? degrees : 0.0;
}

void vtkDTIIlluminatedLinesMapper::SetLightElevation(double degrees)
{
  this->LightElevation = std::isfinite(degrees) ? std::min(90.0, std::max(-90.0, degrees)) : 0.0;
}

void vtkDTIIlluminatedLinesMapper::SetLightDirection(double x, double y, double z)
{
  const double n = std::sqrt(x * x + y * y + z * z);
  if (!std::isfinite(n) || n == 0.0)
  {
    vtkErrorMacro(<< "LightDirection must be a finite, non-zero vector (toward the light); got ("
                  << x << ", " << y << ", " << z << "). Keeping (" << this->LightDirection[0]
                  << ", " << this->LightDirection[1] << ", " << this->LightDirection[2] << ").");
    return;
  }
  this->LightDirection[0] = x / n;
  this->LightDirection[1] = y / n;
  this->LightDirection[2] = z / n;
}

void vtkDTIIlluminatedLinesMapper::GetLightDirection(double direction[3]) const
{
  std::copy(this->LightDirection, this->LightDirection + 3, direction);
}

void vtkDTIIlluminatedLinesMapper::UpdateAttributeMappings()
{
  if (this->NeedsTangents())
  {
    this->MapDataArrayToVertexAttribute(kTangentAttribute,
      vtkDTILineAttributes::TangentArrayName(), vtkDataObject::FIELD_ASSOCIATION_POINTS);
  }
  else
  {
    this->RemoveVertexAttributeMapping(kTangentAttribute);
  }
  if (this->EnableShadows)
  {
    this->MapDataArrayToVertexAttribute(kFiberIdAttribute,
      vtkDTILineAttributes::FiberIdArrayName(), vtkDataObject::FIELD_ASSOCIATION_POINTS);
  }
  else
  {
    this->RemoveVertexAttributeMapping(kFiberIdAttribute);
  }
}

//------------------------------------------------------------------------------
void vtkDTIIlluminatedLinesMapper::ComputeLight(vtkRenderer* ren)
{
  // Camera frame in world coordinates: right, up, back (toward the viewer) are the rows of the
  // view rotation, so view coordinates are (right . x, up . x, back . x).
  vtkCamera* camera = ren->GetActiveCamera();
  double back[3];
  camera->GetDirectionOfProjection(back);
  for (double& c : back)
  {
    c = -c;
  }
  double up[3];
  camera->GetViewUp(up);
  const double along = vtkMath::Dot(up, back);
  for (int i = 0; i < 3; ++i)
  {
    up[i] -= along * back[i];
  }
  vtkMath::Normalize(up);
  double right[3];
  vtkMath::Cross(up, back, right);

  if (this->LightMode == LIGHT_FOLLOWS_CAMERA)
  {
    const double az = vtkMath::RadiansFromDegrees(this->LightAzimuth);
    const double el = vtkMath::RadiansFromDegrees(this->LightElevation);
    const double view[3] = { std::sin(az) * std::cos(el), std::sin(el),
      std::cos(az) * std::cos(el) };
    for (int i = 0; i < 3; ++i)
    {
      this->LightView[i] = static_cast<float>(view[i]);
      this->LightWorld[i] = view[0] * right[i] + view[1] * up[i] + view[2] * back[i];
    }
  }
  else
  {
    std::copy(this->LightDirection, this->LightDirection + 3, this->LightWorld);
    this->LightView[0] = static_cast<float>(vtkMath::Dot(right, this->LightWorld));
    this->LightView[1] = static_cast<float>(vtkMath::Dot(up, this->LightWorld));
    this->LightView[2] = static_cast<float>(vtkMath::Dot(back, this->LightWorld));
  }
}

//------------------------------------------------------------------------------
void vtkDTIIlluminatedLinesMapper::RenderPieceStart(vtkRenderer* ren, vtkActor* actor)
{
  this->ComputeLight(ren);
  this->ShadowsDrawn = false;
  if (this->ShadowCode())
  {
    // The shadow pass draws from the same buffers as the main pass: bring them up to date
    // first (the superclass does it again below, at no cost).
    this->UpdateBufferObjects(ren, actor);
    this->ShadowsDrawn = this->UpdateShadowMap(ren, actor);
  }
  else if (this->ShadowMap)
  {
    // Shadows were switched off: give the memory of a map no other caster uses back (12
    // bytes per texel).
    this->ShadowMap = nullptr;
    this->DropUnusedMaps(ren);
  }
  this->Superclass::RenderPieceStart(ren, actor);
  if (this->ShadowsDrawn)
  {
    this->ShadowMap->GetIdTexture()->Activate(); // the depth attachment is not read here
  }
}

void vtkDTIIlluminatedLinesMapper::RenderPieceFinish(vtkRenderer* ren, vtkActor* actor)
{
  if (this->ShadowsDrawn)
  {
    this->ShadowMap->GetIdTexture()->Deactivate();
  }
  this->Superclass::RenderPieceFinish(ren, actor);
}

//------------------------------------------------------------------------------
// ParaView resolves coincident topology with a constant depth offset for lines (a few units of
// 1/65000 toward the camera, so lines win over the surfaces they lie on). VTK applies it in the
// fragment shader (gl_FragDepth = gl_FragCoord.z + cOffset/65000), and a fragment shader that
// writes gl_FragDepth turns off early depth testing: every hidden fragment of a dense bundle
// then runs the whole line lighting and shadow lookup. Window depth is affine across a
// primitive, so adding 2 * cOffset/65000 to the clip-space z of the vertices (times w) gives
// the same depth at every fragment, without gl_FragDepth. Offsets with a slope factor (not used
// for lines) stay with VTK. (VTK 9.2 sets its cOffset uniform only when cFactor is used too,
// so the offset has its own uniform, set in SetCameraShaderParameters.)
void vtkDTIIlluminatedLinesMapper::ReplaceShaderCoincidentOffset(
  std::map<vtkShader::Type, vtkShader*> shaders, vtkRenderer* ren, vtkActor* actor)
{
  float factor = 0.0f;
  float offset = 0.0f;
  this->GetCoincidentParameters(ren, actor, factor, offset);
  std::string vs = shaders[vtkShader::Vertex]->GetSource();
  const std::string position = "gl_Position = MCDCMatrix * vertexMC;";
  const std::string matrix = "uniform mat4 MCDCMatrix;";
  if (factor != 0.0f || offset == 0.0f || vs.find(position) == std::string::npos ||
    vs.find(matrix) == std::string::npos)
  {
    this->Superclass::ReplaceShaderCoincidentOffset(shaders, ren, actor);
    return;
  }
  vtkShaderProgram::Substitute(vs, matrix,
    matrix + "\nuniform float dtiCoincidentOffset; // in 1/65000 of window depth");
  vtkShaderProgram::Substitute(vs, position,
    position + "\n  gl_Position.z += 2.0 * dtiCoincidentOffset / 65000.0 * gl_Position.w;");
  shaders[vtkShader::Vertex]->SetSource(vs);
}

//------------------------------------------------------------------------------
// Shader assembly: only the code of the features in use.
void vtkDTIIlluminatedLinesMapper::ReplaceShaderNormal(
  std::map<vtkShader::Type, vtkShader*> shaders, vtkRenderer* ren, vtkActor* actor)
{
  // The snippets of the features in use (shaders/*.glsl), and the varyings they pass from the
  // vertex to the fragment shader.
  ShaderParts vs, fs;
  std::vector<Varying> varyings;
  if (this->NeedsLineFrame() || this->TangentColoring)
  {
    vs.Add(dtiTangentVS);
  }
  if (this->NeedsLineFrame())
  {
    vs.Add(dtiLineFrameVS);
    varyings.push_back({ "vec3", "dtiTangentVC", false });
    varyings.push_back({ "vec3", "dtiVertexVC", false });
    fs.Add(dtiLineFrameFS, ShaderParts::DeclarationsOnly); // its code goes to Light::Impl
  }
  if (this->LineLighting)
  {
    fs.Add(dtiLineLightingFS, ShaderParts::DeclarationsOnly);
  }
  if (this->TangentColoring)
  {
    vs.Add(dtiTangentColorVS);
    varyings.push_back({ "vec3", "dtiTangentColor", false });
  }
  if (this->ShadowCode())
  {
    vs.Add(dtiShadowVS);
    varyings.push_back({ "vec3", "dtiLightCoord", false });
    varyings.push_back({ "uvec2", "dtiIds", true });
    fs.declarations += dtiShadowLookupFS; // declares the two shadow varyings itself
  }
  std::string gsDec, gsImpl;
  for (const Varying& v : varyings)
  {
    const std::string flat = v.Flat ? "flat " : "";
    const std::string type = v.Type, name = v.Name;
    vs.declarations += flat + "out " + type + " " + name + "VSOutput;\n";
    // The wide-line geometry shader passes each on; flat values come from the segment's last
    // vertex, as GL_LINES would provoke them.
    gsDec += flat + "in " + type + " " + name + "VSOutput[];\n" + flat + "out " + type + " " +
      name + "GSOutput;\n";
    gsImpl += name + "GSOutput = " + name + "VSOutput[" + (v.Flat ? "1" : "i") + "];\n";
    if (!(this->ShadowCode() && (name == "dtiLightCoord" || name == "dtiIds")))
    {
      fs.declarations += flat + "in " + type + " " + name + "VSOutput;\n";
    }
  }
  std::string vsSource = shaders[vtkShader::Vertex]->GetSource();
  std::string gsSource = shaders[vtkShader::Geometry]->GetSource();
  std::string fsSource = shaders[vtkShader::Fragment]->GetSource();
  Append(vsSource, "//VTK::Normal::Dec", vs.declarations);
  Append(vsSource, "//VTK::Normal::Impl", vs.code);
  Append(gsSource, "//VTK::Normal::Dec", gsDec);
  Append(gsSource, "//VTK::Normal::Impl", gsImpl);
  Append(fsSource, "//VTK::Normal::Dec", fs.declarations);
  shaders[vtkShader::Vertex]->SetSource(vsSource);
  shaders[vtkShader::Geometry]->SetSource(gsSource);
  shaders[vtkShader::Fragment]->SetSource(fsSource);
  this->Superclass::ReplaceShaderNormal(shaders, ren, actor);
}

void vtkDTIIlluminatedLinesMapper::ReplaceShaderColor(
  std::map<vtkShader::Type, vtkShader*> shaders, vtkRenderer* ren, vtkActor* actor)
{
  if (this->TangentColoring)
  {
    // After VTK's colour code, which the superclass puts at the tag.
    std::string fs = shaders[vtkShader::Fragment]->GetSource();
    Append(fs, "//VTK::Color::Impl", ShaderParts::CodeOf(dtiTangentColorFS));
    shaders[vtkShader::Fragment]->SetSource(fs);
  }
  this->Superclass::ReplaceShaderColor(shaders, ren, actor);
}

void vtkDTIIlluminatedLinesMapper::ReplaceShaderLight(
  std::map<vtkShader::Type, vtkShader*> shaders, vtkRenderer* ren, vtkActor* actor)
{
  if (!this->NeedsLineFrame())
  {
    // Flat lines (VTK's own unlit code): ambient + diffuse colour.
    this->Superclass::ReplaceShaderLight(shaders, ren, actor);
    return;
  }
  std::string code = ShaderParts::CodeOf(dtiLineFrameFS);
  if (this->ShadowCode())
  {
    code += ShaderParts::CodeOf(dtiShadowedLightFS);
  }
  code += ShaderParts::CodeOf(this->LineLighting ? dtiLineLightingFS : dtiFlatLightFS);
  // No tag is left behind: VTK's light code must not overwrite this colour.
  std::string fs = shaders[vtkShader::Fragment]->GetSource();
  vtkShaderProgram::Substitute(fs, "//VTK::Light::Impl", code, false);
  shaders[vtkShader::Fragment]->SetSource(fs);
}

//------------------------------------------------------------------------------
void vtkDTIIlluminatedLinesMapper::SetCameraShaderParameters(
  vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* actor)
{
  this->Superclass::SetCameraShaderParameters(cellBO, ren, actor);
  vtkShaderProgram* program = cellBO.Program;
  if (program->IsUniformUsed("dtiCoincidentOffset"))
  {
    float factor = 0.0f;
    float offset = 0.0f;
    this->GetCoincidentParameters(ren, actor, factor, offset);
    program->SetUniformf("dtiCoincidentOffset", offset);
  }
  if (!this->NeedsLineFrame())
  {
    return;
  }
  // The same model -> view matrix as VTK's MCVCMatrix (with the VBO shift and scale), and
  // its rotation part without them for the tangents. VTK's key matrices are transposed for
  // GL, so products read right to left.
  vtkMatrix4x4* wcvc;
  vtkMatrix3x3* normals;
  vtkMatrix4x4* vcdc;
  vtkMatrix4x4* wcdc;
  static_cast<vtkOpenGLCamera*>(ren->GetActiveCamera())
    ->GetKeyMatrices(ren, wcvc, normals, vcdc, wcdc);
  vtkNew<vtkMatrix4x4> mcvc;
  mcvc->DeepCopy(wcvc);
  if (!actor->GetIsIdentity())
  {
    vtkMatrix4x4* mcwc;
    vtkMatrix3x3* actorNormals;
    static_cast<vtkOpenGLActor*>(actor)->GetKeyMatrices(mcwc, actorNormals);
    vtkMatrix4x4::Multiply4x4(mcwc, wcvc, mcvc);
  }
  vtkNew<vtkMatrix3x3> tangents;
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      tangents->SetElement(r, c, mcvc->GetElement(r, c));
    }
  }
  program->SetUniformMatrix("dtiTangentMatrix", tangents);
  vtkOpenGLVertexBufferObject* positions = this->VBOs->GetVBO("vertexMC");
  if (positions && positions->GetCoordShiftAndScaleEnabled())
  {
    vtkMatrix4x4::Multiply4x4(this->VBOShiftScale, mcvc, mcvc);
  }
  program->SetUniformMatrix("dtiMCVCMatrix", mcvc);
  program->SetUniform3f("dtiLightDirectionVC", this->LightView);

  if (this->LineLighting)
  {
    vtkProperty* property = actor->GetProperty();
    program->SetUniformf("dtiSpecularIntensity", static_cast<float>(property->GetSpecular()));
    program->SetUniform3f("dtiSpecularColor", property->GetSpecularColor());
    program->SetUniformf("dtiSpecularPower", static_cast<float>(property->GetSpecularPower()));
  }
  if (this->ShadowCode() && this->ShadowsDrawn)
  {
    program->SetUniformMatrix4x4("dtiMCLightMatrix", this->ModelToLight);
    program->SetUniformi("dtiShadowIds", this->ShadowMap->GetIdTexture()->GetTextureUnit());
    program->SetUniformf("dtiShadowMapSize", static_cast<float>(this->ShadowMap->GetSize()));
    program->SetUniformf("dtiShadowStrength", static_cast<float>(this->ShadowStrength));
    program->SetUniformf("dtiSelfReach", this->SelfReach);
    program->SetUniformf("dtiSegmentLength", this->SegmentLength);
    program->SetUniformi("dtiFiberIdOffset", static_cast<int>(this->FiberIdOffset));
  }
  else if (this->ShadowCode())
  {
    // No map this frame (no bounds yet): the shadow code runs with strength 0.
    program->SetUniformf("dtiShadowStrength", 0.0f);
  }
}

void vtkDTIIlluminatedLinesMapper::ReleaseGraphicsResources(vtkWindow* win)
{
  vtkDTILineShadowCasters::ReleaseGraphicsResources(win);
  this->ShadowMap = nullptr;
  this->ShadowsUnavailable = false;
  this->Superclass::ReleaseGraphicsResources(win);
}

void vtkDTIIlluminatedLinesMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "LineLighting: " << this->LineLighting << "\n";
  os << indent << "TangentColoring: " << this->TangentColoring << "\n";
  os << indent << "EnableShadows: " << this->EnableShadows << "\n";
  os << indent << "ShadowMapSize: " << this->ShadowMapSize << "\n";
  os << indent << "ShadowLineWidthFactor: " << this->ShadowLineWidthFactor << "\n";
  os << indent << "ShadowStrength: " << this->ShadowStrength << "\n";
  os << indent << "LightMode: " << this->LightMode << "\n";
  os << indent << "LightAzimuth: " << this->LightAzimuth << "\n";
  os << indent << "LightElevation: " << this->LightElevation << "\n";
}
