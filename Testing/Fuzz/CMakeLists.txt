# libFuzzer harness of the DTI NRRD reader: a CMake project of its own, off the main build, so
# that the plugin and CI keep building with the default compiler and never need clang.
#
#   cmake -S Testing/Fuzz -B build-fuzz -G Ninja -DCMAKE_C_COMPILER=clang-14 \
#     -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo
#   ninja -C build-fuzz
#   build-fuzz/FuzzNrrdReader -max_total_time=600 -rss_limit_mb=4096 \
#     build-fuzz/corpus Testing/Fuzz/corpus
#
# The reader's own sources (reader, geometry core, tensor orders) are compiled here with
# -fsanitize=fuzzer,address (coverage and ASan in our code); VTK and Teem are the installed
# libraries (ASan sees their memory through its allocator and interceptors only).
cmake_minimum_required(VERSION 3.16)
project(DTIFibersFuzz LANGUAGES C CXX)
if (NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "The fuzzer needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif ()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(ParaView 5.11 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_path(TEEM_INCLUDE_DIR teem/nrrd.h REQUIRED)
find_library(TEEM_LIBRARY NAMES teem REQUIRED)

set(root "${CMAKE_CURRENT_SOURCE_DIR}/../..")
# The export header that vtk_module_add_module would generate for the plugin's module.
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/DTIFibersFiltersModule.h"
  "#pragma once\n#define DTIFIBERSFILTERS_EXPORT\n")
add_executable(FuzzNrrdReader
  FuzzNrrdReader.cxx
  "${root}/Filters/vtkDTINrrdReader.cxx"
  "${root}/Filters/Core/DTINrrdGeometry.cxx"
  "${root}/Filters/Core/DTITensor.cxx")
target_include_directories(FuzzNrrdReader PRIVATE
  "${CMAKE_CURRENT_BINARY_DIR}" "${root}/Filters" "${root}/Filters/Core" "${TEEM_INCLUDE_DIR}")
target_compile_options(FuzzNrrdReader PRIVATE -fsanitize=fuzzer,address -fno-omit-frame-pointer)
target_link_options(FuzzNrrdReader PRIVATE -fsanitize=fuzzer,address)
target_link_libraries(FuzzNrrdReader PRIVATE
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel Eigen3::Eigen "${TEEM_LIBRARY}")
file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/corpus")

# The .trx reader of the core (VTK-free: zip directory, inflate, JSON header, entries), and the
# writer it round-trips through. Seeds: Testing/Fuzz/corpus/trx (make_trx_corpus.py).
#   build-fuzz/FuzzTrx -max_total_time=600 -rss_limit_mb=2048 build-fuzz/corpus-trx \
#     Testing/Fuzz/corpus/trx
find_package(ZLIB REQUIRED)
set(core "${root}/Filters/Core")
add_executable(FuzzTrx FuzzTrx.cxx "${core}/DTITrx.cxx" "${core}/DTITrxWrite.cxx"
  "${core}/DTITrxFiles.cxx" "${core}/DTIZip.cxx" "${core}/DTIJson.cxx" "${core}/DTITractogram.cxx"
  "${core}/DTIMemory.cxx"
  "${core}/DTIMappedFile.cxx" "${core}/DTIMemoryBudget.cxx")
target_include_directories(FuzzTrx PRIVATE "${core}")
target_compile_options(FuzzTrx PRIVATE -fsanitize=fuzzer,address -fno-omit-frame-pointer)
target_link_options(FuzzTrx PRIVATE -fsanitize=fuzzer,address)
target_link_libraries(FuzzTrx PRIVATE ZLIB::ZLIB)
file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/corpus-trx")

# The .tck/.tsf and .trk parsers of the core (VTK-free), with a write-and-parse-again round
# trip. Seeds: Testing/Fuzz/corpus/tck, Testing/Fuzz/corpus/trk (make_tractogram_corpus.py).
#   build-fuzz/FuzzTck -max_total_time=600 -rss_limit_mb=2048 build-fuzz/corpus-tck \
#     Testing/Fuzz/corpus/tck
foreach (format IN ITEMS Tck Trk)
  add_executable(Fuzz${format} Fuzz${format}.cxx
    "${core}/DTITck.cxx" "${core}/DTITckWrite.cxx" "${core}/DTITrk.cxx" "${core}/DTITrkWrite.cxx"
    "${core}/DTITractogram.cxx" "${core}/DTIMemory.cxx" "${core}/DTIMappedFile.cxx")
  target_include_directories(Fuzz${format} PRIVATE "${core}")
  target_compile_options(Fuzz${format} PRIVATE -fsanitize=fuzzer,address -fno-omit-frame-pointer)
  target_link_options(Fuzz${format} PRIVATE -fsanitize=fuzzer,address)
  target_link_libraries(Fuzz${format} PRIVATE Eigen3::Eigen)
  string(TOLOWER "${format}" lower)
  file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/corpus-${lower}")
endforeach ()

# The NIfTI-1 core (header, matrix, .nii mapping and .nii.gz inflation, layouts and their check
# against the values). Seeds: Testing/Fuzz/corpus/nifti (make_nifti_corpus.py).
#   build-fuzz/FuzzNifti -max_total_time=600 -rss_limit_mb=2048 build-fuzz/corpus-nifti \
#     Testing/Fuzz/corpus/nifti
add_executable(FuzzNifti FuzzNifti.cxx "${core}/DTINifti.cxx" "${core}/DTINiftiImage.cxx"
  "${core}/DTINiftiTensors.cxx" "${core}/DTITensor.cxx" "${core}/DTIMemory.cxx"
  "${core}/DTIMappedFile.cxx")
target_include_directories(FuzzNifti PRIVATE "${core}")
target_compile_options(FuzzNifti PRIVATE -fsanitize=fuzzer,address -fno-omit-frame-pointer)
target_link_options(FuzzNifti PRIVATE -fsanitize=fuzzer,address)
target_link_libraries(FuzzNifti PRIVATE Eigen3::Eigen ZLIB::ZLIB)
file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/corpus-nifti")
