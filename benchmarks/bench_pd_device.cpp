// GPU against CPU on the peridynamic Verlet loop (a build with -DTOUGHNESS_ENABLE_CUDA=ON): a 3D PMB cube
// of n^3 points (horizon 3 dx) runs the same steps on the host (HOST_THREADS threads, default 2) and on
// the device; prints one table row per size: ns per bond visit on each, the speed-up, and the device's
// achieved memory bandwidth as a fraction of its peak. The bandwidth counts what a step must move at
// least: per bond slot its neighbour index, stencil entry and state (7 bytes), per point its row offset,
// displacement, velocity, acceleration, force and body force and constraint flags (8 + 15 x 8 + 3 bytes);
// cached re-reads of neighbours' displacements are not counted, so the fraction is a lower bound.
// Usage: bench_pd_device [n ...] (default 40 100); STEPS (default 200).
#include <cuda_runtime.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "cuda/pd_device.hpp"
#include "cuda/pd_forces.hpp"
#include "peridynamics/model.hpp"

namespace pd = toughness::peridynamics;

namespace {

double seconds_of(const std::function<void()>& run) {
  const auto t0 = std::chrono::steady_clock::now();
  run();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double peak_bandwidth() {
  int clock_khz = 0, bus_bits = 0;
  cudaDeviceGetAttribute(&clock_khz, cudaDevAttrMemoryClockRate, 0);
  cudaDeviceGetAttribute(&bus_bits, cudaDevAttrGlobalMemoryBusWidth, 0);
  return 2.0 * clock_khz * 1e3 * bus_bits / 8.0;  // double data rate [B/s]
}

struct Row {
  int n;
  std::size_t points, slots;
  double host_ns, device_ns, fraction;
};

Row measure(int n, std::size_t steps, int host_threads) {
  pd::GridSpec s;
  s.dx = 1e-3;
  s.hi = {n * 1e-3, n * 1e-3, n * 1e-3};
  pd::PdModel a = pd::build_grid(s), b = a;
  const pd::PdLaw law = pd::PmbLaw::from_moduli(pd::Dimension::three, 70e9, a.delta, 1.0, 1.0);
  pd::ForceModel fa(a, law), fb(b, law);
  pd::Simulation host(fa, 2440.0, {}, {}, {}), dev(fb, 2440.0, {}, {}, {});
  for (std::size_t i = 0; i < a.size(); ++i) host.v.x[i] = dev.v.x[i] = 1e-3 * (static_cast<double>(i % 7) - 3.0);
  pd::VerletOptions opt;
  opt.dt = 0.5 * fa.stable_time_step(2440.0);
  opt.steps = steps;
  opt.output_every = steps;
  const double th = seconds_of([&] { host.run_verlet({toughness::core::Backend::host, host_threads}, opt); });
  const double td = seconds_of([&] { pd::cuda::run_verlet(dev, opt); });
  const auto slots = static_cast<double>(a.bond_slots());
  const double visits = slots * static_cast<double>(steps);
  const double bytes =
      (7.0 * slots + (8.0 + 15.0 * 8.0 + 3.0) * static_cast<double>(a.size())) * static_cast<double>(steps);
  return {n, a.size(), a.bond_slots(), 1e9 * th / visits, 1e9 * td / visits, bytes / td / peak_bandwidth()};
}

}  // namespace

int main(int argc, char** argv) {
  if (!pd::cuda::device_available()) {
    std::printf("bench_pd_device: no CUDA device\n");
    return 0;
  }
  cudaDeviceProp prop{};
  cudaGetDeviceProperties(&prop, 0);
  cudaFree(nullptr);  // the context is created here, not inside the first timing
  const std::size_t steps = std::getenv("STEPS") ? std::stoul(std::getenv("STEPS")) : 200;
  const int threads = std::getenv("HOST_THREADS") ? std::stoi(std::getenv("HOST_THREADS")) : 2;
  std::vector<int> sizes;
  for (int k = 1; k < argc; ++k) sizes.push_back(std::stoi(argv[k]));
  if (sizes.empty()) sizes = {40, 100};
  std::printf("device: %s, peak memory bandwidth %.0f GB/s; %zu Verlet steps, PMB 3D, horizon 3 dx, host %d threads\n",
              prop.name, peak_bandwidth() / 1e9, steps, threads);
  std::printf("| points | bond slots | host ns/visit | device ns/visit | speed-up | device bandwidth / peak |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (int n : sizes) {
    const Row r = measure(n, steps, threads);
    std::printf("| %zu | %zu | %.3f | %.4f | %.1f | %.2f |\n", r.points, r.slots, r.host_ns, r.device_ns,
                r.host_ns / r.device_ns, r.fraction);
  }
  return 0;
}
