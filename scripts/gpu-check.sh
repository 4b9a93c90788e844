#!/usr/bin/env bash
# The GPU check, for a machine with an NVIDIA GPU (H100/H200, sm_90): builds the CUDA configuration,
# runs the CUDA tests (CPU against GPU: brick energies, gradients, FIRE and Monte Carlo; PD forces, Verlet
# and ADR runs with fracture) and the program's device test, then two benchmarks:
#  - the peridynamic one prints one table: ns per bond visit on the host's HOST_THREADS (default 2) cores
#    and on the GPU, the speed-up, and the achieved memory bandwidth as a fraction of the device's peak;
#  - the brick model's prints one row per minimiser on one cohesive SENT of BRICKS (default 30000) bricks,
#    from one start to Newton's energy + 1e-6 relative: Newton, FIRE and Monte Carlo on the host's cores,
#    FIRE and the seed's Monte Carlo on the GPU, each capped at BRICK_CAP (default 15) seconds.
# About 6 minutes on an H100; GPU_CHECK_LARGE=1 adds a 10^7-point cube.
# Record what it prints in BENCHMARKS.md with the device named.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH=$PATH:/usr/local/cuda/bin
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader || echo "gpu-check: no nvidia-smi"
start=$(date +%s)
bash scripts/build-cuda.sh -DTOUGHNESS_BUILD_BENCHMARKS=ON
cmake --build build-cuda -j "$(nproc)" --target bench_pd_device bench_brick_solvers
sizes=(40 100)
if [ -n "${GPU_CHECK_LARGE:-}" ]; then sizes+=(215); fi
./build-cuda/benchmarks/bench_pd_device "${sizes[@]}"
./build-cuda/benchmarks/bench_brick_solvers compare "${BRICKS:-30000}" --cap "${BRICK_CAP:-15}"
echo "gpu-check: $(( $(date +%s) - start )) s"
