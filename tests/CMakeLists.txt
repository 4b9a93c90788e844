include(GoogleTest)

add_executable(unit_tests
  unit/test_manifest.cpp
  unit/test_case_size.cpp
  unit/test_result_store.cpp
  unit/test_case_wire.cpp
  unit/test_case_memory.cpp
  unit/test_interface_kernel.cpp
  unit/test_exec.cpp
  unit/test_parameter_space.cpp
  unit/test_cohesive_laws.cpp
  unit/test_low_rank_tangent.cpp
  unit/test_block_cholesky.cpp
  unit/test_cohesive_pairs.cpp)
target_link_libraries(unit_tests PRIVATE toughness::studies toughness::calibration GTest::gtest_main)
target_compile_definitions(unit_tests PRIVATE TOUGHNESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
toughness_warnings(unit_tests)
gtest_discover_tests(unit_tests TEST_PREFIX "unit." PROPERTIES LABELS unit)

add_executable(verification_tests verification/test_lattice_fracture.cpp verification/test_homogenize.cpp verification/test_brick_solvers.cpp verification/test_oriented_lattice.cpp verification/test_dcb.cpp
  verification/test_standard_specimens.cpp verification/test_pd_standard.cpp verification/test_sen4pb.cpp
  verification/test_sph_specimens.cpp)
target_link_libraries(verification_tests PRIVATE toughness::studies GTest::gtest_main)
toughness_warnings(verification_tests)
gtest_discover_tests(verification_tests TEST_PREFIX "verification." PROPERTIES LABELS verification)

add_executable(calibration_tests unit/test_calibration.cpp)
target_link_libraries(calibration_tests PRIVATE toughness::calibration GTest::gtest_main)
toughness_warnings(calibration_tests)
gtest_discover_tests(calibration_tests TEST_PREFIX "unit." PROPERTIES LABELS unit)

add_executable(specimen_tests unit/test_kfield.cpp unit/test_specimen_geometry.cpp)
target_link_libraries(specimen_tests PRIVATE toughness::specimens GTest::gtest_main)
toughness_warnings(specimen_tests)
gtest_discover_tests(specimen_tests TEST_PREFIX "unit." PROPERTIES LABELS unit)

add_executable(pd_unit_tests unit/test_pd_kernels.cpp)
target_link_libraries(pd_unit_tests PRIVATE toughness::peridynamics GTest::gtest_main)
toughness_warnings(pd_unit_tests)
gtest_discover_tests(pd_unit_tests TEST_PREFIX "unit." PROPERTIES LABELS unit)

add_executable(sph_tests unit/test_sph.cpp verification/test_sph_solid.cpp verification/test_sph_fluid.cpp)
target_link_libraries(sph_tests PRIVATE toughness::sph GTest::gtest_main)
toughness_warnings(sph_tests)
gtest_discover_tests(sph_tests TEST_PREFIX "sph." PROPERTIES LABELS "unit;verification")

add_executable(pd_verification_tests verification/test_peridynamics.cpp verification/test_pd_kfield.cpp
  verification/test_pd_handbook.cpp verification/test_pd_grid_stiffness.cpp)
target_link_libraries(pd_verification_tests PRIVATE toughness::peridynamics toughness::specimens GTest::gtest_main)
toughness_warnings(pd_verification_tests)
gtest_discover_tests(pd_verification_tests TEST_PREFIX "verification." PROPERTIES LABELS verification)

# CLI end to end and the report package, through pytest with the interpreter that has h5py/matplotlib.
add_test(NAME integration.cli
         COMMAND ${TOUGHNESS_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/integration)
set_tests_properties(integration.cli PROPERTIES LABELS integration
  ENVIRONMENT "TOUGHNESS_BIN=$<TARGET_FILE:toughness>;TOUGHNESS_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONPATH=${PROJECT_SOURCE_DIR}/reports")
add_test(NAME python.reports
         COMMAND ${TOUGHNESS_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(python.reports PROPERTIES LABELS python
  ENVIRONMENT "TOUGHNESS_BIN=$<TARGET_FILE:toughness>;TOUGHNESS_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONPATH=${PROJECT_SOURCE_DIR}/reports")

# Installed, the toolkit serves other projects and runs on its own: `cmake --install` under a fresh prefix
# with a consumer project built against it (find_package(toughness)), and the Debian package of CPack
# unpacked into a fresh root; each runs the quickstart campaign and its report from the install.
add_test(NAME install.consumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/install-consumer)
add_test(NAME install.debian_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_deb.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/install-deb)
set_tests_properties(install.consumer install.debian_package PROPERTIES LABELS install RESOURCE_LOCK build_install
  TIMEOUT 600 ENVIRONMENT "TOUGHNESS_PYTHON=${TOUGHNESS_PYTHON}")

# The project's clang-format style (.clang-format) holds for every C++ and CUDA source.
find_program(TOUGHNESS_CLANG_FORMAT clang-format)
if(TOUGHNESS_CLANG_FORMAT)
  file(GLOB_RECURSE toughness_sources CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/solvers/*.[ch]pp ${PROJECT_SOURCE_DIR}/solvers/*.cu ${PROJECT_SOURCE_DIR}/solvers/*.cuh
    ${PROJECT_SOURCE_DIR}/specimens/*.[ch]pp ${PROJECT_SOURCE_DIR}/studies/*.[ch]pp
    ${PROJECT_SOURCE_DIR}/calibration/*.[ch]pp ${PROJECT_SOURCE_DIR}/cli/*.[ch]pp
    ${PROJECT_SOURCE_DIR}/tests/*.[ch]pp ${PROJECT_SOURCE_DIR}/benchmarks/*.[ch]pp)
  add_test(NAME format.clang_format COMMAND ${TOUGHNESS_CLANG_FORMAT} --dry-run --Werror ${toughness_sources})
  set_tests_properties(format.clang_format PROPERTIES LABELS format)
else()
  message(STATUS "clang-format not found: no format check (scripts/setup.sh installs it)")
endif()

# Every example input (manifests, calibration files, cases, materials, PD inputs) validates: an example
# that a later change makes invalid fails here, not in a user's first command.
file(GLOB_RECURSE toughness_examples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*.json)
foreach(example ${toughness_examples})
  file(RELATIVE_PATH name ${PROJECT_SOURCE_DIR}/examples ${example})
  add_test(NAME examples.validate.${name} COMMAND $<TARGET_FILE:toughness> validate ${example})
  set_tests_properties(examples.validate.${name} PROPERTIES LABELS examples)
endforeach()

# The mutation suite: seeded mutants of every example input and damaged results files through the CLI
# (tests/mutation; a few minutes on two cores).
add_test(NAME mutation.inputs
         COMMAND ${TOUGHNESS_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/mutation)
set_tests_properties(mutation.inputs PROPERTIES LABELS mutation TIMEOUT 900
  ENVIRONMENT "TOUGHNESS_BIN=$<TARGET_FILE:toughness>;TOUGHNESS_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONPATH=${PROJECT_SOURCE_DIR}/reports")

if(TOUGHNESS_ENABLE_CUDA)
  add_executable(cuda_tests unit/test_cuda_kernels.cpp)
  target_link_libraries(cuda_tests PRIVATE toughness::cuda toughness::specimens GTest::gtest_main)
  gtest_discover_tests(cuda_tests TEST_PREFIX "cuda." PROPERTIES LABELS cuda)
endif()

# Convergence studies with a reduced default size (TOUGHNESS_CONVERGENCE_FULL=1 for the tables of
# docs/verification.md).
add_executable(brick_convergence_tests convergence/test_elastic_bricks.cpp convergence/test_kfield_size.cpp)
target_link_libraries(brick_convergence_tests PRIVATE toughness::studies GTest::gtest_main)
toughness_warnings(brick_convergence_tests)
gtest_discover_tests(brick_convergence_tests TEST_PREFIX "convergence." PROPERTIES LABELS convergence)
# The peridynamic convergence study (TOUGHNESS_PD_CONVERGENCE=full for the finest grids of
# docs/verification.md).
add_executable(pd_convergence_tests verification/pd_convergence_study.cpp)
target_link_libraries(pd_convergence_tests PRIVATE toughness::studies GTest::gtest_main)
toughness_warnings(pd_convergence_tests)
gtest_discover_tests(pd_convergence_tests TEST_PREFIX "convergence." PROPERTIES LABELS convergence TIMEOUT 3600)
