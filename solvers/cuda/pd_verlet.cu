// Device-resident velocity Verlet for peridynamics (pd_verlet.hpp). The loop mirrors
// Simulation::run_verlet step for step; only the loop bodies run as CUDA kernels.
#include <cuda_runtime.h>

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <variant>
#include <vector>

#include "cuda/cuda_util.hpp"
#include "cuda/pd_point_kernels.cuh"
#include "cuda/pd_verlet.hpp"
#include "peridynamics/kernels.hpp"

namespace toughness::peridynamics::cuda {

namespace {

using cuda_util::check;

/// A device array that frees itself, with copies to and from a host vector.
template <class T>
struct DeviceVector {
  T* p = nullptr;
  std::size_t n = 0;
  explicit DeviceVector(const std::vector<T>& v) : p(cuda_util::upload(v)), n(v.size()) {}
  DeviceVector(const DeviceVector&) = delete;
  DeviceVector& operator=(const DeviceVector&) = delete;
  ~DeviceVector() { cudaFree(p); }
  void to_host(std::vector<T>& v) const { v = cuda_util::download(p, n); }
};

struct DeviceField {
  DeviceVector<double> x, y, z;
  explicit DeviceField(const Field3& f) : x(f.x), y(f.y), z(f.z) {}
  double* operator[](int c) const { return c == 0 ? x.p : (c == 1 ? y.p : z.p); }
  void to_host(Field3& f) const {
    x.to_host(f.x);
    y.to_host(f.y);
    z.to_host(f.z);
  }
};

__global__ void kick_drift(int n, double half, double dt, double* u, double* v, const double* a) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) {
    v[i] += half * a[i];
    u[i] += dt * v[i];
  }
}

__global__ void prescribe(int m, const int* points, const double* values, double fu, double fv, double* u, double* v) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k < m) {
    u[points[k]] = values[k] * fu;
    v[points[k]] = values[k] * fv;
  }
}

__global__ void accelerate(int n, int c, double inv_rho, const std::uint8_t* fixed, const double* f, const double* b,
                           double* a) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) a[i] = fixed[3 * i + c] ? 0.0 : (f[i] + b[i]) * inv_rho;
}

__global__ void kick(int n, int c, double half, const std::uint8_t* fixed, double* v, const double* a) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n && !fixed[3 * i + c]) v[i] += half * a[i];
}

constexpr int kThreads = 128;
int blocks(std::size_t n) { return static_cast<int>((n + kThreads - 1) / kThreads); }

std::vector<double> component_values(const PrescribedMotion& p, int c) {
  std::vector<double> v(p.points.size());
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = p.value_of(k)[static_cast<std::size_t>(c)];
  return v;
}

/// One prescribed component of one motion on the device: its points and their values.
struct DeviceMotion {
  DeviceMotion(const PrescribedMotion& m, int c)
      : motion(&m), component(c), points(m.points), values(component_values(m, c)) {}
  const PrescribedMotion* motion;
  int component;
  DeviceVector<int> points;
  DeviceVector<double> values;
};

/// The model, its bonds and the state of one run on the device.
class DeviceRun {
 public:
  DeviceRun(Simulation& sim, PdModel& m)
      : sim_(sim),
        m_(m),
        n_(m.size()),
        row_(m.row),
        neighbor_(m.neighbor),
        bond_(m.bond),
        broken_(m.broken),
        stencil_(m.stencil),
        volume_(m.volume),
        scale_(m.scale),
        no_fail_(m.no_fail),
        lim2_(sim.force_model().break_limits()),
        fixed_(sim.constrained()),
        u_(sim.u),
        v_(sim.v),
        f_(sim.f),
        a_(Field3(n_)),
        b_(sim.body_force_density()) {
    const auto& law = sim.force_model().law();
    if (const auto* lps = std::get_if<LpsLaw>(&law)) {
      lps_m_ = std::make_unique<DeviceVector<double>>(sim.force_model().weighted_volumes());
      lps_bm_ = std::make_unique<DeviceVector<double>>(sim.force_model().bulk_factors());
      lps_theta_ = std::make_unique<DeviceVector<double>>(std::vector<double>(n_, 0.0));
      lps_a_ = std::make_unique<DeviceVector<double>>(std::vector<double>(n_, 0.0));
    }
    for (const auto& p : sim.prescribed())
      for (int c = 0; c < 3; ++c)
        if (p.active[static_cast<std::size_t>(c)] && !p.points.empty())
          motions_.push_back(std::make_unique<DeviceMotion>(p, c));
  }

  void prescribe_at(double t) {
    for (const auto& d : motions_) {
      const auto m = static_cast<int>(d->points.n);
      prescribe<<<blocks(d->points.n), kThreads>>>(m, d->points.p, d->values.p, d->motion->u_factor(t),
                                                   d->motion->v_factor(t), u_[d->component], v_[d->component]);
    }
  }

  void forces(bool fracture) {
    const FamilyView fam{row_.p, neighbor_.p, bond_.p, broken_.p, stencil_.p, volume_.p, scale_.p, no_fail_.p};
    const DisplacementView uv{u_.x.p, u_.y.p, u_.z.p};
    const int n = static_cast<int>(n_), nb = blocks(n_);
    const bool three = m_.spatial_dim() == 3;
    const auto& law = sim_.force_model().law();
    if (const auto* pmb = std::get_if<PmbLaw>(&law)) {
      if (three)
        pmb_forces<3><<<nb, kThreads>>>(n, *pmb, fam, uv, lim2_.p, fracture, f_.x.p, f_.y.p, f_.z.p);
      else
        pmb_forces<2><<<nb, kThreads>>>(n, *pmb, fam, uv, lim2_.p, fracture, f_.x.p, f_.y.p, f_.z.p);
    } else {
      const LpsLaw& lps = std::get<LpsLaw>(law);
      const LpsPointView p{lps_m_->p, lps_bm_->p, lps_theta_->p, lps_a_->p};
      if (three) {
        lps_dilatation<3><<<nb, kThreads>>>(n, lps, fam, uv, p, lim2_.p, fracture);
        lps_forces<3><<<nb, kThreads>>>(n, lps, fam, uv, p, f_.x.p, f_.y.p, f_.z.p);
      } else {
        lps_dilatation<2><<<nb, kThreads>>>(n, lps, fam, uv, p, lim2_.p, fracture);
        lps_forces<2><<<nb, kThreads>>>(n, lps, fam, uv, p, f_.x.p, f_.y.p, f_.z.p);
      }
    }
    check(cudaGetLastError(), "force kernel");
  }

  void accelerations() {
    const double inv_rho = 1.0 / sim_.density();
    for (int c = 0; c < 3; ++c)
      accelerate<<<blocks(n_), kThreads>>>(static_cast<int>(n_), c, inv_rho, fixed_.p, f_[c], b_[c], a_[c]);
  }

  void first_half(double half, double dt) {
    for (int c = 0; c < 3; ++c)
      kick_drift<<<blocks(n_), kThreads>>>(static_cast<int>(n_), half, dt, u_[c], v_[c], a_[c]);
  }

  void second_half(double half) {
    for (int c = 0; c < 3; ++c) kick<<<blocks(n_), kThreads>>>(static_cast<int>(n_), c, half, fixed_.p, v_[c], a_[c]);
  }

  /// Copies the state back into sim and the model.
  void to_host() {
    check(cudaDeviceSynchronize(), "Verlet step");
    u_.to_host(sim_.u);
    v_.to_host(sim_.v);
    f_.to_host(sim_.f);
    broken_.to_host(m_.broken);
  }

 private:
  Simulation& sim_;
  PdModel& m_;
  std::size_t n_;
  DeviceVector<std::int64_t> row_;
  DeviceVector<std::int32_t> neighbor_;
  DeviceVector<std::uint16_t> bond_;
  DeviceVector<std::uint8_t> broken_;
  DeviceVector<StencilBond> stencil_;
  DeviceVector<double> volume_, scale_;
  DeviceVector<std::uint8_t> no_fail_;
  DeviceVector<double> lim2_;
  DeviceVector<std::uint8_t> fixed_;
  DeviceField u_, v_, f_, a_, b_;
  std::unique_ptr<DeviceVector<double>> lps_m_, lps_bm_, lps_theta_, lps_a_;
  std::vector<std::unique_ptr<DeviceMotion>> motions_;
};

}  // namespace

History run_verlet(Simulation& sim, const VerletOptions& opt, const Progress& progress) {
  if (!cuda_util::device_available()) throw std::runtime_error("no CUDA device: run on the host (\"device\": \"cpu\")");
  if (!(opt.dt > 0.0)) throw std::invalid_argument("verlet: time step must be positive");
  PdModel& m = sim.force_model().model();
  const core::Exec host{core::Backend::host, 0};
  const std::size_t every = std::max<std::size_t>(1, opt.output_every);
  if (sim.f.size() != m.size()) sim.f = Field3(m.size());
  DeviceRun run(sim, m);
  History h;
  run.prescribe_at(sim.time);
  run.forces(opt.fracture);
  run.accelerations();
  run.to_host();
  sim.record(host, h, sim.time, 0.0);
  h.add("step", 0.0);
  const double dt = opt.dt, half = 0.5 * opt.dt;
  for (std::size_t step = 1; step <= opt.steps; ++step) {
    run.first_half(half, dt);
    sim.time += dt;
    run.prescribe_at(sim.time);
    run.forces(opt.fracture);
    run.accelerations();
    run.second_half(half);
    if (step % every == 0 || step == opt.steps) {
      run.to_host();
      sim.record(host, h, sim.time, 0.0);
      h.add("step", static_cast<double>(step));
      if (progress) progress(step, opt.steps, "");
    }
  }
  run.to_host();
  sim.force_model().refresh();  // the host's fast-path tiles from the bonds the device broke
  return h;
}

}  // namespace toughness::peridynamics::cuda
