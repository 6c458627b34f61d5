# pvpython tests: every Test*.py here is one ctest test. Each script loads the freshly built
# plugin (--plugin) and asserts on numbers; scripts that render compare against
# Testing/Data/Baseline (--baseline-dir) and write what they rendered to --output-dir.
file(GLOB python_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Test*.py")
list(SORT python_tests)
foreach (script IN LISTS python_tests)
  get_filename_component(name "${script}" NAME_WE)
  string(REGEX REPLACE "^Test" "" name "${name}")
  add_test(NAME "Python.${name}"
    COMMAND ParaView::pvpython --dr "${script}"
      --plugin "${DTIFIBERS_PLUGIN}"
      --baseline-dir "${CMAKE_SOURCE_DIR}/Testing/Data/Baseline"
      --output-dir "${DTIFIBERS_TEST_OUTPUT}")
  set_tests_properties("Python.${name}" PROPERTIES
    TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}")
endforeach ()
