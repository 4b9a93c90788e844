#!/usr/bin/env bash
# Configure and build the CUDA instantiations (solvers/cuda, sm_90 for H100/H200), their tests and the
# program with its `"device": "cuda"` paths into ./build-cuda, then run the CUDA tests and the program's
# device tests (toughness pd, and toughness solve with FIRE or Monte Carlo on the device): on a machine
# without a GPU they compile, link and skip (the program then refuses the device with one line). Needs nvcc on PATH (CUDA 12 or later). Used by test.sh and gpu-check.sh;
# arguments go to cmake's configure.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CUDA_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B build-cuda -DCMAKE_BUILD_TYPE=Release -DTOUGHNESS_ENABLE_CUDA=ON -DTOUGHNESS_BUILD_BENCHMARKS=OFF \
  "${launcher[@]}" "$@"
cmake --build build-cuda -j "$jobs" --target cuda_tests toughness
ctest --test-dir build-cuda --output-on-failure -L cuda
python=$(sed -n 's/^TOUGHNESS_PYTHON:[A-Z]*=//p' build-cuda/CMakeCache.txt)
TOUGHNESS_BIN=$PWD/build-cuda/toughness TOUGHNESS_SOURCE_DIR=$PWD PYTHONPATH=$PWD/reports \
  "${python:-python3}" -m pytest -q -p no:cacheprovider tests/integration/test_pd.py \
  tests/integration/test_solve_homogenize.py -k cuda
