#pragma once
// Small helpers shared by the CUDA translation units: error checks and host <-> device copies.
#include <cuda_runtime.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace toughness::cuda_util {

inline void check(cudaError_t err, const char* what) {
  if (err != cudaSuccess) throw std::runtime_error(std::string("CUDA: ") + what + ": " + cudaGetErrorString(err));
}

/// A device copy of v (at least one element allocated); the caller frees it.
template <class T>
T* upload(const std::vector<T>& v) {
  T* d = nullptr;
  check(cudaMalloc(&d, sizeof(T) * (v.empty() ? 1 : v.size())), "cudaMalloc");
  if (!v.empty()) {
    const cudaError_t err = cudaMemcpy(d, v.data(), sizeof(T) * v.size(), cudaMemcpyHostToDevice);
    if (err != cudaSuccess) cudaFree(d);
    check(err, "cudaMemcpy");
  }
  return d;
}

template <class T>
std::vector<T> download(const T* d, std::size_t n) {
  std::vector<T> v(n);
  if (n) check(cudaMemcpy(v.data(), d, sizeof(T) * n, cudaMemcpyDeviceToHost), "cudaMemcpy");
  return v;
}

inline bool device_available() {
  int count = 0;
  return cudaGetDeviceCount(&count) == cudaSuccess && count > 0;
}

}  // namespace toughness::cuda_util
