#pragma once
// One loop body for CPU and GPU. A kernel is written once as a TOUGH_HD function (host and device);
// `forall` runs a loop over it with OpenMP on the host, the reference path that carries every test. The
// CUDA translation units (solvers/cuda/) call the same TOUGH_HD bodies from their own __global__ kernels;
// `forall` itself runs on the host whatever Exec::backend says; the device is entered through solvers/cuda.
//
// Reductions are blocked: the index range is cut into fixed chunks of kReduceChunk, each chunk is summed
// serially, and the chunk sums are added in chunk order. The result therefore depends on neither the
// thread count nor thread timing: it is bitwise identical for 1, 2 or 64 threads.
#include <cstddef>
#include <vector>

#if defined(__CUDACC__)
#define TOUGH_HD __host__ __device__
#else
#define TOUGH_HD
#endif

namespace toughness::core {

enum class Backend { host, cuda };

/// Where and how wide a loop runs. `threads == 0` means "all OpenMP threads".
struct Exec {
  Backend backend = Backend::host;
  int threads = 1;
};

/// Number of threads the host backend uses for `exec`.
int host_threads(const Exec& exec);

/// Threads available to this process (OpenMP's view, at least 1).
int available_threads();

inline constexpr std::size_t kReduceChunk = 2048;

template <class Body>
void forall(const Exec& exec, std::size_t n, Body&& body) {
  const int nt = host_threads(exec);
  if (nt <= 1 || n < 256) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  const auto count = static_cast<long long>(n);
#pragma omp parallel for schedule(static) num_threads(nt)
  for (long long i = 0; i < count; ++i) body(static_cast<std::size_t>(i));
}

/// Deterministic sum of body(i) over [0, n): independent of the thread count (see file comment).
template <class Body>
double reduce_sum(const Exec& exec, std::size_t n, Body&& body) {
  const std::size_t chunks = (n + kReduceChunk - 1) / kReduceChunk;
  if (chunks <= 1) {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) s += body(i);
    return s;
  }
  std::vector<double> partial(chunks, 0.0);
  forall(Exec{exec.backend, chunks < 4 ? 1 : exec.threads}, chunks, [&](std::size_t c) {
    const std::size_t begin = c * kReduceChunk;
    const std::size_t end = begin + kReduceChunk < n ? begin + kReduceChunk : n;
    double s = 0.0;
    for (std::size_t i = begin; i < end; ++i) s += body(i);
    partial[c] = s;
  });
  double total = 0.0;
  for (double p : partial) total += p;
  return total;
}

}  // namespace toughness::core
