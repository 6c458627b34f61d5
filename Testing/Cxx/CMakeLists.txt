# GoogleTest unit tests of the VTK-free core (every Test*.cxx here, one executable), and the
# benchmarks (every Bench*.cxx, one program each: built, not run by ctest; docs/ cites them).
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB core_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Test*.cxx")
list(SORT core_tests)
add_executable(DTICoreTests ${core_tests})
target_link_libraries(DTICoreTests PRIVATE DTICore GTest::gtest_main)
gtest_discover_tests(DTICoreTests TEST_PREFIX "Core." DISCOVERY_TIMEOUT 60)

file(GLOB benchmarks CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Bench*.cxx")
foreach (source IN LISTS benchmarks)
  get_filename_component(name "${source}" NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE DTICore)
endforeach ()
