#include "fracture.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "brick_mortar/assembly.hpp"
#include "brick_mortar/homogenize.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"
#include "brick_mortar/linear_system.hpp"
#include "brick_case.hpp"
#include "brick_mortar/laws/bilinear_cohesive.hpp"
#include "brick_mortar/laws/epp_shear.hpp"
#include "brick_mortar/laws/exponential_cohesive.hpp"
#include "brick_mortar/load_ramp.hpp"
#include "specimens/kfield.hpp"
#include "specimens/sent.hpp"

namespace toughness::studies {

using nlohmann::json;
namespace bm = toughness::brick_mortar;

namespace {

struct Solve {
  CaseSpecimen specimen;
  bm::LinearSolution solution;
  std::vector<double> interface_energy;  ///< per lattice interface (0 where cut)
  double reaction = 0.0;
  double seconds = 0.0;
};

Solve solve(const BrickCase& c, double crack_length, const core::Exec& exec, bool keep_fields) {
  const auto t0 = std::chrono::steady_clock::now();
  Solve s;
  s.specimen = build_case_specimen(c, crack_length);
  const auto& lattice = s.specimen.base.lattice;
  const bm::MortarLaws<bm::LinearElasticMortar> laws{c.bed_elastic(), c.head_elastic()};
  const bm::BrickSystem<bm::LinearElasticMortar> system(lattice, laws, c.solver.gauss_points, s.specimen.thickness,
                                                         exec, c.brick_elasticity());
  const std::vector<double> reference(system.num_dofs(), 0.0);
  s.solution = bm::solve_linear(system.hessian(reference.data()), s.specimen.constraints());
  s.reaction = s.specimen.reaction(s.solution.reactions);
  if (keep_fields) {
    const auto e = system.linearized_interface_energies(s.solution.q.data());
    s.interface_energy.assign(lattice.interfaces.size(), 0.0);
    for (std::size_t k = 0; k < e.size(); ++k) s.interface_energy[static_cast<std::size_t>(system.lattice_interface(k))] = e[k];
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

std::string pointer_of(const BrickCase& c, const std::string& field) {
  if (field == "crack_length")
    return !c.crack_from_ratio ? "/specimen/crack_length"
                               : (c.specimen_type == "dcb" ? "/specimen/a_over_h" : "/specimen/a_over_w");
  if (field == "architecture") return "/material";
  return "/specimen/" + field;
}

/// The specimen checks of the case's type with its crack at `crack_length`; builds nothing.
std::vector<specimens::SpecimenProblem> check_specimen(const BrickCase& c, double crack_length) {
  if (c.specimen_type == "dcb") {
    auto p = c.dcb;
    p.crack_length = crack_length;
    return specimens::check_dcb(c.arch, p);
  }
  auto p = c.sent;
  p.crack_length = crack_length;
  return specimens::check_sent(c.arch, p);
}

}  // namespace

std::vector<CaseProblem> check_case(const json& parameters) {
  std::vector<CaseProblem> out;
  const BrickCase c = read_brick_case(parameters);
  if (const auto msg = c.arch.check(); !msg.empty()) out.push_back({"/material", "a valid architecture", msg});
  for (const auto& p : check_material_and_solver(c)) out.push_back({p.pointer, p.expected, p.found});
  if (!out.empty()) return out;
  const double a = requested_crack_length(c);
  for (const auto& p : check_specimen(c, a))
    out.push_back({pointer_of(c, p.field), "a specimen that fits the architecture", p.message});
  if (!out.empty() || c.solver.type != "linear") return out;
  // the crack-extension route cuts one more brick period
  for (const auto& p : check_specimen(c, a + c.arch.period()))
    if (p.field == "crack_length")
      out.push_back({pointer_of(c, p.field), "room to extend the crack by one brick period for the energy route",
                     p.message});
  return out;
}

std::vector<Column> lattice_fields(const bm::BrickLattice& lattice, const std::vector<double>& q,
                                   std::vector<Column> extra) {
  const auto& b = lattice.bricks;
  const auto& f = lattice.interfaces;
  Column u{"brick_u", "m", {}}, v{"brick_v", "m", {}}, th{"brick_theta", "rad", {}};
  for (std::size_t i = 0; i < b.size(); ++i) {
    u.values.push_back(q[3 * i]);
    v.values.push_back(q[3 * i + 1]);
    th.values.push_back(q[3 * i + 2]);
  }
  std::vector<double> kind(f.size()), intact(f.size());
  for (std::size_t k = 0; k < f.size(); ++k) {
    kind[k] = static_cast<double>(static_cast<int>(f.kind[k]));
    intact[k] = f.intact[k];
  }
  std::vector<Column> out{{"brick_x", "m", b.cx},          {"brick_y", "m", b.cy},          {"brick_length", "m", b.length},
                          {"brick_thickness", "m", b.thickness}, u, v, th,                {"interface_x0", "m", f.x0},
                          {"interface_y0", "m", f.y0},     {"interface_x1", "m", f.x1},     {"interface_y1", "m", f.y1},
                          {"interface_kind", "", kind},    {"interface_intact", "", intact}};
  for (auto& c : extra) out.push_back(std::move(c));
  return out;
}

double CaseSpecimen::reaction(const std::vector<double>& reactions) const {
  double P = 0.0;
  for (std::size_t i = 0; i < load.reaction_weights.size(); ++i)
    if (load.reaction_weights[i] != 0.0) P += load.reaction_weights[i] * reactions[i];
  return P;
}

double requested_crack_length(const BrickCase& c) {
  return c.specimen_type == "dcb" ? c.dcb.crack_length : c.sent.crack_length;
}

CaseSpecimen build_case_specimen(const BrickCase& c, double crack_length) {
  CaseSpecimen s;
  if (c.specimen_type == "dcb") {
    auto p = c.dcb;
    p.crack_length = crack_length;
    const auto d = specimens::build_dcb(c.arch, p);
    s.base = d.base;
    s.load = specimens::dcb_load_pattern(d, c.opening);
    s.thickness = p.thickness;
    s.arm_height = d.arm_height;
    s.geometry = {{"a_over_h", d.base.crack_length / d.arm_height}, {"length", p.length}, {"arm_height", d.arm_height}};
  } else {
    auto p = c.sent;
    p.crack_length = crack_length;
    s.base = specimens::build_sent(c.arch, p);
    s.load = specimens::sent_load_pattern(s.base, c.opening);
    s.thickness = p.thickness;
    s.geometry = {{"a_over_w", s.base.crack_length / p.width}, {"width", p.width}, {"height", s.base.lattice.height}};
  }
  return s;
}

ElasticComplianceSlope elastic_compliance_slope(const BrickCase& c, const core::Exec& exec) {
  const Solve s1 = solve(c, requested_crack_length(c), exec, false);
  const Solve s2 = solve(c, s1.specimen.base.crack_length + c.arch.period(), exec, false);
  const ElasticComplianceSlope e{s1.specimen.base.crack_length, s2.specimen.base.crack_length,
                                 c.opening / s1.reaction, c.opening / s2.reaction};
  if (!(e.a2 > e.a1)) throw std::runtime_error("crack extension cut no further interface");
  return e;
}

double anisotropic_g_per_k2(const BrickCase& c) {
  const bm::Homogenized h = bm::homogenize(c.arch, c.bed_elastic(), c.head_elastic(), c.brick_elasticity(), 2);
  specimens::PlaneCompliance S;
  S.a11 = h.a11;
  S.a22 = h.a22;
  S.a12 = h.a12;
  S.a66 = h.a66;
  S.a16 = h.a16;
  S.a26 = h.a26;
  return specimens::energy_release_rate_anisotropic(S, 1.0, 0.0);
}

CaseResult run_case(const json& parameters, const core::Exec& exec, bool store_fields) {
  const BrickCase c = read_brick_case(parameters);
  if (c.solver.type != "linear") return run_ramp_case(c, exec, store_fields);
  const Solve s1 = solve(c, requested_crack_length(c), exec, store_fields);
  const Solve s2 = solve(c, s1.specimen.base.crack_length + c.arch.period(), exec, false);

  const double B = s1.specimen.thickness, delta = c.opening;
  const double a1 = s1.specimen.base.crack_length, a2 = s2.specimen.base.crack_length, da = a2 - a1;
  if (!(da > 0.0)) throw std::runtime_error("crack extension cut no further interface");
  const double P1 = s1.reaction, P2 = s2.reaction;
  const double C1 = delta / P1, C2 = delta / P2;
  const double U1 = s1.solution.energy, U2 = s2.solution.energy;
  // Both routes estimate G at the midpoint a1 + da/2 and load-point displacement delta.
  const double G_energy = -(U2 - U1) / (B * da);
  const double P_mid = delta / (0.5 * (C1 + C2));
  const double G_compliance = P_mid * P_mid / (2.0 * B) * (C2 - C1) / da;
  const double a_mid = a1 + 0.5 * da;
  const auto& lattice = s1.specimen.base.lattice;

  CaseResult r;
  r.set("crack_length", a1, "m");
  for (const auto& [name, value] : s1.specimen.geometry) r.set(name, value, name.rfind("a_over_", 0) == 0 ? "1" : "m");
  r.set("crack_length_G", a_mid, "m");
  r.set("crack_advance", da, "m");
  r.set("thickness", B, "m");
  r.set("overlap", c.arch.overlap, "1");
  r.set("opening", delta, "m");
  r.set("reaction", P1, "N");
  r.set("compliance", C1, "m/N");
  r.set("strain_energy", U1, "J");
  r.set("G_energy", G_energy, "J/m^2");
  r.set("G_compliance", G_compliance, "J/m^2");
  r.set("n_bricks", static_cast<double>(lattice.bricks.size()), "1");
  r.set("n_interfaces", static_cast<double>(lattice.interfaces.count_intact()), "1");
  r.err = {{"crack_length", "m", {a_mid}}, {"G_energy", "J/m^2", {G_energy}}, {"G_compliance", "J/m^2", {G_compliance}}};
  if (c.specimen_type == "dcb") {
    // Third route for the DCB: beam theory with the architecture's homogenised modulus along the rows,
    // G_beam = 12 P^2 a^2 / (E1 B^2 h^3) (no root-rotation correction).
    const double E1 = bm::homogenize(c.arch, c.bed_elastic(), c.head_elastic(), c.brick_elasticity(), 2).E1;
    const double h = s1.specimen.arm_height;
    const double G_beam = 12.0 * P_mid * P_mid * a_mid * a_mid / (E1 * B * B * h * h * h);
    r.set("G_beam", G_beam, "J/m^2");
    r.set("E1_effective", E1, "Pa");
    r.err.push_back({"G_beam", "J/m^2", {G_beam}});
  }
  // Clapeyron: for a linear solve 2U = P delta; its residual checks reactions against energy.
  r.solver_stats = {{"type", "linear"},
                    {"free_dofs", s1.solution.free_dofs},
                    {"solve_seconds", {s1.seconds, s2.seconds}},
                    {"clapeyron_residual", std::abs(2.0 * U1 - P1 * delta) / (2.0 * U1)}};

  r.curves = {{"load_factor", "1", {0.0, 1.0}},
              {"load_point_displacement", "m", {0.0, delta}},
              {"reaction", "N", {0.0, P1}},
              {"strain_energy", "J", {0.0, U1}},
              {"crack_length", "m", {a1, a1}}};
  r.solves = {{"crack_length", "m", {a1, a2}},
              {"reaction", "N", {P1, P2}},
              {"compliance", "m/N", {C1, C2}},
              {"strain_energy", "J", {U1, U2}}};
  if (store_fields)
    r.fields = lattice_fields(lattice, s1.solution.q, {{"interface_energy", "J", s1.interface_energy}});
  return r;
}

}  // namespace toughness::studies
