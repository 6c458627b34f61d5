# The core's benchmarks: every Bench*.cxx here is one program (built, not run by ctest; the
# tables in docs/ come from them and from the pvpython scripts beside them, through
# scripts/benchmark.sh). They share the test fields and helpers of Testing/Cxx.
file(GLOB benchmarks CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Bench*.cxx")
foreach (source IN LISTS benchmarks)
  get_filename_component(name "${source}" NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE DTICore)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../Cxx")
endforeach ()
