# The `toughness` program: the top of the dependency chain (core <- solvers <- specimens <- studies <-
# calibration <- cli).
add_executable(toughness main.cpp calibrate_command.cpp output_checks.cpp)
target_include_directories(toughness PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(toughness PRIVATE toughness::calibration toughness::studies CLI11::CLI11)
toughness_warnings(toughness)
set_target_properties(toughness PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
