# GoogleTest unit tests of the VTK-free core (every Test*.cxx here, one executable). The core's
# benchmarks are in Testing/Benchmarks.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB core_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Test*.cxx")
list(SORT core_tests)
add_executable(DTICoreTests ${core_tests})
target_link_libraries(DTICoreTests PRIVATE DTICore GTest::gtest_main)
gtest_discover_tests(DTICoreTests TEST_PREFIX "Core." DISCOVERY_TIMEOUT 60)
