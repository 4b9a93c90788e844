add_executable(bench_brick_linear bench_brick_linear.cpp)
target_link_libraries(bench_brick_linear PRIVATE toughness::studies benchmark::benchmark)
toughness_warnings(bench_brick_linear)

add_executable(bench_brick_solvers bench_brick_solvers.cpp)
target_link_libraries(bench_brick_solvers PRIVATE toughness::specimens toughness::brick_mortar)
toughness_warnings(bench_brick_solvers)

add_executable(bench_pd_kernels bench_pd_kernels.cpp)
target_link_libraries(bench_pd_kernels PRIVATE toughness::peridynamics benchmark::benchmark)
toughness_warnings(bench_pd_kernels)

add_executable(bench_sph bench_sph.cpp)
target_link_libraries(bench_sph PRIVATE toughness::sph toughness::peridynamics)
toughness_warnings(bench_sph)

# GPU against CPU on the peridynamic Verlet loop (scripts/gpu-check.sh runs it)
if(TOUGHNESS_ENABLE_CUDA)
  add_executable(bench_pd_device bench_pd_device.cpp)
  target_link_libraries(bench_pd_device PRIVATE toughness::cuda)
  toughness_warnings(bench_pd_device)
endif()
