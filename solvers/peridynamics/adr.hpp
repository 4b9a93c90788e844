#pragma once
// Adaptive dynamic relaxation (Kilic & Madenci 2010; docs/physics.md section 2) written once for the host
// (Simulation::run_adr) and the device (solvers/cuda/pd_device.cu): the per-point formulas are TOUGH_HD
// bodies and the load-step loop is a template over a backend that owns the state and its sums.
//
// A backend provides:
//   void prescribe(double lf)               prescribed displacements at load factor lf, their velocities 0
//   std::size_t forces(bool fracture)       internal forces of the current u; returns the bonds it broke
//   void residual(double lf, double& r2, double& s2)
//                                           F = f + lf b, zeroed on constrained components; r2 = |F|^2 over
//                                           the free components, s2 over all (the reactions carry the load)
//   void damping(double& num, double& den)  sums of adr_damping_terms over the free components
//   void update(bool first, double c)       v and u by adr_velocity on the free components; F becomes F_old
//   void record(History& h, double step, double lf)
//                                           the host's Simulation::record of the current state
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/exec.hpp"
#include "peridynamics/simulation.hpp"

namespace toughness::peridynamics {

/// Fictitious density of a point: density_scale times its Gershgorin stiffness bound (1 for an isolated
/// point).
TOUGH_HD inline double adr_fictitious_density(double bound, double density_scale) {
  return bound > 0.0 ? density_scale * bound : 1.0;
}

/// One free component's terms of the damping estimate (eq. 14): den += u^2 and, where v != 0, the local
/// stiffness u (-(F - F_old) / (lambda v)) u.
TOUGH_HD inline void adr_damping_terms(double u, double v, double F, double F_old, double lambda, double& num,
                                       double& den) {
  den += u * u;
  if (v != 0.0) num += u * (-(F - F_old) / (lambda * v)) * u;
}

/// The damping coefficient from the sums: 2 sqrt(num / den), at most 1.9; 0 where undefined.
inline double adr_damping(double num, double den) {
  return den > 0.0 && num > 0.0 ? std::min(2.0 * std::sqrt(num / den), 1.9) : 0.0;
}

/// The central-difference velocity of a free component (a unit pseudo-time step).
TOUGH_HD inline double adr_velocity(bool first, double c, double v, double F, double lambda) {
  return first ? 0.5 * F / lambda : ((2.0 - c) * v + 2.0 * F / lambda) / (2.0 + c);
}

/// The start of an ADR run on either backend: the host's refusals, the velocities set to zero, and the
/// fictitious density of every point (returned).
inline std::vector<double> start_adr(Simulation& sim, const AdrOptions& opt) {
  for (const auto& p : sim.prescribed())
    if (p.kind != PrescribedMotion::Kind::displacement)
      throw std::invalid_argument("ADR: prescribed motion '" + p.name +
                                  "' is a velocity; a quasi-static ramp needs displacements");
  if (opt.load_steps == 0) throw std::invalid_argument("ADR: load_steps must be at least 1");
  sim.v.fill(0.0);
  const auto& bound = sim.forces().stiffness_bound();
  std::vector<double> lambda(bound.size());
  for (std::size_t i = 0; i < bound.size(); ++i) lambda[i] = adr_fictitious_density(bound[i], opt.density_scale);
  return lambda;
}

/// The load-step loop: each step relaxed until |F| <= tolerance times the largest force the run has
/// carried and no bond broke for settle_iterations iterations, or max_iterations.
template <class Backend>
History adr_loop(Backend& run, const AdrOptions& opt, const Progress& progress) {
  History h;
  bool first = true;
  double carried = 0.0;  // the largest force norm of a converged state so far
  for (std::size_t step = 1; step <= opt.load_steps; ++step) {
    const double lf = static_cast<double>(step) / static_cast<double>(opt.load_steps);
    run.prescribe(lf);
    std::size_t it = 0, quiet = 0;
    double residual = 0.0, scale = 0.0;
    bool converged = false;
    while (it < opt.max_iterations) {
      quiet = run.forces(opt.fracture) > 0 ? 0 : quiet + 1;
      double r2 = 0.0, s2 = 0.0;
      run.residual(lf, r2, s2);
      residual = std::sqrt(r2);
      // relative to the largest force the run has carried: once a body has separated, the load it
      // carries falls to round-off, against which no residual converges
      scale = std::max(std::sqrt(s2), carried);
      if ((it > 0 && residual <= opt.tolerance * scale && quiet >= opt.settle_iterations) ||
          (scale == 0.0 && residual == 0.0)) {
        converged = true;
        break;
      }
      double c_damp = 0.0;
      if (!first) {
        double num = 0.0, den = 0.0;
        run.damping(num, den);
        c_damp = adr_damping(num, den);
      }
      run.update(first, c_damp);
      first = false;
      ++it;
    }
    carried = scale;
    if (!converged) run.forces(false);  // f of the final u
    run.record(h, static_cast<double>(step), lf);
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
