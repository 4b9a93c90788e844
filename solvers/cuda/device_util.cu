// The one definition of device_util.cuh's kernels.
#include "cuda/device_util.cuh"

namespace toughness::cuda_util {

__global__ void finish_sums(int m, const double* pa, const double* pb, double* out) {
  double a = 0.0, b = 0.0;
  for (int k = threadIdx.x; k < m; k += kThreads) {
    a += pa[k];
    b += pb[k];
  }
  block_sums(a, b, out, out + 1);
}

}  // namespace toughness::cuda_util
