#include "analysis/pd_case.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <variant>

#include "analysis/linear_fracture.hpp"
#include "analysis/solver_spec.hpp"
#include "analysis/specimen_spec.hpp"
#include "core/cohesive_pairs.hpp"
#include "core/linear_solve.hpp"
#include "input/solver_names.hpp"
#include "peridynamics/laws/pmb.hpp"
#include "peridynamics/linear_stiffness.hpp"
#include "specimens/handbook.hpp"
#include "specimens/pd_standard.hpp"
#include "specimens/sph_grid.hpp"
#include "sph/linear_stiffness.hpp"

namespace toughness::studies {

using nlohmann::json;
namespace pd = toughness::peridynamics;
namespace sp = toughness::specimens;
namespace bm = toughness::brick_mortar;

namespace {

struct PdCase {
  bool sph = false;                  ///< "model": "sph": the grid's points are SPH particles
  std::string key = "peridynamics";  ///< the material's parameter object
  sp::SphOptions sph_options;
  sp::StandardParameters specimen;
  sp::PdGridOptions grid;
  bool dcb = false;  ///< a DCB, which has no peridynamic specimen (refused)
  double E = 0.0, G0 = 0.0, opening = 0.0, stress_intensity = 0.0;
  double cohesive_strength = 0.0;  ///< SPH: the cohesive pairs' strength sigma_c (0: none)
  bool crack_from_ratio = false;
  SolverType solver = SolverSpec{}.type;
  std::string solver_name;  ///< a solver type that is none of SolverType's (refused)
  ComputeDevice device = SolverSpec{}.device;
};

PdCase read_pd_case(const json& p) {
  PdCase c;
  c.sph = p.at("material").value("model", std::string()) == "sph";
  c.key = c.sph ? "sph" : "peridynamics";
  const json& m = p.at("material").at(c.key);
  c.E = m.at("youngs_modulus").get<double>();
  c.grid.dx = m.at("grid_spacing").get<double>();
  c.grid.dim =
      m.value("plane", std::string("strain")) == "stress" ? pd::Dimension::plane_stress : pd::Dimension::plane_strain;
  if (c.sph) {
    c.sph_options.poisson_ratio = m.value("poisson_ratio", c.sph_options.poisson_ratio);
    c.sph_options.smoothing_factor = m.value("smoothing_factor", c.sph_options.smoothing_factor);
    c.sph_options.hourglass = m.value("hourglass", c.sph_options.hourglass);
    c.grid.horizon_factor = 2.0 * c.sph_options.smoothing_factor;  // the families: the kernel's support
    c.grid.partial_volume = pd::PartialVolume::none;
    c.cohesive_strength = m.value("cohesive_strength", 0.0);
  }
  c.G0 = m.value("critical_energy_release_rate", 0.0);
  if (!c.sph) {
    c.grid.horizon_factor = m.value("horizon_factor", c.grid.horizon_factor);
    c.grid.partial_volume = enum_from<pd::PartialVolume>(m.value("partial_volume", name_of(c.grid.partial_volume)));
  }
  const SpecimenSpec spec = read_specimen_spec(p.at("specimen"));
  c.dcb = std::holds_alternative<DcbSpec>(spec);
  if (const auto* st = std::get_if<StandardSpec>(&spec)) {
    c.specimen = st->parameters;
    c.specimen.orientation = 0.0;  // an isotropic solid has none
    c.crack_from_ratio = st->crack_from_ratio;
    c.stress_intensity = st->stress_intensity;
  }
  c.opening = p.at("loading").at("opening").get<double>();
  const std::string solver = p.at("solver").value("type", name_of(c.solver));
  if (!parse_enum(solver, c.solver)) c.solver_name = solver;  // (the schema reports it)
  parse_enum(p.at("solver").value("device", name_of(c.device)), c.device);
  return c;
}

/// PMB's fixed Poisson's ratio, or the SPH solid's.
std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

double poisson(const PdCase& c) { return c.sph ? c.sph_options.poisson_ratio : pd::pmb_poisson_ratio(c.grid.dim); }

sp::PlaneCompliance isotropic(const PdCase& c) {
  return sp::PlaneCompliance::isotropic(c.E, poisson(c), c.grid.dim == pd::Dimension::plane_strain);
}

/// The energy route's crack advance: each tip moves by the same whole number of cells, the horizon rounded
/// up (m = 3: three cells), so the two solves put every tip at the same phase of the grid and the cut
/// bonds of the second crack are those of the first plus whole cells of bonds; the centre crack's two
/// tips both move, so its length grows by twice that.
double crack_advance(const PdCase& c) {
  const double per_tip = std::ceil(c.grid.horizon_factor - 1e-9) * c.grid.dx;
  return sp::standard_outline(c.specimen).interior_crack() ? 2.0 * per_tip : per_tip;
}

/// The least characteristic length l_ch = E' G0 / sigma_c^2 of a cohesive case, in grid spacings: below,
/// the cohesive zone is a pair or two and G_init means little (a K-field reads 0.95 G0 at 3.7 dx, 0.62 at
/// 1.9 dx and 0.31 at 0.93 dx; docs/verification.md).
constexpr double kMinCohesiveResolution = 4.0;

/// SPH fracture: the cohesive pairs need both G0 and the strength, a resolved cohesive zone, and a mode I
/// specimen (the pairs damage by the normal opening of the line ahead of the tip).
CaseProblem cohesive_problem(const PdCase& c) {
  const std::string base = "/material/sph/";
  if ((c.G0 > 0.0) != (c.cohesive_strength > 0.0))
    return {base + (c.G0 > 0.0 ? "cohesive_strength" : "critical_energy_release_rate"),
            "both critical_energy_release_rate and cohesive_strength (the cohesive pairs' work of separation and "
            "strength), or neither",
            std::string("only ") + (c.G0 > 0.0 ? "critical_energy_release_rate" : "cohesive_strength")};
  if (!(c.G0 > 0.0)) return {};
  const double E_plane = 1.0 / sp::energy_release_rate_anisotropic(isotropic(c), 1.0, 0.0);
  const double length = E_plane * c.G0 / (c.cohesive_strength * c.cohesive_strength);
  if (!(length >= kMinCohesiveResolution * c.grid.dx))
    return {base + "cohesive_strength",
            "a cohesive zone resolved by the grid: l_ch = E' G0 / sigma_c^2 at least " +
                format_number(kMinCohesiveResolution) + " grid spacings (a lower strength, or a finer grid)",
            "l_ch = " + format_number(length) + " m = " + format_number(length / c.grid.dx) + " dx"};
  if (c.specimen.phase_angle != 0.0)
    return {"/specimen/phase_angle",
            "0 for an SPH material with cohesive pairs (they damage by the normal opening of the line ahead of the "
            "tip: mode I)",
            format_number(c.specimen.phase_angle) + " rad"};
  return {};
}

struct PdSolve {
  sp::PdStandardSpecimen specimen;
  core::LoadPattern load;
  pd::PmbLaw law;
  core::LinearSolution solution;
  double reaction = 0.0, seconds = 0.0;
};

/// The small-displacement stiffness of the case's model on the specimen's grid.
Eigen::SparseMatrix<double> stiffness(const PdCase& c, const PdSolve& s) {
  if (!c.sph) return pd::pmb_stiffness(s.specimen.model, s.law);
  return sph::solid_stiffness(sp::sph_body_on_grid(s.specimen.model, c.sph_options.smoothing_factor * c.grid.dx),
                              c.sph_options.law(c.E, c.grid.dim));
}

PdSolve solve(const PdCase& c, double crack_length) {
  const auto t0 = std::chrono::steady_clock::now();
  PdSolve s;
  auto p = c.specimen;
  p.crack_length = crack_length;
  s.specimen = sp::build_pd_standard(p, c.grid);
  sp::StandardLoad load;
  load.opening = c.opening;
  load.stress_intensity = c.stress_intensity;
  load.compliance = isotropic(c);
  s.load = sp::pd_standard_load_pattern(s.specimen, c.specimen, load);  // the K field stays on the requested tip
  s.law = pd::PmbLaw::from_moduli(c.grid.dim, c.E, s.specimen.model.delta, s.specimen.model.thickness, c.G0);
  s.solution = core::solve_linear(stiffness(c, s), {s.load.dofs, s.load.unit_values});
  for (std::size_t i = 0; i < s.load.dofs.size(); ++i)
    s.reaction += s.load.reaction_weights[i] * s.solution.reactions[i];
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace

bool is_pd_case(const json& parameters) {
  const auto& m = parameters.at("material");
  if (!m.is_object()) return false;
  const std::string model = m.value("model", std::string());
  return model == "peridynamics" || model == "sph";
}

std::vector<CaseProblem> check_pd_case(const json& parameters, CaseSize* size) {
  std::vector<CaseProblem> out;
  const PdCase c = read_pd_case(parameters);
  if (c.dcb) {
    std::string types;
    for (const auto& i : sp::standard_types()) types += (types.empty() ? "" : ", ") + std::string(i.name);
    out.push_back({"/specimen/type",
                   std::string("a standard specimen type for ") + (c.sph ? "an SPH" : "a peridynamic") + " material (" +
                       types + ")",
                   std::string("\"") + kDcbType + "\""});
    return out;
  }
  if (c.solver != SolverType::linear || !c.solver_name.empty()) {
    std::string found = "\"";
    found.append(c.solver_name.empty() ? name_of(c.solver) : c.solver_name).append("\"");
    out.push_back({"/solver/type",
                   c.sph ? "\"linear\" for an SPH material"
                         : "\"linear\" for a peridynamic material (dynamic fracture runs through toughness pd)",
                   found});
  }
  if (c.device == ComputeDevice::cuda)
    out.push_back({"/solver/device",
                   std::string("\"cpu\" for ") + (c.sph ? "an SPH" : "a peridynamic") +
                       " case (a linear solve on the host; toughness pd runs the device loops)",
                   "\"cuda\""});
  auto pointer = [&](const std::string& field) -> std::string {
    if (field == "crack_length") return c.crack_from_ratio ? "/specimen/a_over_w" : "/specimen/crack_length";
    if (field == "grid_spacing") return "/material/" + c.key + "/" + field;
    if (field == "horizon_factor") return "/material/" + c.key + (c.sph ? "/smoothing_factor" : "/horizon_factor");
    if (field == "height") {
      const char* key = sp::standard_type_info(c.specimen.type).height_key;
      return std::string("/specimen/") + (*key ? key : "width");
    }
    return "/specimen/" + field;
  };
  for (double a : {c.specimen.crack_length, c.specimen.crack_length + crack_advance(c)}) {
    auto p = c.specimen;
    p.crack_length = a;
    const bool advanced = a != c.specimen.crack_length;
    for (const auto& e : sp::check_pd_standard(p, c.grid))
      out.push_back({pointer(e.field),
                     advanced ? "room to advance each crack tip by one horizon (whole cells) for the energy route"
                              : "a specimen that fits the grid",
                     advanced ? "with the crack advanced from " + format_number(c.specimen.crack_length) + " m to " +
                                    format_number(a) + " m (the energy route's second solve): " + e.message
                              : e.message});
    if (!out.empty()) break;
  }
  if (!out.empty()) return out;
  if (c.sph) {
    if (auto e = cohesive_problem(c); !e.case_pointer.empty()) return {e};
  }
  const CaseSize sz = c.sph ? sph_case_size(c.specimen, c.grid) : pd_case_size(c.specimen, c.grid);
  if (size) *size = sz;
  if (const auto why = size_problem(sz); !why.empty())
    out.push_back(
        {"/material/" + c.key + "/grid_spacing", "a grid that fits in this machine's memory (check the unit)", why});
  return out;
}

namespace {

/// The grid's brittle onset: the most stretched bond whose midpoint lies within half the distance from
/// the tip to the nearest loaded point, against the critical stretch s0. `stretch` gets every bond's
/// stretch at the unit load.
LinearOnset pd_onset(const PdSolve& s1, std::vector<double>& stretch) {
  const auto& model = s1.specimen.model;
  const auto tips = s1.specimen.tips();
  stretch = pd::linear_bond_stretch(model, s1.solution.q);
  double near = 1e300;
  for (int dof : s1.load.dofs) {
    const auto i = static_cast<std::size_t>(dof / 2);
    for (const auto& t : tips) near = std::min(near, std::hypot(model.x[i] - t[0], model.y[i] - t[1]));
  }
  const double radius = 0.5 * near;
  double s_tip = 0.0, s_all = 0.0;
  std::size_t where = 0;
  for (std::size_t i = 0; i < model.size(); ++i)
    for (auto k = model.row[i]; k < model.row[i + 1]; ++k) {
      const double sk = stretch[static_cast<std::size_t>(k)];
      s_all = std::max(s_all, sk);
      const auto j = static_cast<std::size_t>(model.neighbor[static_cast<std::size_t>(k)]);
      const double xm = 0.5 * (model.x[i] + model.x[j]), ym = 0.5 * (model.y[i] + model.y[j]);
      bool candidate = false;
      for (const auto& t : tips) candidate = candidate || std::hypot(xm - t[0], ym - t[1]) <= radius;
      if (candidate && sk > s_tip) {
        s_tip = sk;
        where = static_cast<std::size_t>(k);
      }
    }
  if (!(s_tip > 0.0)) throw std::runtime_error("no bond near the crack tip is stretched (brittle onset)");
  std::size_t wi = 0;
  while (model.row[wi + 1] <= static_cast<std::int64_t>(where)) ++wi;
  const auto wj = static_cast<std::size_t>(model.neighbor[where]);
  return {s1.law.s0 / s_tip, 0.5 * (model.x[wi] + model.x[wj]), 0.5 * (model.y[wi] + model.y[wj]), radius,
          s_all / s_tip};
}

/// The cohesive SPH specimen's initiation: the intact solve's specimen with its ligament cut and joined by
/// cohesive pairs, ramped to the first pair's full separation (core/cohesive_pairs.hpp). G_init is the
/// energy route's G of the intact pre-crack at the initiation load (lambda^2 G_energy with the load
/// factor of the imposed field for the K-field, (P_init / P1)^2 G_energy for a specimen read by its load),
/// as a handbook evaluation of a test reads K_init from P and a0.
void record_cohesive_onset(CaseResult& r, const PdCase& c, const PdSolve& s1, const LinearRoutes& g, bool kfield,
                           const sp::PlaneCompliance& S) {
  const auto t0 = std::chrono::steady_clock::now();
  const sp::CohesiveLigament lig = sp::cohesive_ligament(s1.specimen);
  if (lig.pairs.empty()) throw std::runtime_error("the ligament has no cohesive pairs");
  const double dx = c.grid.dx, B = s1.specimen.model.thickness;
  const sph::SolidLaw law = c.sph_options.law(c.E, c.grid.dim);
  const core::CohesiveLaw pair_law = sp::cohesive_pair_law(law, dx, B, c.cohesive_strength, c.G0);
  const Eigen::SparseMatrix<double> K0 = core::add_pair_stiffness(
      sph::solid_stiffness(sp::sph_body_on_grid(lig.model, c.sph_options.smoothing_factor * dx), law), lig.pairs,
      pair_law);
  const core::ConstrainedSystem system(K0, s1.load.dofs);
  core::CohesiveRampOptions ramp;  // on past initiation, through a quarter of the ligament: the R-curve
  ramp.separations = std::max(1, static_cast<int>(lig.pairs.size() / 4));
  const core::CohesiveInitiation ini = core::cohesive_initiation(system, s1.load, lig.pairs, pair_law, ramp);
  const double factor = kfield ? ini.lambda : ini.reaction / g.P1, G_init = factor * factor * g.G_energy;
  const double peak = kfield ? ini.peak_lambda : ini.peak_reaction / g.P1;
  const auto k = static_cast<std::size_t>(ini.control);
  double softening = 0.0;  // the pairs softening at initiation
  for (double d : ini.damage) softening += d > 0.0 ? 1.0 : 0.0;
  if (softening >= static_cast<double>(lig.pairs.size()))
    throw std::runtime_error(
        "every cohesive pair of the ligament softens before the tip pair separates: the specimen fails by "
        "strength, not by a crack, and has no G_init (l_ch = E' G0 / sigma_c^2 is too long for it: a higher "
        "strength or a larger specimen)");
  const double zone = softening * dx / static_cast<double>(s1.specimen.tips().size());
  const double E_plane = 1.0 / sp::energy_release_rate_anisotropic(S, 1.0, 0.0);  // G = K^2 / E'
  r.set("lambda_init", ini.lambda, "1");
  r.set("P_init", ini.reaction, "N");
  r.set("displacement_init", ini.lambda * g.delta, "m");
  r.set("P_peak", ini.peak_reaction, "N");
  r.set("G_init", G_init, "J/m^2");
  r.set("K_init", kfield ? ini.lambda * c.stress_intensity : std::sqrt(G_init * E_plane), "Pa m^0.5");
  r.set("G_init_over_G0", G_init / c.G0, "1");
  r.set("first_failure_x", lig.pair_x[k], "m");
  r.set("first_failure_y", s1.specimen.outline.crack_y, "m");
  r.set("cohesive_strength", c.cohesive_strength, "Pa");
  r.set("characteristic_length", E_plane * c.G0 / (c.cohesive_strength * c.cohesive_strength), "m");
  r.set("cohesive_zone_length", zone, "m");
  // the fraction of the ligament's pairs softening at initiation: near 1, the ligament failed as a whole
  // (strength, not toughness, governs), and G_init reads the load left after it
  r.set("ligament_softened", softening / static_cast<double>(lig.pairs.size()), "1");
  // the reading at the peak load, as a test's K_Q from P_max
  r.set("G_peak_over_G0", peak * peak * g.G_energy / c.G0, "1");
  r.set("glued_compliance_ratio", (g.delta / ini.unit_reaction) / g.C1, "1");
  // the ramp's load path, from the origin through the first pair's strength, initiation and the growth
  // of the crack by whole pairs (each separated pair adds dx to the crack's length, tip to tip for a
  // centre crack): with the dissipated energy, the R-curve
  Column lf{"load_factor", "1", {0.0}}, disp{"load_point_displacement", "m", {0.0}}, P{"reaction", "N", {0.0}};
  Column w{"controlled_pair_opening", "m", {0.0}}, a{"crack_length", "m", {g.a1}};
  Column D{"dissipated_energy", "J", {0.0}};
  for (std::size_t i = 0; i < ini.history_lambda.size(); ++i) {
    lf.values.push_back(ini.history_lambda[i]);
    disp.values.push_back(ini.history_lambda[i] * g.delta);
    P.values.push_back(ini.history_reaction[i]);
    w.values.push_back(ini.history_control_opening[i]);
    a.values.push_back(g.a1 + dx * ini.history_separated[i]);
    D.values.push_back(ini.history_dissipated[i]);
  }
  r.curves = {lf, disp, P, w, a, D};
  r.solver_stats["cohesive_pairs"] = lig.pairs.size();
  r.solver_stats["cohesive_pairs_separated"] = ini.history_separated.back();
  if (!ini.growth_stopped.empty()) r.solver_stats["cohesive_growth_stopped"] = ini.growth_stopped;
  r.solver_stats["cohesive_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.solver_stats["cohesive_newton_iterations"] = ini.newton_iterations;
  r.solver_stats["cohesive_energy_residual"] =
      std::abs(ini.external_work - ini.stored_energy - ini.dissipated) / ini.external_work;
  r.solver_stats["G_init_route"] =
      "cohesive pairs: G_energy at the load where the first pair ahead of the tip separates fully";
}

/// A cohesive case's crack length as built: the tip moved to the cell boundary before the first cohesive
/// pair ahead of it (the nearest cell boundary), where the glued specimen's crack ends, so that the
/// energy route's pre-crack and the cohesive ligament meet and G_init does not jump as the tip moves
/// within a cell. Both tips of a centre crack move alike.
double cohesive_crack_length(const PdCase& c) {
  const sp::PdStandardSpecimen s = sp::build_pd_standard(c.specimen, c.grid);
  const sp::CohesiveLigament lig = sp::cohesive_ligament(s);
  const double tip = s.tips().back()[0];
  double first = std::numeric_limits<double>::infinity();
  for (double x : lig.pair_x)
    if (x > tip) first = std::min(first, x);
  if (!std::isfinite(first)) throw std::runtime_error("no cohesive pair ahead of the crack tip");
  const double shift = first - 0.5 * c.grid.dx - tip;
  return c.specimen.crack_length + (s.outline.interior_crack() ? 2.0 * shift : shift);
}

/// Point positions and displacements.
std::vector<Column> point_fields(const PdSolve& s1) {
  const auto& model = s1.specimen.model;
  Column x{"point_x", "m", model.x}, y{"point_y", "m", model.y}, u{"point_u", "m", {}}, v{"point_v", "m", {}};
  for (std::size_t i = 0; i < model.size(); ++i) {
    u.values.push_back(s1.solution.q[2 * i]);
    v.values.push_back(s1.solution.q[2 * i + 1]);
  }
  return {x, y, u, v};
}

}  // namespace

CaseResult run_pd_case(const json& parameters, const core::Exec&, bool store_fields) {
  PdCase c = read_pd_case(parameters);
  if (c.dcb) throw std::invalid_argument("a DCB has no peridynamic specimen");
  if (c.sph && c.G0 > 0.0) c.specimen.crack_length = cohesive_crack_length(c);
  const PdSolve s1 = solve(c, c.specimen.crack_length);
  const PdSolve s2 = solve(c, c.specimen.crack_length + crack_advance(c));
  const LinearRoutes g = linear_routes(c.specimen.thickness, s1.load.unit_displacement,
                                       {s1.specimen.crack_length, s1.reaction, s1.solution.energy},
                                       {s2.specimen.crack_length, s2.reaction, s2.solution.energy});
  const auto& model = s1.specimen.model;
  const bool kfield = c.specimen.type == sp::StandardType::kfield;

  // The grid rounds the outline's sides to whole cells, which moves the back edge by the rounding: W as
  // built (the handbook's and the record's) is the requested W plus it, except for the DC(T), whose disk
  // stays as requested inside its rounded box.
  sp::StandardParameters as_built = c.specimen;
  if (c.specimen.type != sp::StandardType::dct)
    as_built.width += s1.specimen.outline.width - sp::standard_outline(c.specimen).width;
  CaseResult r;
  record_routes(r, g);
  r.set("a_over_w", g.a1 / as_built.width, "1");
  r.set("width", as_built.width, "m");
  r.set("height", s1.specimen.outline.height, "m");
  if (sp::standard_type_info(c.specimen.type).bend_beam) r.set("span", s1.specimen.outline.span, "m");
  if (sp::standard_type_info(c.specimen.type).inner_span) r.set("inner_span", s1.specimen.outline.inner_span, "m");
  r.set("orientation", 0.0, "deg");
  r.set("n_points", static_cast<double>(model.size()), "1");
  r.set("grid_spacing", c.grid.dx, "m");
  r.set(c.sph ? "support" : "horizon", model.delta, "m");
  record_tips(r, s1.specimen.tips());
  // the isotropic solid with the specimen's K (handbook, or the imposed K)
  const sp::PlaneCompliance S = isotropic(c);
  const double psi = c.specimen.phase_angle, K = c.stress_intensity;
  if (kfield)
    record_k_route(r, S, K * std::cos(psi), K * std::sin(psi));
  else
    record_k_route(r, S, handbook_ki(as_built, g.a_mid, g.P_mid), 0.0);
  std::vector<double> stretch;
  LinearOnset onset;
  if (!c.sph && c.G0 > 0.0) {
    onset = pd_onset(s1, stretch);
    record_onset(r, g, onset, S, kfield ? K : std::numeric_limits<double>::quiet_NaN());
    r.set("critical_stretch", s1.law.s0, "1");
    r.set("G_init_over_G0", onset.lambda * onset.lambda * g.G_energy / c.G0, "1");
  }
  r.solver_stats = linear_stats(g);
  r.solver_stats["model"] = c.sph ? "SPH (total-Lagrangian, linear elastic, corrected gradients, hourglass gamma " +
                                        format_number(c.sph_options.hourglass) + ")"
                                  : "peridynamics (PMB, small-displacement stiffness)";
  r.solver_stats["free_dofs"] = s1.solution.free_dofs;
  r.solver_stats["solve_seconds"] = {s1.seconds, s2.seconds};
  if (!c.sph && c.G0 > 0.0)
    r.solver_stats["G_init_route"] =
        "brittle onset: G_energy scaled by the squared load factor at which the most stretched bond near the tip "
        "reaches s0";
  if (c.sph && c.G0 > 0.0) record_cohesive_onset(r, c, s1, g, kfield, S);
  r.solves = {{"crack_length", "m", {g.a1, g.a2}},
              {"reaction", "N", {g.P1, g.P2}},
              {"compliance", "m/N", {g.C1, g.C2}},
              {"strain_energy", "J", {g.U1, g.U2}}};
  if (store_fields) {
    r.fields = point_fields(s1);
    if (!c.sph && c.G0 > 0.0)  // each point's share of its bonds' energy at the onset load
      r.fields.push_back(
          {"point_energy_init", "J", pd::pmb_point_energy(s1.specimen.model, s1.law, stretch, onset.lambda)});
  }
  return r;
}

}  // namespace toughness::studies
