# XML-driven GUI tests: every <Name>.xml here is played back by the paraview client with the
# plugin loaded, and the render view is compared with Testing/Data/Baseline/GUI<Name>.png
# (a baseline is committed only after someone looked at it).
file(GLOB gui_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.xml")
list(SORT gui_tests)
foreach (script IN LISTS gui_tests)
  get_filename_component(name "${script}" NAME_WE)
  add_test(NAME "GUI.${name}"
    COMMAND ParaView::paraview --dr
      "--plugin-search-paths=${DTIFIBERS_PLUGIN_DIR}" --plugins=DTIFibers
      "--test-directory=${DTIFIBERS_TEST_OUTPUT}"
      "--data-directory=${CMAKE_SOURCE_DIR}/Testing/Data" # $PARAVIEW_DATA_ROOT in the scripts
      "--test-script=${script}"
      "--test-baseline=${CMAKE_SOURCE_DIR}/Testing/Data/Baseline/GUI${name}.png"
      --test-threshold=10
      --exit)
  # One paraview client at a time: they share the X server and the settings folder.
  # A warning or error that the GUI would show in its Output Messages window fails the test:
  # the playback and the image alone did not notice OpenGL errors on every frame.
  # A <pqcompareview> in the script that fails only logs "Failed Image Test" and plays on.
  set_tests_properties("GUI.${name}" PROPERTIES TIMEOUT 600 RESOURCE_LOCK gui
    FAIL_REGULAR_EXPRESSION "WARN\\||ERR\\||Failed Image Test")
endforeach ()
