# GoogleTest unit tests of the VTK-free core, and the benchmarks (built, not run by ctest).
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(DTICoreTests
  TestTensor.cxx
  TestEigenSystem.cxx
  TestMeasures.cxx
  TestPhantom.cxx)
target_link_libraries(DTICoreTests PRIVATE DTICore GTest::gtest_main)
gtest_discover_tests(DTICoreTests TEST_PREFIX "Core." DISCOVERY_TIMEOUT 60)

# Benchmarks print tables (docs/ cites their output); they are programs, not tests.
add_executable(BenchEigenSolvers BenchEigenSolvers.cxx)
target_link_libraries(BenchEigenSolvers PRIVATE DTICore)
