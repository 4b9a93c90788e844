#include "peridynamics/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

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
  // a = (f + b) / rho on free components, 0 on prescribed ones. The body force density is constant in
  // time: assembled once.
  const Field3 body = body_force_density();
  auto accelerations = [&]() {
    const double inv_rho = 1.0 / rho_;
    for (int c = 0; c < 3; ++c) {
      double* A = a[c].data();
      const double* F = f[c].data();
      const double* b = body[c].data();
      const std::uint8_t* fixed = constrained_.data();
      core::forall(exec, n, [=](std::size_t i) {
        A[i] = fixed[3 * i + static_cast<std::size_t>(c)] ? 0.0 : (F[i] + b[i]) * inv_rho;
      });
    }
  };
  apply_prescribed_dynamic(time);
  model_.forces(exec, u, f, opt.fracture);
  accelerations();
  record(exec, h, time, 0.0);
  h.add("step", 0.0);
  const double dt = opt.dt, half = 0.5 * opt.dt;
  for (std::size_t step = 1; step <= opt.steps; ++step) {
    for (int c = 0; c < 3; ++c) {
      double* U = u[c].data();
      double* Vv = v[c].data();
      const double* A = a[c].data();
      core::forall(exec, n, [=](std::size_t i) {
        Vv[i] += half * A[i];
        U[i] += dt * Vv[i];
      });
    }
    time += dt;
    apply_prescribed_dynamic(time);
    model_.forces(exec, u, f, opt.fracture);
    accelerations();
    for (int c = 0; c < 3; ++c) {
      double* Vv = v[c].data();
      const double* A = a[c].data();
      const std::uint8_t* fixed = constrained_.data();
      core::forall(exec, n, [=](std::size_t i) {
        if (!fixed[3 * i + static_cast<std::size_t>(c)]) Vv[i] += half * A[i];
      });
    }
    if (step % every == 0 || step == opt.steps) {
      record(exec, h, time, 0.0);
      h.add("step", static_cast<double>(step));
      if (progress) progress(step, opt.steps, "");
    }
  }
  return h;
}

History Simulation::run_adr(const core::Exec& exec, const AdrOptions& opt, const Progress& progress) {
  for (const auto& p : prescribed_)
    if (p.kind != PrescribedMotion::Kind::displacement)
      throw std::invalid_argument("ADR: prescribed motion '" + p.name +
                                  "' is a velocity; a quasi-static ramp needs displacements");
  if (opt.load_steps == 0) throw std::invalid_argument("ADR: load_steps must be at least 1");
  const std::size_t n = model_.model().size();
  std::vector<double> lambda(n);
  const auto& bound = model_.stiffness_bound();
  for (std::size_t i = 0; i < n; ++i) lambda[i] = bound[i] > 0.0 ? opt.density_scale * bound[i] : 1.0;
  Field3 F(n), F_old(n);
  History h;
  v.fill(0.0);
  bool first = true;
  double carried = 0.0;  // the largest force norm of a converged state so far
  for (std::size_t step = 1; step <= opt.load_steps; ++step) {
    const double lf = static_cast<double>(step) / static_cast<double>(opt.load_steps);
    apply_prescribed_static(lf);
    std::size_t it = 0, quiet = 0;
    double residual = 0.0, scale = 0.0;
    bool converged = false;
    while (it < opt.max_iterations) {
      const std::size_t broke = model_.forces(exec, u, f, opt.fracture);
      quiet = broke > 0 ? 0 : quiet + 1;
      for (int c = 0; c < 3; ++c) F[c] = f[c];
      add_body_force(F, lf);
      // Residual over free components; scale includes the reactions, which carry the load.
      double r2 = 0.0, s2 = 0.0;
      for (int c = 0; c < 3; ++c)
        for (std::size_t i = 0; i < n; ++i) {
          const double x = F[c][i];
          s2 += x * x;
          if (constrained_[3 * i + static_cast<std::size_t>(c)])
            F[c][i] = 0.0;
          else
            r2 += x * x;
        }
      residual = std::sqrt(r2);
      // relative to the largest force the run has carried: once a body has separated, the load it
      // carries falls to round-off, against which no residual converges
      scale = std::max(std::sqrt(s2), carried);
      if (it > 0 && residual <= opt.tolerance * scale && quiet >= opt.settle_iterations) {
        converged = true;
        break;
      }
      if (scale == 0.0 && residual == 0.0) {
        converged = true;
        break;
      }
      // Damping from the local diagonal stiffness estimate (Kilic & Madenci 2010, eq. 14).
      double c_damp = 0.0;
      if (!first) {
        double num = 0.0, den = 0.0;
        for (int c = 0; c < 3; ++c)
          for (std::size_t i = 0; i < n; ++i) {
            if (constrained_[3 * i + static_cast<std::size_t>(c)]) continue;
            const double vi = v[c][i], ui = u[c][i];
            den += ui * ui;
            if (vi != 0.0) num += ui * (-(F[c][i] - F_old[c][i]) / (lambda[i] * vi)) * ui;
          }
        if (den > 0.0 && num > 0.0) c_damp = std::min(2.0 * std::sqrt(num / den), 1.9);
      }
      for (int c = 0; c < 3; ++c) {
        double* U = u[c].data();
        double* Vv = v[c].data();
        const double* Fc = F[c].data();
        const double* L = lambda.data();
        const std::uint8_t* fixed = constrained_.data();
        const bool start = first;
        core::forall(exec, n, [=](std::size_t i) {
          if (fixed[3 * i + static_cast<std::size_t>(c)]) return;
          Vv[i] = start ? 0.5 * Fc[i] / L[i] : ((2.0 - c_damp) * Vv[i] + 2.0 * Fc[i] / L[i]) / (2.0 + c_damp);
          U[i] += Vv[i];
        });
      }
      first = false;
      std::swap(F, F_old);
      ++it;
    }
    carried = scale;
    // f holds the forces of the final u when converged; refresh otherwise.
    if (!converged) model_.forces(exec, u, f, false);
    record(exec, h, static_cast<double>(step), lf);
    h.add("step", static_cast<double>(step));
    h.add("iterations", static_cast<double>(it));
    h.add("residual", residual);
    h.add("relative_residual", scale > 0.0 ? residual / scale : 0.0);
    h.add("converged", converged ? 1.0 : 0.0);
    if (progress)
      progress(step, opt.load_steps, std::to_string(it) + " iterations" + (converged ? "" : " (not converged)"));
  }
  return h;
}

}  // namespace toughness::peridynamics
