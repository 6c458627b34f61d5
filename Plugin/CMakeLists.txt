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

# The help that the Properties panel's "?" opens (DTIFibers.qch) is generated from the XML by
# ParaView 5.11's macros, which forget two file dependencies (ParaViewClient.cmake: the page
# generation DEPENDS on an undefined variable instead of the XML files, and the .qch only on a
# target): after the first build the help never picked up documentation changes.
set(dtifibers_help_dir "${CMAKE_CURRENT_BINARY_DIR}/paraview_help")
if (TARGET DTIFibers_qch)
  add_custom_command(OUTPUT "${dtifibers_help_dir}/DTIFibers_doc.xslt" APPEND
    DEPENDS ${server_manager_xml})
  add_custom_command(OUTPUT "${dtifibers_help_dir}/DTIFibers.qch" APPEND
    DEPENDS "${dtifibers_help_dir}/DTIFibers_doc.xslt")
  # For the test Docs.Help (Testing/CMakeLists.txt); the folder depends on the checkout's name.
  set_property(GLOBAL PROPERTY DTIFIBERS_HELP_QCH "${dtifibers_help_dir}/DTIFibers.qch")
endif ()
