# DTICore: the VTK-free numerical core (Eigen only), shared by the plugin's filters and tested on
# its own by Testing/Cxx. Every DTI*.cxx here belongs to it. Static and position-independent so
# that it links into the plugin's module.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# zlib (Debian zlib1g-dev): gzip-compressed NIfTI (.nii.gz) and deflated .trx zip entries.
find_package(ZLIB REQUIRED)

file(GLOB core_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/DTI*.cxx")
list(SORT core_sources)
add_library(DTICore STATIC ${core_sources})
target_include_directories(DTICore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(DTICore PUBLIC Eigen3::Eigen PRIVATE ZLIB::ZLIB)
target_compile_features(DTICore PUBLIC cxx_std_17)
set_target_properties(DTICore PROPERTIES POSITION_INDEPENDENT_CODE ON)
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(DTICore PRIVATE -Wall -Wextra -Wpedantic)
  # No FMA contraction anywhere but in the one file built for it (DTIEigenWarmStep.h): the
  # SSE2 and AVX2 steps must give the same bits, and GCC contracts by default in GNU mode.
  target_compile_options(DTICore PRIVATE -ffp-contract=off)
  if (CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
    set_source_files_properties("${CMAKE_CURRENT_SOURCE_DIR}/DTIEigenWarmStepFma.cxx"
      PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=fast")
    # The tensor fit's batched kernel (DTITensorFitLanes.h) is built for AVX2 + FMA only.
    set_source_files_properties("${CMAKE_CURRENT_SOURCE_DIR}/DTITensorFitLanesAvx2.cxx"
      PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=fast;-fno-math-errno")
  endif ()
endif ()
