#pragma once
// The pinned SENT (W = 60 um) on a PMB grid, built by hand so that the surface correction can be switched
// on (the campaign cases have none), for test_pd_standard.cpp and the convergence study.
#include <cmath>

#include "core/linear_solve.hpp"
#include "peridynamics/linear_stiffness.hpp"
#include "specimens/handbook.hpp"
#include "specimens/pd_standard.hpp"

namespace toughness::test_support {

/// G_energy / G_handbook of the pinned SENT of height H, crack length a, grid spacing dx: the energy route
/// of studies/analysis/pd_case.cpp (each tip three cells further, fixed opening, K at the mean load and a + da/2).
inline double pd_sent_ratio(double H, double a, double dx, bool surface_correction) {
  const double W = 60e-6, opening = 50e-9, da = 3 * dx, E = 70e9, nu = 0.25;
  specimens::StandardParameters p;
  p.type = specimens::StandardType::sent;
  p.width = W;
  p.height = H;
  p.thickness = 1.0;
  p.pinned = true;
  double U[2], P[2];
  for (int k = 0; k < 2; ++k) {
    p.crack_length = a + k * da;
    specimens::PdGridOptions g;
    g.dx = dx;
    auto s = specimens::build_pd_standard(p, g);
    if (surface_correction) peridynamics::apply_pmb_surface_correction(s.model);
    specimens::StandardLoad load;
    load.opening = opening;
    const auto L = specimens::pd_standard_load_pattern(s, p, load);
    const auto law = peridynamics::PmbLaw::from_moduli(g.dim, E, s.model.delta, 1.0, 0.0);
    const auto sol = core::solve_linear(peridynamics::pmb_stiffness(s.model, law), {L.dofs, L.unit_values});
    U[k] = sol.energy;
    P[k] = 0.0;
    for (std::size_t i = 0; i < L.dofs.size(); ++i) P[k] += L.reaction_weights[i] * sol.reactions[i];
  }
  const double G = (U[0] - U[1]) / da;
  const double P_mid = 2.0 / (1.0 / P[0] + 1.0 / P[1]), a_mid = a + 0.5 * da;
  const double K = P_mid * std::sqrt(M_PI * a_mid) * specimens::sent_F(a_mid / W) / W;
  return G / (K * K * (1 - nu * nu) / E);
}

}  // namespace toughness::test_support
