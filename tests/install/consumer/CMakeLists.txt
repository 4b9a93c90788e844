# A project outside the toolkit that uses its installed libraries: find_package(toughness CONFIG).
cmake_minimum_required(VERSION 3.25)
project(toughness_consumer LANGUAGES C CXX)
find_package(toughness 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE toughness::specimens toughness::studies toughness::calibration)
