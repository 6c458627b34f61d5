# pvpython tests: each script loads the freshly built plugin (first argument) and asserts on
# numbers; scripts that render compare against Testing/Data/Baseline with --baseline-dir.
set(python_tests
  PhantomPatterns
  TensorMeasures
  BadInput)
foreach (name IN LISTS python_tests)
  add_test(NAME "Python.${name}"
    COMMAND ParaView::pvpython --dr "${CMAKE_CURRENT_SOURCE_DIR}/Test${name}.py"
      --plugin "${DTIFIBERS_PLUGIN}"
      --baseline-dir "${CMAKE_SOURCE_DIR}/Testing/Data/Baseline"
      --output-dir "${DTIFIBERS_TEST_OUTPUT}")
  set_tests_properties("Python.${name}" PROPERTIES
    TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}")
endforeach ()
