// Device-resident loops for peridynamics (pd_device.hpp). Velocity Verlet mirrors Simulation::run_verlet
// step for step; ADR runs the host's adr_loop (adr.hpp) over a device backend. Only the loop bodies run as
// CUDA kernels.
#include <cuda_runtime.h>

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <variant>
#include <vector>

#include "cuda/cuda_util.hpp"
#include "cuda/device_util.cuh"
#include "cuda/pd_device.hpp"
#include "cuda/pd_point_kernels.cuh"
#include "peridynamics/adr.hpp"
#include "peridynamics/kernels.hpp"

namespace toughness::peridynamics::cuda {

namespace {

using cuda_util::check;

using cuda_util::blocks;
using cuda_util::DeviceVector;
using cuda_util::kThreads;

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

  /// Internal forces of the current u; adds the bond slots broken to *broke when not null.
  void forces(bool fracture, int* broke = nullptr) {
    const FamilyView fam{row_.p, neighbor_.p, bond_.p, broken_.p, stencil_.p, volume_.p, scale_.p, no_fail_.p};
    const DisplacementView uv{u_.x.p, u_.y.p, u_.z.p};
    const int n = static_cast<int>(n_), nb = blocks(n_);
    const bool three = m_.spatial_dim() == 3;
    const auto& law = sim_.force_model().law();
    if (const auto* pmb = std::get_if<PmbLaw>(&law)) {
      if (three)
        pmb_forces<3><<<nb, kThreads>>>(n, *pmb, fam, uv, lim2_.p, fracture, f_.x.p, f_.y.p, f_.z.p, broke);
      else
        pmb_forces<2><<<nb, kThreads>>>(n, *pmb, fam, uv, lim2_.p, fracture, f_.x.p, f_.y.p, f_.z.p, broke);
    } else {
      const LpsLaw& lps = std::get<LpsLaw>(law);
      const LpsPointView p{lps_m_->p, lps_bm_->p, lps_theta_->p, lps_a_->p};
      if (three) {
        lps_dilatation<3><<<nb, kThreads>>>(n, lps, fam, uv, p, lim2_.p, fracture, broke);
        lps_forces<3><<<nb, kThreads>>>(n, lps, fam, uv, p, f_.x.p, f_.y.p, f_.z.p);
      } else {
        lps_dilatation<2><<<nb, kThreads>>>(n, lps, fam, uv, p, lim2_.p, fracture, broke);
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

  /// The prescribed displacements at load factor lf, their velocities 0 (Simulation::apply_prescribed_static).
  void prescribe_static(double lf) {
    for (const auto& d : motions_) {
      const auto m = static_cast<int>(d->points.n);
      prescribe<<<blocks(d->points.n), kThreads>>>(m, d->points.p, d->values.p, lf, 0.0, u_[d->component],
                                                   v_[d->component]);
    }
  }

  std::size_t size() const { return n_; }
  const DeviceField& u() const { return u_; }
  const DeviceField& v() const { return v_; }
  const DeviceField& f() const { return f_; }
  const DeviceField& body() const { return b_; }
  const std::uint8_t* fixed() const { return fixed_.p; }

  /// Copies the state back into sim and the model. Bonds the device broke leave the host's fast-path
  /// tiles stale (they assume intact bonds, also for the records' energies): they are rebuilt then.
  void to_host() {
    check(cudaDeviceSynchronize(), "device loop");
    u_.to_host(sim_.u);
    v_.to_host(sim_.v);
    f_.to_host(sim_.f);
    const std::size_t before = broken_bonds(m_);
    broken_.to_host(m_.broken);
    if (broken_bonds(m_) != before) sim_.force_model().refresh();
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

// ------------------------------------------------------------------------------------------------ ADR

/// Three component arrays, passed to kernels by value.
struct Comps {
  double* c[3];
};
struct ConstComps {
  const double* c[3];
};

Comps comps(const DeviceField& f) { return {{f.x.p, f.y.p, f.z.p}}; }
ConstComps const_comps(const DeviceField& f) { return {{f.x.p, f.y.p, f.z.p}}; }

using cuda_util::block_sums;

/// F = f + lf b, zeroed where fixed; per block, the sums of F^2 over the free components (r2) and over all
/// (s2).
__global__ void adr_residual(int n, double lf, const std::uint8_t* fixed, ConstComps f, ConstComps b, Comps F,
                             double* part_r2, double* part_s2) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  double r2 = 0.0, s2 = 0.0;
  if (i < n)
    for (int c = 0; c < 3; ++c) {
      const double x = f.c[c][i] + lf * b.c[c][i];
      s2 += x * x;
      if (fixed[3 * i + c]) {
        F.c[c][i] = 0.0;
      } else {
        F.c[c][i] = x;
        r2 += x * x;
      }
    }
  block_sums(r2, s2, part_r2, part_s2);
}

__global__ void adr_damping_sums(int n, const std::uint8_t* fixed, ConstComps u, ConstComps v, ConstComps F,
                                 ConstComps F_old, const double* lambda, double* part_num, double* part_den) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  double num = 0.0, den = 0.0;
  if (i < n)
    for (int c = 0; c < 3; ++c)
      if (!fixed[3 * i + c]) adr_damping_terms(u.c[c][i], v.c[c][i], F.c[c][i], F_old.c[c][i], lambda[i], num, den);
  block_sums(num, den, part_num, part_den);
}

__global__ void adr_update(int n, bool first, double c_damp, const std::uint8_t* fixed, ConstComps F,
                           const double* lambda, Comps u, Comps v) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  for (int c = 0; c < 3; ++c) {
    if (fixed[3 * i + c]) continue;
    v.c[c][i] = adr_velocity(first, c_damp, v.c[c][i], F.c[c][i], lambda[i]);
    u.c[c][i] += v.c[c][i];
  }
}

/// adr.hpp's backend on the device: the DeviceRun's state, the fictitious densities and two force fields.
class DeviceAdr {
 public:
  DeviceAdr(Simulation& sim, PdModel& m, const std::vector<double>& lambda)
      : sim_(sim),
        run_(sim, m),
        n_(static_cast<int>(run_.size())),
        nb_(blocks(run_.size())),
        lambda_(lambda),
        F_(std::make_unique<DeviceField>(Field3(run_.size()))),
        F_old_(std::make_unique<DeviceField>(Field3(run_.size()))),
        sums_(run_.size()),
        broke_(std::vector<int>(1, 0)) {}

  void prescribe(double lf) { run_.prescribe_static(lf); }
  std::size_t forces(bool fracture) {
    check(cudaMemset(broke_.p, 0, sizeof(int)), "cudaMemset");
    run_.forces(fracture, broke_.p);
    std::vector<int> k;
    broke_.to_host(k);
    return static_cast<std::size_t>(k[0] / 2);  // each bond broke from both ends
  }
  void residual(double lf, double& r2, double& s2) {
    adr_residual<<<nb_, kThreads>>>(n_, lf, run_.fixed(), const_comps(run_.f()), const_comps(run_.body()), comps(*F_),
                                    sums_.a(), sums_.b());
    sum_parts(r2, s2);
  }
  void damping(double& num, double& den) {
    adr_damping_sums<<<nb_, kThreads>>>(n_, run_.fixed(), const_comps(run_.u()), const_comps(run_.v()),
                                        const_comps(*F_), const_comps(*F_old_), lambda_.p, sums_.a(), sums_.b());
    sum_parts(num, den);
  }
  void update(bool first, double c_damp) {
    adr_update<<<nb_, kThreads>>>(n_, first, c_damp, run_.fixed(), const_comps(*F_), lambda_.p, comps(run_.u()),
                                  comps(run_.v()));
    check(cudaGetLastError(), "ADR update");
    std::swap(F_, F_old_);
  }
  void record(History& h, double step, double lf) {
    run_.to_host();
    sim_.record(core::Exec{core::Backend::host, 0}, h, step, lf);
  }

 private:
  void sum_parts(double& a, double& b) {
    double sa = 0.0, sb = 0.0;
    sums_.total(sa, sb);
    a += sa;
    b += sb;
  }

  Simulation& sim_;
  DeviceRun run_;
  int n_, nb_;
  DeviceVector<double> lambda_;
  std::unique_ptr<DeviceField> F_, F_old_;
  cuda_util::PairSums sums_;
  DeviceVector<int> broke_;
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
  return h;
}

History run_adr(Simulation& sim, const AdrOptions& opt, const Progress& progress) {
  if (!cuda_util::device_available()) throw std::runtime_error("no CUDA device: run on the host (\"device\": \"cpu\")");
  const std::vector<double> lambda = start_adr(sim, opt);
  PdModel& m = sim.force_model().model();
  if (sim.f.size() != m.size()) sim.f = Field3(m.size());
  DeviceAdr run(sim, m, lambda);
  return adr_loop(run, opt, progress);
}

}  // namespace toughness::peridynamics::cuda
