#!/usr/bin/env bash
# Set up, build, and run the whole test suite (GoogleTest unit and verification tests, the CLI end to end
# and the report package through pytest), all registered with ctest. The convergence studies (label
# `convergence`, docs/verification.md) run at a reduced size; their full tables need the environment
# variables named there. Arguments go to ctest (`bash scripts/test.sh -L unit`). The fuzz target (label
# `fuzz`, docs/testing.md) needs clang and libraries built with the sanitizers, in their own folder
# build-fuzz; it runs when no arguments are given or when they name it (`bash scripts/test.sh -L fuzz`).
# Likewise the CUDA build (scripts/build-cuda.sh, label `cuda`) in build-cuda, where nvcc is on PATH.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
jobs=$(nproc 2>/dev/null || echo 2)
ctest --test-dir build --output-on-failure -j "$jobs" "$@"
# The CUDA build compiles and links wherever nvcc is (its tests skip without a GPU)
if [ $# -eq 0 ] || [[ " $* " == *cuda* ]]; then
  if command -v nvcc >/dev/null || [ -x /usr/local/cuda/bin/nvcc ]; then
    PATH=$PATH:/usr/local/cuda/bin bash scripts/build-cuda.sh
  else
    echo "test.sh: nvcc not on PATH: the CUDA build (scripts/build-cuda.sh) is not compiled"
  fi
fi
if [ $# -eq 0 ] || [[ " $* " == *fuzz* ]]; then
  launcher=()
  if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache); fi
  cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
    -DTOUGHNESS_FUZZ=ON -DTOUGHNESS_BUILD_TESTS=OFF -DTOUGHNESS_BUILD_BENCHMARKS=OFF -DTOUGHNESS_ENABLE_MPI=OFF \
    "${launcher[@]}"
  cmake --build build-fuzz -j "$jobs" --target fuzz_inputs
  ctest --test-dir build-fuzz --output-on-failure -L fuzz
fi
