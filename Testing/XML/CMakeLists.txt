# XML-driven GUI tests: the paraview client plays recorded Qt events with the plugin loaded and
# compares the render view with a baseline in Testing/Data/Baseline (looked at before commit).
set(gui_tests
  PhantomMeasures)
foreach (name IN LISTS gui_tests)
  add_test(NAME "GUI.${name}"
    COMMAND ParaView::paraview --dr
      "--plugin-search-paths=${DTIFIBERS_PLUGIN_DIR}" --plugins=DTIFibers
      "--test-directory=${DTIFIBERS_TEST_OUTPUT}"
      "--test-script=${CMAKE_CURRENT_SOURCE_DIR}/${name}.xml"
      "--test-baseline=${CMAKE_SOURCE_DIR}/Testing/Data/Baseline/GUI${name}.png"
      --test-threshold=10
      --exit)
  set_tests_properties("GUI.${name}" PROPERTIES TIMEOUT 300 RUN_SERIAL ON)
endforeach ()
