add_library(toughness_studies STATIC
  diagnostics.cpp units.cpp manifest.cpp brick_case.cpp case_size.cpp linear_fracture.cpp fracture.cpp ramp_case.cpp pd_case.cpp h5.cpp result_store.cpp runner.cpp
  pd_input.cpp pd_run.cpp json_values.cpp
  ${PROJECT_BINARY_DIR}/generated/git_sha.cpp)
add_library(toughness::studies ALIAS toughness_studies)
add_dependencies(toughness_studies toughness_git_sha)
target_include_directories(toughness_studies PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(toughness_studies PUBLIC toughness::specimens toughness::peridynamics nlohmann_json::nlohmann_json hdf5::hdf5)
toughness_warnings(toughness_studies)

