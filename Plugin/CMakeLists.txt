# The DTIFibers plugin: its VTK modules (one per top-level folder) and the server-manager XML.
paraview_add_plugin(DTIFibers
  REQUIRED_ON_SERVER
  VERSION       "${PROJECT_VERSION}"
  MODULES       DTIFibers::Filters
  MODULE_FILES  "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/vtk.module"
  SERVER_MANAGER_XML
    "${CMAKE_CURRENT_SOURCE_DIR}/DTIPhantom.xml"
    "${CMAKE_CURRENT_SOURCE_DIR}/DTITensorMeasures.xml")
