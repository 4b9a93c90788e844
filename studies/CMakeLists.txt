# The studies layer, one folder per part (ARCHITECTURE.md):
#   input/     errors with JSON pointers, quantities and units: what every input reader shares
#   analysis/  one case: its specimen built and solved, and the fracture routes (brick and PD adapters)
#   campaign/  manifests expanded into cases, the crash-safe result store and the case runner
#   pd/        the standalone peridynamic run (`toughness pd`): its input file and its results
#   output/    fields for other tools: XDMF documents that ParaView opens
add_library(toughness_studies STATIC
  input/diagnostics.cpp input/json_values.cpp input/schema.cpp input/units.cpp
  analysis/brick_case.cpp analysis/standard_spec.cpp analysis/specimen_spec.cpp analysis/case_size.cpp analysis/linear_fracture.cpp analysis/fracture.cpp
  analysis/ramp_case.cpp analysis/pd_case.cpp
  campaign/manifest.cpp campaign/h5.cpp campaign/result_store.cpp campaign/runner.cpp campaign/merge.cpp campaign/case_wire.cpp campaign/case_memory.cpp campaign/farm_launch.cpp campaign/provenance.cpp
  pd/pd_input.cpp pd/pd_run.cpp pd/sph_point_forces.cpp
  output/xdmf.cpp output/field_export.cpp
  ${PROJECT_BINARY_DIR}/generated/git_sha.cpp)
add_library(toughness::studies ALIAS toughness_studies)
add_dependencies(toughness_studies toughness_git_sha)
target_include_directories(toughness_studies PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                                $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/toughness/studies>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/toughness>)
target_link_libraries(toughness_studies PUBLIC toughness::specimens toughness::peridynamics toughness::sph nlohmann_json::nlohmann_json
                                               hdf5::hdf5)
toughness_warnings(toughness_studies)
# The MPI task farm (campaign/farm.hpp) when the build has MPI; TOUGHNESS_HAVE_MPI tells the CLI.
target_compile_definitions(toughness_studies PUBLIC TOUGHNESS_HAVE_MPI=${TOUGHNESS_HAVE_MPI})
# `"device": "cuda"` in a toughness pd input runs the device-resident loop of solvers/cuda.
if(TOUGHNESS_ENABLE_CUDA)
  target_compile_definitions(toughness_studies PUBLIC TOUGHNESS_HAVE_CUDA=1)
  target_link_libraries(toughness_studies PUBLIC toughness::cuda)
else()
  target_compile_definitions(toughness_studies PUBLIC TOUGHNESS_HAVE_CUDA=0)
endif()
if(TOUGHNESS_HAVE_MPI)
  target_sources(toughness_studies PRIVATE campaign/farm.cpp)
  target_link_libraries(toughness_studies PUBLIC MPI::MPI_C)
endif()
