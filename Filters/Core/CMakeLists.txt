# DTICore: the VTK-free numerical core (Eigen only), shared by the plugin's filters and tested on
# its own by Testing/Cxx. Static and position-independent so it links into the plugin module.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(DTICore STATIC
  DTITensor.cxx
  DTIEigenSystem.cxx
  DTIMeasures.cxx
  DTIPhantom.cxx)
target_include_directories(DTICore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(DTICore PUBLIC Eigen3::Eigen)
target_compile_features(DTICore PUBLIC cxx_std_17)
set_target_properties(DTICore PROPERTIES POSITION_INDEPENDENT_CODE ON)
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(DTICore PRIVATE -Wall -Wextra -Wpedantic)
endif ()
