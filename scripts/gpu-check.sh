#!/usr/bin/env bash
# The GPU check, for a machine with an NVIDIA GPU (H100/H200, sm_90): builds the CUDA configuration,
# runs the CUDA tests (CPU against GPU: interface energies, PD forces, Verlet and ADR runs with fracture) and
# the program's device test, then the device benchmark, which prints one table: ns per bond visit on the
# host's HOST_THREADS (default 2) cores and on the GPU, the speed-up, and the achieved memory bandwidth
# as a fraction of the device's peak. About 5 minutes on an H100; GPU_CHECK_LARGE=1 adds a 10^7-point cube.
# Record what it prints in BENCHMARKS.md with the device named.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH=$PATH:/usr/local/cuda/bin
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader || echo "gpu-check: no nvidia-smi"
start=$(date +%s)
bash scripts/build-cuda.sh -DTOUGHNESS_BUILD_BENCHMARKS=ON
cmake --build build-cuda -j "$(nproc)" --target bench_pd_device
sizes=(40 100)
if [ -n "${GPU_CHECK_LARGE:-}" ]; then sizes+=(215); fi
./build-cuda/benchmarks/bench_pd_device "${sizes[@]}"
echo "gpu-check: $(( $(date +%s) - start )) s"
