# DTIFibers: a ParaView 5.11 plugin for diffusion tensor imaging fibers.
#
# The user fixed paraview.plugin at the top of the tree. ParaView's paraview_plugin_build()
# adds the folder that holds paraview.plugin with add_subdirectory(), which for the top folder
# would collide with the top build folder. So this file has two modes:
# - project mode (first entry): the project, the VTK-free core, the plugin build, the tests;
# - plugin mode (entered again by paraview_plugin_build, which defines _paraview_build_plugin):
#   only the plugin itself, described in Plugin/CMakeLists.txt.
if (DEFINED _paraview_build_plugin)
  add_subdirectory(Plugin "${CMAKE_CURRENT_BINARY_DIR}/Plugin")
  return ()
endif ()

cmake_minimum_required(VERSION 3.16)
# C as well as C++: ParaView's FindHDF5 runs a C try_compile.
project(DTIFibers VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()
# The plugin must be a shared library for ParaView to load it.
option(BUILD_SHARED_LIBS "Build shared libraries" ON)
option(BUILD_TESTING "Build the tests" ON)

find_package(ParaView 5.11 REQUIRED)
if (NOT PARAVIEW_USE_QT)
  message(STATUS "This ParaView has no Qt: the GUI tests are skipped at configure time.")
endif ()

include(GNUInstallDirs) # before paraview_plugin_build, which needs CMAKE_INSTALL_INCLUDEDIR
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")

# The numerical core, free of VTK (Eigen only).
add_subdirectory(Filters/Core)

paraview_plugin_scan(
  PLUGIN_FILES      "${CMAKE_CURRENT_SOURCE_DIR}/paraview.plugin"
  PROVIDES_PLUGINS  plugins
  ENABLE_BY_DEFAULT ON)

# paraview_plugin_build adds "${CMAKE_SOURCE_DIR}/<folder of paraview.plugin relative to
# CMAKE_SOURCE_DIR>": seen from the parent folder, that is this folder under its own name,
# which gets a build folder of its own instead of the top one.
get_filename_component(_dtifibers_parent "${CMAKE_CURRENT_SOURCE_DIR}" DIRECTORY)
set(_dtifibers_source_dir "${CMAKE_SOURCE_DIR}")
set(CMAKE_SOURCE_DIR "${_dtifibers_parent}")
paraview_plugin_build(
  RUNTIME_DESTINATION   "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION   "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY  "${PARAVIEW_PLUGIN_SUBDIR}"
  PLUGINS_FILE_NAME     "dtifibers.plugins.xml"
  PLUGINS               ${plugins})
set(CMAKE_SOURCE_DIR "${_dtifibers_source_dir}")

if (BUILD_TESTING)
  enable_testing()
  add_subdirectory(Testing)
endif ()

# Scripts (scripts/demo.sh) and tests find the built plugin through this file.
file(GENERATE OUTPUT "${CMAKE_BINARY_DIR}/DTIFibersPluginPath.txt"
  CONTENT "$<TARGET_FILE:DTIFibers>")
