#include "analysis/linear_fracture.hpp"

#include <cmath>
#include <stdexcept>

#include "specimens/handbook.hpp"

namespace toughness::studies {

namespace sp = toughness::specimens;

LinearRoutes linear_routes(double B, double delta, const LinearSolve& s1, const LinearSolve& s2) {
  LinearRoutes g;
  g.B = B;
  g.delta = delta;
  g.a1 = s1.crack_length;
  g.a2 = s2.crack_length;
  g.da = g.a2 - g.a1;
  if (!(g.da > 0.0)) throw std::runtime_error("crack extension cut no further interface");
  g.P1 = s1.reaction;
  g.P2 = s2.reaction;
  g.C1 = delta / g.P1;
  g.C2 = delta / g.P2;
  g.U1 = s1.energy;
  g.U2 = s2.energy;
  g.G_energy = -(g.U2 - g.U1) / (B * g.da);
  g.P_mid = delta / (0.5 * (g.C1 + g.C2));
  g.G_compliance = g.P_mid * g.P_mid / (2.0 * B) * (g.C2 - g.C1) / g.da;
  g.a_mid = g.a1 + 0.5 * g.da;
  return g;
}

void record_routes(CaseResult& r, const LinearRoutes& g) {
  r.set("crack_length", g.a1, "m");
  r.set("crack_length_G", g.a_mid, "m");
  r.set("crack_advance", g.da, "m");
  r.set("thickness", g.B, "m");
  r.set("opening", g.delta, "m");
  r.set("reaction", g.P1, "N");
  r.set("compliance", g.C1, "m/N");
  r.set("strain_energy", g.U1, "J");
  r.set("G_energy", g.G_energy, "J/m^2");
  r.set("G_compliance", g.G_compliance, "J/m^2");
  r.err = {{"crack_length", "m", {g.a_mid}},
           {"G_energy", "J/m^2", {g.G_energy}},
           {"G_compliance", "J/m^2", {g.G_compliance}}};
  r.curves = {{"load_factor", "1", {0.0, 1.0}},
              {"load_point_displacement", "m", {0.0, g.delta}},
              {"reaction", "N", {0.0, g.P1}},
              {"strain_energy", "J", {0.0, g.U1}},
              {"crack_length", "m", {g.a1, g.a1}}};
}

double handbook_ki(const sp::StandardParameters& p, double a, double P) {
  auto at = p;
  at.crack_length = a;
  return P * sp::handbook_k_per_load(at, a);
}

void record_k_route(CaseResult& r, const sp::PlaneCompliance& S, double KI, double KII) {
  if (!std::isfinite(KI)) return;
  const double G_aniso = sp::energy_release_rate_anisotropic(S, KI, KII);
  r.set("K_applied", KI, "Pa m^0.5");
  r.set("G_anisotropic", G_aniso, "J/m^2");
  r.err.push_back({"G_anisotropic", "J/m^2", {G_aniso}});
}

void record_onset(CaseResult& r, const LinearRoutes& g, const LinearOnset& o, const sp::PlaneCompliance& S,
                  double applied_k) {
  // every separation, P and sqrt(G) scale with the load factor
  const double lambda = o.lambda, G_init = lambda * lambda * g.G_energy;
  r.set("lambda_init", lambda, "1");
  r.set("P_init", lambda * g.P1, "N");
  r.set("displacement_init", lambda * g.delta, "m");
  r.set("G_init", G_init, "J/m^2");
  r.set("K_init",
        std::isfinite(applied_k) ? lambda * applied_k
                                 : std::sqrt(G_init / sp::energy_release_rate_anisotropic(S, 1.0, 0.0)),
        "Pa m^0.5");
  r.set("first_failure_x", o.x, "m");
  r.set("first_failure_y", o.y, "m");
  r.set("onset_radius", o.radius, "m");
  r.set("onset_ratio_elsewhere", o.ratio_elsewhere, "1");
}

void record_tips(CaseResult& r, const std::vector<std::array<double, 2>>& tips) {
  if (tips.empty()) return;
  r.set("crack_tip_x", tips.back()[0], "m");
  r.set("crack_tip_y", tips.back()[1], "m");
  if (tips.size() > 1) {
    r.set("crack_tip_left_x", tips.front()[0], "m");
    r.set("crack_tip_left_y", tips.front()[1], "m");
  }
}

nlohmann::json linear_stats(const LinearRoutes& g) {
  return {{"type", "linear"}, {"clapeyron_residual", std::abs(2.0 * g.U1 - g.P1 * g.delta) / (2.0 * g.U1)}};
}

}  // namespace toughness::studies
