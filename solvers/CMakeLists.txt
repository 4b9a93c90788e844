add_library(toughness_core STATIC core/exec.cpp core/linear_solve.cpp core/cohesive_pairs.cpp core/sparse_cholesky.cpp core/block_cholesky.cpp core/trace.cpp)
add_library(toughness::core ALIAS toughness_core)
target_include_directories(toughness_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/toughness/solvers>)
target_compile_features(toughness_core PUBLIC cxx_std_20)
target_link_libraries(toughness_core PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen ${CMAKE_DL_LIBS})
# CHOLMOD (SuiteSparse) for the supernodal sparse Cholesky; optional, Eigen's simplicial one is the fallback.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY)
  message(STATUS "CHOLMOD: ${CHOLMOD_LIBRARY}")
  target_include_directories(toughness_core PRIVATE ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(toughness_core PRIVATE ${CHOLMOD_LIBRARY})
  target_compile_definitions(toughness_core PRIVATE TOUGHNESS_HAVE_CHOLMOD)
else()
  message(STATUS "CHOLMOD not found: sparse Cholesky uses Eigen's SimplicialLLT only")
endif()
toughness_warnings(toughness_core)

add_library(toughness_brick_mortar STATIC
  brick_mortar/lattice.cpp
  brick_mortar/assembly.cpp
  brick_mortar/load_ramp.cpp
  brick_mortar/homogenize.cpp)
add_library(toughness::brick_mortar ALIAS toughness_brick_mortar)
target_include_directories(toughness_brick_mortar PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(toughness_brick_mortar PUBLIC toughness::core)
toughness_warnings(toughness_brick_mortar)
# No floating-point contraction where the brick kernels are compiled (this library and the code that
# instantiates its templates): the device (--fmad=false) then rounds as the host does, so the brick
# gradient and the Monte Carlo moves agree bitwise (solvers/cuda/brick_device.hpp).
target_compile_options(toughness_brick_mortar PUBLIC $<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off>)

if(TOUGHNESS_ENABLE_CUDA)
  add_library(toughness_cuda STATIC cuda/device_util.cu cuda/brick_device.cu cuda/pd_forces.cu cuda/pd_device.cu)
  add_library(toughness::cuda ALIAS toughness_cuda)
  find_package(CUDAToolkit REQUIRED)
  target_link_libraries(toughness_cuda PUBLIC toughness::brick_mortar toughness::peridynamics CUDA::cudart)
  # No fused multiply-add: the device rounds as the host's peridynamic and brick kernels
  # (-ffp-contract=off), so forces, bond breaking, gradients and Monte Carlo moves agree bitwise; nor in
  # the host half of these files, whose copies of the shared bodies the linker may pick.
  target_compile_options(toughness_cuda PRIVATE
                         $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr --fmad=false -Xcompiler=-ffp-contract=off>)
endif()

add_library(toughness_peridynamics STATIC
  peridynamics/model.cpp
  peridynamics/forces.cpp
  peridynamics/simulation.cpp
  peridynamics/linear_stiffness.cpp)
add_library(toughness::peridynamics ALIAS toughness_peridynamics)
target_include_directories(toughness_peridynamics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(toughness_peridynamics PUBLIC toughness::core)
toughness_warnings(toughness_peridynamics)
# No floating-point contraction: the structured fast path and the per-point gather must round alike.
# No errno from sqrt, so that square roots vectorise.
target_compile_options(toughness_peridynamics PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off -fno-math-errno -fopenmp-simd>)
# The peridynamic kernels vectorise over points; the build machine's full vector width (AVX2/AVX-512)
# roughly doubles their speed over the x86-64 baseline (SSE2). Off for binaries that must run elsewhere.
option(TOUGHNESS_NATIVE_ARCH "Compile the peridynamic kernels for the build machine's CPU (-march=native)" ON)
if(TOUGHNESS_NATIVE_ARCH)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native TOUGHNESS_HAS_MARCH_NATIVE)
  if(TOUGHNESS_HAS_MARCH_NATIVE)
    target_compile_options(toughness_peridynamics PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-march=native -mprefer-vector-width=512>)
  endif()
endif()

# Smoothed particle hydrodynamics: the total-Lagrangian solid (sph/solid.hpp) on bodies of fixed families and
# the lecture's weakly compressible fluid (sph/fluid.hpp)
add_library(toughness_sph STATIC sph/body.cpp sph/solid.cpp sph/hourglass.cpp sph/fluid.cpp sph/linear_stiffness.cpp)
add_library(toughness::sph ALIAS toughness_sph)
target_include_directories(toughness_sph PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(toughness_sph PUBLIC toughness::core)
toughness_warnings(toughness_sph)

