# The `toughness` program: the top of the dependency chain (core <- solvers <- specimens <- studies <-
# calibration <- cli). One source file per subcommand (<name>_command.cpp, declared in commands.hpp);
# common.cpp and output_checks.cpp hold what they share.
add_executable(toughness
  main.cpp
  common.cpp
  output_checks.cpp
  run_command.cpp
  validate_command.cpp
  cases_command.cpp
  solve_command.cpp
  homogenize_command.cpp
  pd_command.cpp
  calibrate_command.cpp
  merge_command.cpp
  report_command.cpp
  export_command.cpp
  inspect_command.cpp
  version_command.cpp)
target_include_directories(toughness PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(toughness PRIVATE toughness::calibration toughness::studies CLI11::CLI11)
toughness_warnings(toughness)
set_target_properties(toughness PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
