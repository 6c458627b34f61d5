# The DTIFibers plugin: its VTK modules (one per top-level folder) and the server-manager XML
# (one file per proxy, all of Plugin/*.xml).
file(GLOB server_manager_xml CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.xml")
list(SORT server_manager_xml)

paraview_add_plugin(DTIFibers
  REQUIRED_ON_SERVER
  REQUIRED_ON_CLIENT # the representation renders on the client too
  VERSION             "${PROJECT_VERSION}"
  MODULES             DTIFibers::Filters DTIFibers::Representations
  MODULE_FILES        "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/vtk.module"
                      "${CMAKE_CURRENT_SOURCE_DIR}/../Representations/vtk.module"
  SERVER_MANAGER_XML  ${server_manager_xml}
  # Menu icons (SVG, drawn for this plugin; Qt's svg image plugin ships with ParaView).
  UI_RESOURCES        "${CMAKE_CURRENT_SOURCE_DIR}/Icons/DTIFibers.qrc")
