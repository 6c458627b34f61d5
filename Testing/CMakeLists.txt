# The plugin's tests: C++ unit tests of the core, pvpython tests of the proxies, XML-driven GUI
# tests. Python and GUI tests render: run them under an X server (scripts/test uses Xvfb).
add_subdirectory(Cxx)
add_subdirectory(Benchmarks)

# The plugin as built (generator expressions: ctest gets the real path).
set(DTIFIBERS_PLUGIN_DIR "$<TARGET_FILE_DIR:DTIFibers>")
set(DTIFIBERS_PLUGIN "$<TARGET_FILE:DTIFibers>")
set(DTIFIBERS_TEST_OUTPUT "${CMAKE_BINARY_DIR}/Testing/Temporary")
file(MAKE_DIRECTORY "${DTIFIBERS_TEST_OUTPUT}")

# The property reference in docs/ is generated from Plugin/*.xml: it must be current, and every
# proxy and property must carry a documentation string.
add_test(NAME Docs.PropertyReference
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_SOURCE_DIR}/scripts/property_reference.py" --check)
# The compiled Qt help (Properties panel, "?" button) has a page per proxy with every property.
get_property(dtifibers_help_qch GLOBAL PROPERTY DTIFIBERS_HELP_QCH)
if (dtifibers_help_qch)
  add_test(NAME Docs.Help
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_SOURCE_DIR}/scripts/check_help.py"
      "${dtifibers_help_qch}")
endif ()

if (TARGET ParaView::pvpython)
  add_subdirectory(Python)
endif ()
if (PARAVIEW_USE_QT AND TARGET ParaView::paraview)
  add_subdirectory(XML)
endif ()
