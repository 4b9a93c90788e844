cmake_minimum_required(VERSION 3.25)
project(toughness VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Computational fracture mechanics of architected materials")

option(TOUGHNESS_ENABLE_CUDA "Compile the CUDA instantiations in solvers/cuda" OFF)
option(TOUGHNESS_BUILD_TESTS "Build the test suite" ON)
option(TOUGHNESS_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# The libFuzzer target for the input readers (tests/fuzz, ctest label `fuzz`): clang only; every library
# is then built with AddressSanitizer and UndefinedBehaviorSanitizer. scripts/test.sh builds it in build-fuzz.
option(TOUGHNESS_FUZZ "Build the libFuzzer target for the input readers (clang only)" OFF)
# The MPI task farm (`mpirun -np N toughness run`, studies/campaign/farm.hpp): on when an MPI library is
# found (Debian: libopenmpi-dev); without it the program runs on the threads of one process.
option(TOUGHNESS_ENABLE_MPI "Build the MPI task farm when an MPI library is found" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(ToughnessWarnings)
include(ToughnessPython)

include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
# Debian ships the C library's and the C++ library's configs both as NLoptConfig.cmake; the C++ one
# (target NLopt::nlopt_cxx, package libnlopt-cxx-dev) sits in the nlopt_cxx folder.
find_package(NLopt CONFIG QUIET PATHS ${CMAKE_SYSTEM_PREFIX_PATH}
             PATH_SUFFIXES lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx lib/cmake/nlopt_cxx NO_DEFAULT_PATH)
if(NOT TARGET NLopt::nlopt_cxx)
  message(FATAL_ERROR "NLopt C++ library not found (Debian: libnlopt-cxx-dev; run scripts/setup.sh)")
endif()

set(TOUGHNESS_HAVE_MPI 0)
if(TOUGHNESS_ENABLE_MPI)
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    set(TOUGHNESS_HAVE_MPI 1)
  else()
    message(STATUS "MPI not found: the task farm is not built (Debian: libopenmpi-dev)")
  endif()
endif()

if(TOUGHNESS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TOUGHNESS_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  # before the libraries, so that all of them are instrumented for coverage and checked by the sanitizers
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

set(TOUGHNESS_CUDA_VERSION "")
if(TOUGHNESS_ENABLE_CUDA)
  enable_language(CUDA)
  set(TOUGHNESS_CUDA_VERSION "${CMAKE_CUDA_COMPILER_VERSION}")
  set(CMAKE_CUDA_STANDARD 20)
  if(NOT CMAKE_CUDA_ARCHITECTURES)
    set(CMAKE_CUDA_ARCHITECTURES 90)
  endif()
endif()

# Provenance: the git sha is refreshed at build time, not only at configure time.
add_custom_target(toughness_git_sha
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/generated/git_sha.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/GitSha.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/git_sha.cpp
  COMMENT "Recording git sha")
configure_file(cmake/build_info.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/toughness/build_info.hpp @ONLY)

add_subdirectory(solvers)
add_subdirectory(specimens)
add_subdirectory(studies)
add_subdirectory(calibration)
add_subdirectory(cli)
include(ToughnessInstall)

if(TOUGHNESS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()

if(TOUGHNESS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(TOUGHNESS_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

find_program(CLANG_FORMAT_EXE NAMES clang-format clang-format-14)
if(CLANG_FORMAT_EXE)
  file(GLOB_RECURSE TOUGHNESS_FORMAT_SOURCES CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/solvers/*.[ch]pp ${CMAKE_CURRENT_SOURCE_DIR}/specimens/*.[ch]pp
       ${CMAKE_CURRENT_SOURCE_DIR}/studies/*.[ch]pp ${CMAKE_CURRENT_SOURCE_DIR}/calibration/*.[ch]pp ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.[ch]pp
       ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.[ch]pp ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/*.[ch]pp)
  add_custom_target(format COMMAND ${CLANG_FORMAT_EXE} -i ${TOUGHNESS_FORMAT_SOURCES}
                    COMMENT "clang-format on all sources")
endif()
