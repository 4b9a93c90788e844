// The brick model on the GPU (brick_device.hpp): a device copy of a BrickSystem's arrays behind a
// BrickView, the host's per-interface, per-brick and per-particle bodies as kernels, and the host's loops
// (fire_loop, monte_carlo_loop) over device backends.
#include <cuda_runtime.h>

#include <memory>
#include <stdexcept>
#include <vector>

#include "brick_mortar/laws/bilinear_cohesive.hpp"
#include "brick_mortar/laws/epp_shear.hpp"
#include "brick_mortar/laws/exponential_cohesive.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"
#include "cuda/brick_device.hpp"
#include "cuda/device_util.cuh"

namespace toughness::brick_mortar::cuda {

namespace {

using cuda_util::blocks;
using cuda_util::check;
using cuda_util::DeviceVector;
using cuda_util::kThreads;

template <class Law>
__global__ void interface_energy_kernel(BrickView<Law> v, const double* q, double* e) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k < v.num_interfaces) e[k] = v.energy_of(k, q + 3 * v.a[k], q + 3 * v.b[k]);
}

/// Per interface: its gradient (6 values) and, per block, the sum of its energies.
template <class Law>
__global__ void interface_gradient_kernel(BrickView<Law> v, const double* q, double* per, double* part_e,
                                          double* part_zero) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  const double e = k < v.num_interfaces ? v.gradient_of(k, q, per + 6 * k) : 0.0;
  cuda_util::block_sums(e, 0.0, part_e, part_zero);
}

template <class Law>
__global__ void gather_kernel(BrickView<Law> v, const double* per, double* g) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < v.num_bricks) v.gather(i, per, g);
}

template <class Law>
__global__ void monte_carlo_kernel(BrickView<Law> v, const int* particles, int count, double* x, double* step,
                                   const std::uint8_t* fixed, MonteCarloSweep s) {
  const int m = blockIdx.x * blockDim.x + threadIdx.x;
  if (m < count) monte_carlo_moves(v, particles[m], x, step, fixed, s);
}

/// f . v and f . f per block.
__global__ void fire_power_kernel(int n, const double* g, const double* ism, const double* v, double* part_p,
                                  double* part_f2) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  double p = 0.0, f2 = 0.0;
  if (i < n) {
    const double f = core::FireDof::force(g[i], ism[i]);
    p = f * v[i];
    f2 = f * f;
  }
  cuda_util::block_sums(p, f2, part_p, part_f2);
}

__global__ void fire_back_kernel(int n, double dt, const double* ism, double* v, double* x) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) {
    core::FireDof::back(dt, v[i], ism[i], x[i]);
    v[i] = 0.0;
  }
}

/// The kick and, per block, v . v.
__global__ void fire_kick_kernel(int n, double dt, const double* g, const double* ism, double* v, double* part_v2,
                                 double* part_zero) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  double v2 = 0.0;
  if (i < n) {
    core::FireDof::kick(dt, g[i], ism[i], v[i]);
    v2 = v[i] * v[i];
  }
  cuda_util::block_sums(v2, 0.0, part_v2, part_zero);
}

__global__ void fire_mix_kernel(int n, double alpha, double mix, const double* g, const double* ism, double* v) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) core::FireDof::mix(alpha, mix, g[i], ism[i], v[i]);
}

__global__ void fire_drift_kernel(int n, double dt, const double* v, const double* ism, double* x) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) core::FireDof::drift(dt, v[i], ism[i], x[i]);
}

void require_device() {
  if (!cuda_util::device_available())
    throw std::runtime_error("no CUDA device: run the brick model's minimisers on the host");
}

/// A BrickSystem's arrays on the device, the view over them, and the workspace of its gradient.
template <class Law>
class DeviceBrick {
 public:
  explicit DeviceBrick(const BrickSystem<Law>& sys)
      : view_(sys.view_with([this](const auto& v) { return keep(v); })),
        per_interface_(std::vector<double>(6 * sys.num_interfaces(), 0.0)),
        energy_sums_(sys.num_interfaces()) {}
  DeviceBrick(const DeviceBrick&) = delete;
  DeviceBrick& operator=(const DeviceBrick&) = delete;

  const BrickView<Law>& view() const { return view_; }

  /// The gradient at q into g (device arrays of num_dofs); the energy stays on the device until energy().
  void gradient(const double* q, double* g) {
    const auto ni = static_cast<std::size_t>(view_.num_interfaces);
    if (ni == 0 || view_.num_bricks == 0) {
      check(cudaMemset(g, 0, sizeof(double) * 3 * static_cast<std::size_t>(view_.num_bricks)), "cudaMemset");
      return;
    }
    interface_gradient_kernel<<<blocks(ni), kThreads>>>(view_, q, per_interface_.p, energy_sums_.a(), energy_sums_.b());
    gather_kernel<<<blocks(static_cast<std::size_t>(view_.num_bricks)), kThreads>>>(view_, per_interface_.p, g);
    check(cudaGetLastError(), "brick gradient");
  }
  /// The energy of the last gradient.
  double energy() const {
    double e = 0.0, zero = 0.0;
    if (view_.num_interfaces > 0) energy_sums_.total(e, zero);
    return e;
  }

 private:
  struct Free {
    void operator()(void* p) const { cudaFree(p); }
  };
  template <class T>
  const T* keep(const std::vector<T>& v) {
    arrays_.reserve(arrays_.size() + 1);  // (so that the push below cannot throw and leak d)
    T* d = cuda_util::upload(v);
    arrays_.emplace_back(d);
    return d;
  }

  // (declared before view_, which fills it; freed by their owners also when a later upload throws)
  std::vector<std::unique_ptr<void, Free>> arrays_;
  BrickView<Law> view_;
  DeviceVector<double> per_interface_;
  cuda_util::PairSums energy_sums_;
};

/// fire_loop's backend on the device: x, v, the gradient and the masses on the GPU.
template <class Law>
class DeviceFire {
 public:
  DeviceFire(const BrickSystem<Law>& sys, const std::vector<double>& x, const std::vector<double>& ism)
      : brick_(sys),
        n_(static_cast<int>(x.size())),
        x_(x),
        v_(std::vector<double>(x.size(), 0.0)),
        g_(std::vector<double>(x.size(), 0.0)),
        ism_(ism),
        sums_(x.size()) {}

  void gradient() { brick_.gradient(x_.p, g_.p); }
  double energy() const { return brick_.energy(); }
  const std::vector<double>& host_gradient() {
    g_.to_host(g_host_);
    return g_host_;
  }
  void power(double& p, double& f2) {
    if (n_ == 0) return;
    fire_power_kernel<<<nb(), kThreads>>>(n_, g_.p, ism_.p, v_.p, sums_.a(), sums_.b());
    sums_.total(p, f2);
  }
  void back(double dt) {
    if (n_ > 0) fire_back_kernel<<<nb(), kThreads>>>(n_, dt, ism_.p, v_.p, x_.p);
  }
  double kick(double dt) {
    if (n_ == 0) return 0.0;
    fire_kick_kernel<<<nb(), kThreads>>>(n_, dt, g_.p, ism_.p, v_.p, sums_.a(), sums_.b());
    double v2 = 0.0, zero = 0.0;
    sums_.total(v2, zero);
    return v2;
  }
  void mix(double alpha, double m) {
    if (n_ > 0) fire_mix_kernel<<<nb(), kThreads>>>(n_, alpha, m, g_.p, ism_.p, v_.p);
  }
  void drift(double dt) {
    if (n_ > 0) fire_drift_kernel<<<nb(), kThreads>>>(n_, dt, v_.p, ism_.p, x_.p);
  }
  void to_host(std::vector<double>& x) const {
    check(cudaDeviceSynchronize(), "FIRE");
    x_.to_host(x);
  }

 private:
  int nb() const { return blocks(static_cast<std::size_t>(n_)); }
  DeviceBrick<Law> brick_;
  int n_;
  DeviceVector<double> x_, v_, g_, ism_;
  cuda_util::PairSums sums_;
  std::vector<double> g_host_;
};

/// monte_carlo_loop's backend on the device: x, the step sizes and the colours' particles on the GPU.
template <class Law>
class DeviceMonteCarlo {
 public:
  DeviceMonteCarlo(const BrickSystem<Law>& sys, const MonteCarloPlan& plan, const core::FixedDofs& fx,
                   const std::vector<double>& x)
      : brick_(sys),
        plan_(plan),
        x_(x),
        g_(std::vector<double>(x.size(), 0.0)),
        step_(plan.step),
        fixed_(fx.fixed),
        particles_(plan.particles) {}

  double gradient(std::vector<double>& g) {
    brick_.gradient(x_.p, g_.p);
    g_.to_host(g);
    return brick_.energy();
  }
  void move_colour(int c, const MonteCarloSweep& s) {
    const int begin = plan_.colour_offset[static_cast<std::size_t>(c)];
    const int count = plan_.colour_offset[static_cast<std::size_t>(c) + 1] - begin;
    if (count == 0) return;
    monte_carlo_kernel<<<blocks(static_cast<std::size_t>(count)), kThreads>>>(brick_.view(), particles_.p + begin,
                                                                              count, x_.p, step_.p, fixed_.p, s);
    check(cudaGetLastError(), "Monte Carlo moves");
  }
  void to_host(std::vector<double>& x) const {
    check(cudaDeviceSynchronize(), "Monte Carlo");
    x_.to_host(x);
  }

 private:
  DeviceBrick<Law> brick_;
  const MonteCarloPlan& plan_;
  DeviceVector<double> x_, g_, step_;
  DeviceVector<std::uint8_t> fixed_;
  DeviceVector<int> particles_;
};

}  // namespace

bool device_available() { return cuda_util::device_available(); }

template <class Law>
std::vector<double> interface_energies(const BrickSystem<Law>& sys, const std::vector<double>& q) {
  require_device();
  DeviceBrick<Law> brick(sys);
  const DeviceVector<double> dq(q);
  DeviceVector<double> e(std::vector<double>(sys.num_interfaces(), 0.0));
  if (sys.num_interfaces() > 0)
    interface_energy_kernel<<<blocks(sys.num_interfaces()), kThreads>>>(brick.view(), dq.p, e.p);
  check(cudaGetLastError(), "interface energies");
  std::vector<double> out;
  e.to_host(out);
  return out;
}

template <class Law>
double gradient(const BrickSystem<Law>& sys, const std::vector<double>& q, std::vector<double>& g) {
  require_device();
  DeviceBrick<Law> brick(sys);
  const DeviceVector<double> dq(q);
  DeviceVector<double> dg(std::vector<double>(q.size(), 0.0));
  brick.gradient(dq.p, dg.p);
  dg.to_host(g);
  return brick.energy();
}

template <class Law>
core::MinimizeStats fire(const BrickSystem<Law>& sys, const core::FixedDofs& fx, std::vector<double>& x,
                         const core::MinimizeOptions& opt, const core::FireOptions& fo) {
  require_device();
  DeviceFire<Law> be(sys, x, core::fire_inverse_sqrt_masses(sys, fx, x));
  const auto st = core::fire_loop(be, fx, opt, fo);
  be.to_host(x);
  return st;
}

template <class Law>
core::MinimizeStats monte_carlo(const BrickSystem<Law>& sys, const core::FixedDofs& fx, std::vector<double>& x,
                                const core::MinimizeOptions& opt, const MonteCarloOptions& mo) {
  require_device();
  const MonteCarloPlan plan = plan_monte_carlo(sys, fx, mo);
  DeviceMonteCarlo<Law> be(sys, plan, fx, x);
  const auto st = monte_carlo_loop(be, plan, sys.num_interfaces(), fx, opt, mo);
  be.to_host(x);
  return st;
}

DeviceMinimizers device_minimizers() {
  DeviceMinimizers d;
  d.active = true;
  d.linear = {&fire<LinearElasticMortar>, &monte_carlo<LinearElasticMortar>};
  d.bilinear = {&fire<BilinearCohesiveMortar>, &monte_carlo<BilinearCohesiveMortar>};
  d.exponential = {&fire<ExponentialCohesiveMortar>, &monte_carlo<ExponentialCohesiveMortar>};
  d.epp_shear = {&fire<EppShearMortar>, &monte_carlo<EppShearMortar>};
  return d;
}

#define TOUGHNESS_BRICK_DEVICE(Law)                                                                               \
  template std::vector<double> interface_energies(const BrickSystem<Law>&, const std::vector<double>&);           \
  template double gradient(const BrickSystem<Law>&, const std::vector<double>&, std::vector<double>&);            \
  template core::MinimizeStats fire(const BrickSystem<Law>&, const core::FixedDofs&, std::vector<double>&,        \
                                    const core::MinimizeOptions&, const core::FireOptions&);                      \
  template core::MinimizeStats monte_carlo(const BrickSystem<Law>&, const core::FixedDofs&, std::vector<double>&, \
                                           const core::MinimizeOptions&, const MonteCarloOptions&);
TOUGHNESS_BRICK_DEVICE(LinearElasticMortar)
TOUGHNESS_BRICK_DEVICE(BilinearCohesiveMortar)
TOUGHNESS_BRICK_DEVICE(ExponentialCohesiveMortar)
TOUGHNESS_BRICK_DEVICE(EppShearMortar)
#undef TOUGHNESS_BRICK_DEVICE

}  // namespace toughness::brick_mortar::cuda
