add_library(toughness_specimens STATIC sent.cpp kfield.cpp handbook.cpp dcb.cpp standard_types.cpp geometry_load.cpp standard.cpp pd_standard.cpp sph_grid.cpp)
add_library(toughness::specimens ALIAS toughness_specimens)
target_include_directories(toughness_specimens PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/toughness>)
target_link_libraries(toughness_specimens PUBLIC toughness::brick_mortar toughness::peridynamics toughness::sph)
toughness_warnings(toughness_specimens)
