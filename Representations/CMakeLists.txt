# DTIFibers::Representations: the "Illuminated Shadowed Lines" representation (paper section 4):
# a vtkPVDataRepresentation with its own vtkOpenGLPolyDataMapper subclass, which lights lines by
# Eqs. 2-4 and shadows them with an id shadow map (section 4.2) rendered in a pre-pass.
# vtk_encode_string ships with ParaView's VTK, next to its CMake package files.
find_file(DTIFIBERS_VTK_ENCODE_STRING vtkEncodeString.cmake
  PATHS "${VTK_DIR}" "${ParaView_DIR}/vtk" NO_DEFAULT_PATH)
if (NOT DTIFIBERS_VTK_ENCODE_STRING)
  message(FATAL_ERROR "vtkEncodeString.cmake not found next to ParaView's VTK (${ParaView_DIR}/vtk)")
endif ()
include("${DTIFIBERS_VTK_ENCODE_STRING}")

# GLSL snippets, embedded as C strings; the mapper assembles its shaders from the ones the
# features in use need (docs/rendering.md).
set(shader_files
  shaders/dtiFiberIds.glsl
  shaders/dtiFlatLightFS.glsl
  shaders/dtiLineFrameFS.glsl
  shaders/dtiLineFrameVS.glsl
  shaders/dtiLineLightingFS.glsl
  shaders/dtiShadowLookupFS.glsl
  shaders/dtiShadowVS.glsl
  shaders/dtiShadowedLightFS.glsl
  shaders/dtiTangentColorFS.glsl
  shaders/dtiTangentColorVS.glsl
  shaders/dtiTangentVS.glsl
  shaders/dtiShadowMapVS.glsl
  shaders/dtiShadowMapGS.glsl
  shaders/dtiShadowMapFS.glsl)
set(shader_sources)
set(shader_headers)
foreach (shader IN LISTS shader_files)
  vtk_encode_string(
    INPUT         "${shader}"
    HEADER_OUTPUT header
    SOURCE_OUTPUT source)
  list(APPEND shader_sources "${source}")
  list(APPEND shader_headers "${header}")
endforeach ()

vtk_module_add_module(DTIFibers::Representations
  CLASSES
    vtkDTIIlluminatedLinesMapper
    vtkDTIIlluminatedLinesRepresentation
    vtkDTILineAttributes
  PRIVATE_CLASSES
    vtkDTILineShadowCasters
    vtkDTILineShadowMap
  SOURCES
    vtkDTIIlluminatedLinesMapperShadows.cxx # the mapper's shadow map half
    vtkDTIIlluminatedLinesMapperParallel.cxx # its data-parallel half
    ${shader_sources}
  PRIVATE_HEADERS
    ${shader_headers})
# The memory budget (Filters/Core/DTIMemoryBudget.h) that the shadow map shares with the filters.
vtk_module_link(DTIFibers::Representations PRIVATE DTICore)
