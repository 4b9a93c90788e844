# `cmake --install`: the program, the libraries with their public headers, the exported targets
# (find_package(toughness CONFIG): toughness::core, ::brick_mortar, ::peridynamics, ::specimens,
# ::studies, ::calibration), the report package, the examples and the docs; and a Debian package of it
# all through CPack (cpack -G DEB). Headers keep the folders their sources include them by:
#   include/toughness/solvers/{core,brick_mortar,peridynamics,sph}/ ("core/exec.hpp")
#   include/toughness/{specimens,calibration}/                     ("specimens/standard.hpp")
#   include/toughness/studies/{input,analysis,campaign,pd,output}/ ("campaign/h5.hpp")
#   include/toughness/toughness/build_info.hpp                     ("toughness/build_info.hpp")
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(TOUGHNESS_INSTALL_INCLUDE ${CMAKE_INSTALL_INCLUDEDIR}/toughness)
set(TOUGHNESS_INSTALL_CMAKE ${CMAKE_INSTALL_LIBDIR}/cmake/toughness)
set(TOUGHNESS_INSTALL_SHARE ${CMAKE_INSTALL_DATADIR}/toughness)

set(_libraries core brick_mortar peridynamics sph specimens studies calibration)
if(TOUGHNESS_ENABLE_CUDA)
  list(APPEND _libraries cuda)
endif()
set(_targets)
foreach(lib IN LISTS _libraries)
  set_target_properties(toughness_${lib} PROPERTIES EXPORT_NAME ${lib})
  list(APPEND _targets toughness_${lib})
endforeach()

install(TARGETS toughness RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${_targets} EXPORT toughnessTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(dir solvers specimens studies calibration)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${TOUGHNESS_INSTALL_INCLUDE}/${dir}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/generated/toughness/build_info.hpp DESTINATION ${TOUGHNESS_INSTALL_INCLUDE}/toughness)

install(EXPORT toughnessTargets NAMESPACE toughness:: DESTINATION ${TOUGHNESS_INSTALL_CMAKE})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/toughnessConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/toughnessConfig.cmake INSTALL_DESTINATION ${TOUGHNESS_INSTALL_CMAKE})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/toughnessConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/toughnessConfig.cmake ${PROJECT_BINARY_DIR}/toughnessConfigVersion.cmake
        DESTINATION ${TOUGHNESS_INSTALL_CMAKE})

# `toughness report` finds the package at <prefix>/share/toughness/reports (cli/report_command.cpp)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/reports/toughness_reports DESTINATION ${TOUGHNESS_INSTALL_SHARE}/reports
        PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples ${PROJECT_SOURCE_DIR}/docs DESTINATION ${TOUGHNESS_INSTALL_SHARE})
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/CITATION.cff
              ${PROJECT_SOURCE_DIR}/CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# The Debian package: the shared libraries' packages from dpkg-shlibdeps, the report's Python packages by
# name, the headers' packages as recommendations. For a package that runs on other machines, configure with -DTOUGHNESS_NATIVE_ARCH=OFF.
set(CPACK_PACKAGE_NAME toughness)
set(CPACK_PACKAGE_VENDOR "toughness developers")
set(CPACK_PACKAGE_CONTACT "toughness developers <toughness@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-matplotlib, python3-numpy, python3-h5py, python3-pandas")
# what a project building against the installed libraries needs (find_package(toughness))
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libeigen3-dev, libhdf5-dev, nlohmann-json3-dev, libnlopt-cxx-dev, libomp-dev")
include(CPack)
