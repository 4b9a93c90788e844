#pragma once
// What the CUDA loops share: a device array that frees itself, the launch shape, and fixed-tree block sums
// (the same inputs give the same sums, run after run).
#include <cuda_runtime.h>

#include <vector>

#include "cuda/cuda_util.hpp"

namespace toughness::cuda_util {

/// A device array that frees itself, with copies to and from a host vector.
template <class T>
struct DeviceVector {
  T* p = nullptr;
  std::size_t n = 0;
  explicit DeviceVector(const std::vector<T>& v) : p(upload(v)), n(v.size()) {}
  DeviceVector(const DeviceVector&) = delete;
  DeviceVector& operator=(const DeviceVector&) = delete;
  ~DeviceVector() { cudaFree(p); }
  void to_host(std::vector<T>& v) const { v = download(p, n); }
};

constexpr int kThreads = 128;
inline int blocks(std::size_t n) { return static_cast<int>((n + kThreads - 1) / kThreads); }

/// Tree sum of a and b over the block (blockDim.x == kThreads); thread 0 writes them to pa and pb at the
/// block's index. A fixed tree: the same inputs give the same sums.
__device__ inline void block_sums(double a, double b, double* pa, double* pb) {
  __shared__ double sa[kThreads], sb[kThreads];
  sa[threadIdx.x] = a;
  sb[threadIdx.x] = b;
  __syncthreads();
  for (int w = kThreads / 2; w > 0; w /= 2) {
    if (threadIdx.x < w) {
      sa[threadIdx.x] += sa[threadIdx.x + w];
      sb[threadIdx.x] += sb[threadIdx.x + w];
    }
    __syncthreads();
  }
  if (threadIdx.x == 0) {
    pa[blockIdx.x] = sa[0];
    pb[blockIdx.x] = sb[0];
  }
}

/// Sums the m partial sums of each of two arrays in one block, in a fixed order; writes them to out[0, 1].
/// Launch with <<<1, kThreads>>> (device_util.cu).
__global__ void finish_sums(int m, const double* pa, const double* pb, double* out);

/// Two sums over the blocks of one launch: each block writes its pair of partial sums (block_sums) to
/// a() and b(); total() adds them up on the device and brings the pair to the host.
class PairSums {
 public:
  explicit PairSums(std::size_t n)
      : nb_(blocks(n)),
        a_(std::vector<double>(static_cast<std::size_t>(nb_ ? nb_ : 1), 0.0)),
        b_(std::vector<double>(static_cast<std::size_t>(nb_ ? nb_ : 1), 0.0)),
        out_(std::vector<double>(2, 0.0)) {}
  double* a() const { return a_.p; }
  double* b() const { return b_.p; }
  void total(double& a, double& b) const {
    finish_sums<<<1, kThreads>>>(nb_, a_.p, b_.p, out_.p);
    check(cudaGetLastError(), "block sums");
    const std::vector<double> s = download(out_.p, 2);
    a = s[0];
    b = s[1];
  }

 private:
  int nb_;
  DeviceVector<double> a_, b_, out_;
};

}  // namespace toughness::cuda_util
