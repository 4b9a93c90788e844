#include "peridynamics/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "peridynamics/adr.hpp"

namespace toughness::peridynamics {

namespace {
const char* kAxis[3] = {"x", "y", "z"};
bool ends_with(const std::string& s, const std::string& t) {
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}
}  // namespace

double PrescribedMotion::u_factor(double t) const {
  if (kind == Kind::displacement) return ramp_time > 0.0 ? std::min(t / ramp_time, 1.0) : 1.0;
  if (ramp_time > 0.0 && t < ramp_time) return t * t / (2.0 * ramp_time);
  return t - 0.5 * ramp_time;
}

double PrescribedMotion::v_factor(double t) const {
  if (kind == Kind::displacement) return ramp_time > 0.0 && t < ramp_time ? 1.0 / ramp_time : 0.0;
  return ramp_time > 0.0 ? std::min(t / ramp_time, 1.0) : 1.0;
}

void History::add(const std::string& name, double value) {
  auto it = columns_.find(name);
  if (it == columns_.end()) {
    names_.push_back(name);
    it = columns_.emplace(name, std::vector<double>{}).first;
  }
  it->second.push_back(value);
}

std::string History::unit(const std::string& n) const {
  if (n == "time") return "s";
  if (ends_with(n, "energy")) return "J";
  if (n.find("reaction_") != std::string::npos) return "N";
  if (n.find("displacement_") != std::string::npos || n == "crack_tip") return "m";
  if (n == "residual") return "N/m^3";
  return "";
}

Simulation::Simulation(PointForces& model, double density, std::vector<PrescribedMotion> prescribed,
                       std::vector<BodyForce> body_forces, Observers observers)
    : model_(model),
      rho_(density),
      prescribed_(std::move(prescribed)),
      body_(std::move(body_forces)),
      obs_(std::move(observers)) {
  if (!(density > 0.0)) throw std::invalid_argument("simulation: density must be positive");
  const std::size_t n = model_.model().size();
  u = Field3(n);
  v = Field3(n);
  f = Field3(n);
  constrained_.assign(3 * n, 0);
  for (const auto& p : prescribed_)
    for (auto i : p.points)
      for (int c = 0; c < 3; ++c)
        if (p.active[c]) constrained_[3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(c)] = 1;
  if (model_.model().spatial_dim() == 2)  // the z components of a 2D model are never free
    for (std::size_t i = 0; i < n; ++i) constrained_[3 * i + 2] = 1;
}

ForceModel& Simulation::force_model() {
  if (auto* pd = dynamic_cast<ForceModel*>(&model_)) return *pd;
  throw std::logic_error("simulation: this run's forces are not a peridynamic force model");
}

void Simulation::apply_prescribed_dynamic(double t) {
  for (const auto& p : prescribed_) {
    const double fu = p.u_factor(t), fv = p.v_factor(t);
    for (int c = 0; c < 3; ++c) {
      if (!p.active[c]) continue;
      for (std::size_t k = 0; k < p.points.size(); ++k) {
        const auto i = static_cast<std::size_t>(p.points[k]);
        u[c][i] = p.value_of(k)[c] * fu;
        v[c][i] = p.value_of(k)[c] * fv;
      }
    }
  }
}

void Simulation::apply_prescribed_static(double lf) {
  for (const auto& p : prescribed_)
    for (int c = 0; c < 3; ++c) {
      if (!p.active[c]) continue;
      for (std::size_t k = 0; k < p.points.size(); ++k) {
        const auto i = static_cast<std::size_t>(p.points[k]);
        u[c][i] = lf * p.value_of(k)[c];
        v[c][i] = 0.0;
      }
    }
}

void Simulation::add_body_force(Field3& F, double factor) const {
  for (const auto& b : body_)
    for (int c = 0; c < 3; ++c) {
      if (b.value[c] == 0.0) continue;
      if (b.points.empty())
        for (auto& x : F[c]) x += factor * b.value[c];
      else
        for (auto i : b.points) F[c][static_cast<std::size_t>(i)] += factor * b.value[c];
    }
}

Field3 Simulation::body_force_density() const {
  Field3 b(model_.model().size());
  add_body_force(b, 1.0);
  return b;
}

double Simulation::kinetic_energy(const core::Exec& exec) const {
  const auto& V = model_.model().volume;
  return core::reduce_sum(exec, V.size(), [&](std::size_t i) {
    return 0.5 * rho_ * V[i] * (v.x[i] * v.x[i] + v.y[i] * v.y[i] + v.z[i] * v.z[i]);
  });
}

void Simulation::record(const core::Exec& exec, History& h, double t, double lf) {
  const PdModel& m = model_.model();
  const int d = m.spatial_dim();
  h.add("time", t);
  h.add("load_factor", lf);
  const double ke = kinetic_energy(exec), se = model_.strain_energy(exec, u);
  h.add("kinetic_energy", ke);
  h.add("strain_energy", se);
  h.add("total_energy", ke + se);
  if (const double D = model_.dissipated_energy(); std::isfinite(D)) h.add("dissipated_energy", D);
  const std::vector<double> phi = damage(m);
  std::size_t damaged = 0;
  double max_phi = 0.0, tip = -std::numeric_limits<double>::infinity();
  const auto& dir = obs_.crack_direction;
  for (std::size_t i = 0; i < phi.size(); ++i) {
    if (phi[i] > 0.0) ++damaged;
    max_phi = std::max(max_phi, phi[i]);
    if (phi[i] >= obs_.crack_damage_threshold) tip = std::max(tip, dir[0] * m.x[i] + dir[1] * m.y[i] + dir[2] * m.z[i]);
  }
  h.add("broken_bonds", static_cast<double>(broken_bonds(m)));
  h.add("damaged_points", static_cast<double>(damaged));
  h.add("max_damage", max_phi);
  h.add("crack_tip", std::isfinite(tip) ? tip : std::nan(""));
  for (const auto& r : obs_.regions)
    for (int c = 0; c < d; ++c) {
      double R = 0.0, U = 0.0;
      for (auto i : r.points) {
        const auto k = static_cast<std::size_t>(i);
        R -= f[c][k] * m.volume[k];
        U += u[c][k];
      }
      h.add(r.name + "/reaction_" + kAxis[c], R);
      h.add(r.name + "/displacement_" + kAxis[c], r.points.empty() ? 0.0 : U / static_cast<double>(r.points.size()));
    }
}

History Simulation::run_verlet(const core::Exec& exec, const VerletOptions& opt, const Progress& progress) {
  if (!(opt.dt > 0.0)) throw std::invalid_argument("verlet: time step must be positive");
  const std::size_t n = model_.model().size();
  const std::size_t every = std::max<std::size_t>(1, opt.output_every);
  History h;
  Field3 a(n);
  // a = (f + b) / rho on free components, 0 on prescribed ones, then (kick) v += dt/2 a on the free ones;
  // one pass over the points for all three components. The body force density is constant in time:
  // assembled once.
  const Field3 body = body_force_density();
  double *ax = a.x.data(), *ay = a.y.data(), *az = a.z.data();
  const double *bx = body.x.data(), *by = body.y.data(), *bz = body.z.data();
  const std::uint8_t* fixed = constrained_.data();
  const double inv_rho = 1.0 / rho_, dt = opt.dt, half = 0.5 * opt.dt;
  auto accelerate = [&](bool kick) {  // the force model may have replaced f: its arrays are read here
    const double *fx = f.x.data(), *fy = f.y.data(), *fz = f.z.data();
    double *vx = v.x.data(), *vy = v.y.data(), *vz = v.z.data();
    core::forall(exec, n, [=](std::size_t i) {
      const std::uint8_t* fi = fixed + 3 * i;
      ax[i] = fi[0] ? 0.0 : (fx[i] + bx[i]) * inv_rho;
      ay[i] = fi[1] ? 0.0 : (fy[i] + by[i]) * inv_rho;
      az[i] = fi[2] ? 0.0 : (fz[i] + bz[i]) * inv_rho;
      if (!kick) return;
      if (!fi[0]) vx[i] += half * ax[i];
      if (!fi[1]) vy[i] += half * ay[i];
      if (!fi[2]) vz[i] += half * az[i];
    });
  };
  apply_prescribed_dynamic(time);
  model_.forces(exec, u, f, opt.fracture);
  accelerate(false);
  record(exec, h, time, 0.0);
  h.add("step", 0.0);
  for (std::size_t step = 1; step <= opt.steps; ++step) {
    double *ux = u.x.data(), *uy = u.y.data(), *uz = u.z.data();
    double *vx = v.x.data(), *vy = v.y.data(), *vz = v.z.data();
    core::forall(exec, n, [=](std::size_t i) {  // kick and drift, every component (prescribed ones are reset)
      vx[i] += half * ax[i];
      ux[i] += dt * vx[i];
      vy[i] += half * ay[i];
      uy[i] += dt * vy[i];
      vz[i] += half * az[i];
      uz[i] += dt * vz[i];
    });
    time += dt;
    apply_prescribed_dynamic(time);
    model_.forces(exec, u, f, opt.fracture);
    accelerate(true);
    if (step % every == 0 || step == opt.steps) {
      record(exec, h, time, 0.0);
      h.add("step", static_cast<double>(step));
      if (progress) progress(step, opt.steps, "");
    }
  }
  return h;
}

namespace {

/// The host's state of an ADR run (adr.hpp's backend): the simulation's u, v, f and two force fields.
class HostAdr {
 public:
  HostAdr(Simulation& sim, const core::Exec& exec, std::vector<double> lambda)
      : sim_(sim), exec_(exec), n_(sim.u.x.size()), lambda_(std::move(lambda)), F_(n_), F_old_(n_) {}
  void prescribe(double lf) { sim_.apply_prescribed_static(lf); }
  std::size_t forces(bool fracture) { return sim_.forces().forces(exec_, sim_.u, sim_.f, fracture); }
  void residual(double lf, double& r2, double& s2) {
    for (int c = 0; c < 3; ++c) F_[c] = sim_.f[c];
    sim_.add_body_force(F_, lf);
    const auto& fixed = sim_.constrained();
    for (int c = 0; c < 3; ++c)
      for (std::size_t i = 0; i < n_; ++i) {
        const double x = F_[c][i];
        s2 += x * x;
        if (fixed[3 * i + static_cast<std::size_t>(c)])
          F_[c][i] = 0.0;
        else
          r2 += x * x;
      }
  }
  void damping(double& num, double& den) const {
    const auto& fixed = sim_.constrained();
    for (int c = 0; c < 3; ++c)
      for (std::size_t i = 0; i < n_; ++i)
        if (!fixed[3 * i + static_cast<std::size_t>(c)])
          adr_damping_terms(sim_.u[c][i], sim_.v[c][i], F_[c][i], F_old_[c][i], lambda_[i], num, den);
  }
  void update(bool first, double c_damp) {
    for (int c = 0; c < 3; ++c) {
      double* U = sim_.u[c].data();
      double* Vv = sim_.v[c].data();
      const double* Fc = F_[c].data();
      const double* L = lambda_.data();
      const std::uint8_t* fixed = sim_.constrained().data();
      core::forall(exec_, n_, [=](std::size_t i) {
        if (fixed[3 * i + static_cast<std::size_t>(c)]) return;
        Vv[i] = adr_velocity(first, c_damp, Vv[i], Fc[i], L[i]);
        U[i] += Vv[i];
      });
    }
    std::swap(F_, F_old_);
  }
  void record(History& h, double step, double lf) { sim_.record(exec_, h, step, lf); }

 private:
  Simulation& sim_;
  core::Exec exec_;
  std::size_t n_;
  std::vector<double> lambda_;
  Field3 F_, F_old_;
};

}  // namespace

History Simulation::run_adr(const core::Exec& exec, const AdrOptions& opt, const Progress& progress) {
  HostAdr run(*this, exec, start_adr(*this, opt));
  return adr_loop(run, opt, progress);
}

}  // namespace toughness::peridynamics
