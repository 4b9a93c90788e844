// The load-ramp route of a brick-and-mortar case: grips pulled apart under displacement control with the
// case's mortar law, every converged step recorded, failure events and the initiation point reported.
#include <cmath>
#include <limits>
#include <stdexcept>

#include "analysis/fracture.hpp"
#include "brick_mortar/laws/bilinear_cohesive.hpp"
#include "brick_mortar/laws/epp_shear.hpp"
#include "brick_mortar/laws/exponential_cohesive.hpp"
#include "brick_mortar/load_ramp.hpp"
#include "specimens/dcb.hpp"
#include "specimens/sent.hpp"
#if TOUGHNESS_HAVE_CUDA
#include "cuda/brick_device.hpp"
#endif

namespace toughness::studies {

namespace bm = toughness::brick_mortar;

namespace {

bm::RampOptions ramp_options(const BrickCase& c) {
  bm::RampOptions o;
  o.minimizer = c.solver.type == SolverType::fire          ? bm::Minimizer::fire
                : c.solver.type == SolverType::monte_carlo ? bm::Minimizer::monte_carlo
                                                           : bm::Minimizer::newton;
  o.stop = c.solver.stop == StopRule::first_failure ? bm::StopAt::first_failure
           : c.solver.stop == StopRule::load_drop   ? bm::StopAt::load_drop
                                                    : bm::StopAt::lambda_max;
  o.tangent = c.solver.tangent;
  o.d_lambda = c.solver.initial_increment;
  o.d_lambda_max = c.solver.max_increment;
  o.minimize.force_tolerance = c.solver.force_tolerance;
  o.minimize.max_iterations = c.solver.max_iterations;
#if TOUGHNESS_HAVE_CUDA
  if (c.solver.device == ComputeDevice::cuda) o.device = bm::cuda::device_minimizers();
#endif
  return o;
}

/// The crack advance at every step: the farthest failed interface ahead of the initial tip at x = tip_x
/// (along +x, the crack direction of the ramp's specimens), never decreasing.
std::vector<double> crack_advance_per_step(const bm::RampResult& R, const bm::Interfaces& F, double tip_x) {
  std::vector<double> advance(R.steps.size(), 0.0);
  for (const auto& f : R.failures) {
    const auto k = static_cast<std::size_t>(f.interface);
    double& at = advance[static_cast<std::size_t>(f.step)];
    at = std::max(at, 0.5 * (F.x0[k] + F.x1[k]) - tip_x);
  }
  for (std::size_t s = 1; s < advance.size(); ++s) advance[s] = std::max(advance[s], advance[s - 1]);
  return advance;
}

/// The initiation step by the case's criterion (solver.initiation): the last equilibrium before the first
/// complete failure (the step control puts it within the event resolution of the failure's load factor),
/// the peak load, or the last equilibrium before the crack has advanced by solver.crack_advance; -1: none.
int initiation_step(const BrickCase& c, const bm::RampResult& R, const std::vector<double>& advance) {
  if (c.solver.initiation == Initiation::peak_load) return R.peak_step;
  if (c.solver.initiation == Initiation::crack_advance) {
    for (std::size_t s = 1; s < advance.size(); ++s)
      if (advance[s] >= c.solver.crack_advance * (1.0 - 1e-9)) return static_cast<int>(s) - 1;
    return -1;
  }
  return R.first_failure_step >= 0 ? R.first_failure_step - 1 : -1;
}

/// The initiation toughness G_init = G(a, P_init) by the elastic compliance route (two linear solves, a and
/// a plus one brick period, a including the crack advance `da` at initiation), G at the peak load and
/// K_init through the architecture's anisotropic solid. Returns the route's description for the stats.
std::string record_initiation_toughness(CaseResult& r, const BrickCase& c, const core::Exec& exec,
                                        const bm::RampStep& in, const bm::RampStep& peak, double da, double B) {
  try {
    auto slope_at = [&](double a) {
      const ElasticComplianceSlope e = elastic_compliance_slope(c, exec, a);
      return (e.C2 - e.C1) / (e.a2 - e.a1);
    };
    const double a0 = requested_crack_length(c);
    const double slope0 = slope_at(a0), slope = da > 0.0 ? slope_at(a0 + da) : slope0;
    const double G_init = in.reaction * in.reaction / (2.0 * B) * slope;
    r.set("G_init", G_init, "J/m^2");
    // G at the peak load (at the initial crack length), whatever the criterion: when the process zone
    // spreads over the ligament before any interface fails completely, the load drops first and G at
    // first failure < G_peak.
    r.set("G_peak", peak.reaction * peak.reaction / (2.0 * B) * slope0, "J/m^2");
    r.set("K_init", std::sqrt(G_init / anisotropic_g_per_k2(c)), "Pa m^0.5");
    return "compliance: P_init^2/(2B) dC/da of the elastic specimen (a, a + one brick period; a includes the "
           "crack advance at initiation); initiation: " +
           name_of(c.solver.initiation);
  } catch (const std::exception& ex) {
    return std::string("none: ") + ex.what();
  }
}

/// The solver's statistics of the ramp.
nlohmann::json ramp_stats(const BrickCase& c, const bm::RampResult& R) {
  nlohmann::json st = {{"type", name_of(c.solver.type)},
                       {"completed", R.completed},
                       {"message", R.message},
                       {"iterations", R.iterations},
                       {"factorizations", R.factorizations},
                       {"energy_evaluations", R.energy_evaluations},
                       {"seconds", R.seconds},
                       {"seconds_factorizing", R.seconds_factorizing}};
  if (!R.completed) st["warning"] = "stop condition not reached: " + R.message;
  // (the step from which the condensed region was solved by sparse factorisations, docs/decisions.md 39)
  if (R.sparse_region_from >= 0) st["sparse_region_from_step"] = R.sparse_region_from;
  return st;
}

/// The load path, one row per step, with the crack length a0 + advance.
std::vector<Column> ramp_curves(const bm::RampResult& R, const std::vector<double>& advance, double a0) {
  Column lf{"load_factor", "1", {}}, disp{"load_point_displacement", "m", {}}, P{"reaction", "N", {}},
      U{"strain_energy", "J", {}}, D{"dissipated_energy", "J", {}}, nf{"failed_interfaces", "1", {}},
      it{"iterations", "1", {}}, a{"crack_length", "m", {}};
  for (const auto& s : R.steps) {
    lf.values.push_back(s.lambda);
    disp.values.push_back(s.displacement);
    P.values.push_back(s.reaction);
    U.values.push_back(s.stored);
    D.values.push_back(s.dissipated);
    nf.values.push_back(s.failed_total);
    it.values.push_back(s.iterations);
  }
  for (double da : advance) a.values.push_back(a0 + da);
  return {lf, disp, P, U, D, nf, it, a};
}

/// Failure (kind 0) and instability (kind 1) events, one row each; empty when there are none.
std::vector<Column> ramp_events(const bm::RampResult& R) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Column ek{"kind", "", {}}, ei{"interface", "", {}}, es{"step", "", {}}, el{"load_factor", "1", {}},
      eb{"reaction_before", "N", {}}, ea{"reaction_after", "N", {}};
  for (const auto& f : R.failures) {
    ek.values.push_back(0.0);
    ei.values.push_back(f.interface);
    es.values.push_back(f.step);
    el.values.push_back(f.lambda);
    eb.values.push_back(nan);
    ea.values.push_back(nan);
  }
  for (const auto& f : R.instabilities) {
    ek.values.push_back(1.0);
    ei.values.push_back(-1.0);
    es.values.push_back(f.step);
    el.values.push_back(f.lambda);
    eb.values.push_back(f.reaction_before);
    ea.values.push_back(f.reaction_after);
  }
  if (ek.values.empty()) return {};
  return {ek, ei, es, el, eb, ea};
}

/// The lattice fields at the end of the ramp with each interface's damage, stored and dissipated energy.
template <class Law>
std::vector<Column> ramp_fields(const bm::BrickSystem<Law>& sys, const bm::BrickLattice& lattice,
                                const std::vector<double>& q) {
  const std::size_t n_lattice = lattice.interfaces.size();
  std::vector<double> damage(n_lattice, 0.0), stored(n_lattice, 0.0), diss(n_lattice, 0.0);
  const auto e = sys.interface_energies(q.data());
  const auto d = sys.damage();
  const auto w = sys.interface_dissipation();
  for (std::size_t k = 0; k < sys.num_interfaces(); ++k) {
    const auto li = static_cast<std::size_t>(sys.lattice_interface(k));
    damage[li] = d[k];
    diss[li] = w[k];
    stored[li] = e[k] - w[k];
  }
  return lattice_fields(
      lattice, q,
      {{"interface_damage", "1", damage}, {"interface_energy", "J", stored}, {"interface_dissipated", "J", diss}});
}

template <class Law>
CaseResult ramp_with(const BrickCase& c, const bm::MortarLaws<Law>& laws, const core::Exec& exec, bool store_fields) {
  const CaseSpecimen cs = build_case_specimen(c, requested_crack_length(c));
  const specimens::BrickSpecimen& specimen = cs.base;
  const double B = cs.thickness;
  bm::BrickSystem<Law> sys(specimen.lattice, laws, c.solver.gauss_points, B, exec, c.brick_elasticity());
  const bm::RampResult R = bm::run_load_ramp(sys, cs.load, ramp_options(c));
  if (R.steps.size() <= 1) throw std::runtime_error("load ramp made no step: " + R.message);

  CaseResult r;
  const auto& peak = R.steps[static_cast<std::size_t>(R.peak_step)];
  r.set("crack_length", specimen.crack_length, "m");
  set_tips(r, cs);
  for (const auto& [name, value] : cs.geometry) r.set(name, value, name.rfind("a_over_", 0) == 0 ? "1" : "m");
  r.set("thickness", B, "m");
  r.set("overlap", c.arch.overlap, "1");
  r.set("opening", c.opening, "m");
  r.set("n_bricks", static_cast<double>(specimen.lattice.num_bricks), "1");
  r.set("n_particles", static_cast<double>(sys.num_bricks()), "1");
  r.set("n_interfaces", static_cast<double>(sys.num_interfaces()), "1");
  r.set("peak_load", peak.reaction, "N");
  r.set("displacement_at_peak", peak.displacement, "m");
  const auto& F = specimen.lattice.interfaces;
  const std::vector<double> advance =
      crack_advance_per_step(R, F, cs.tips.empty() ? specimen.crack_length : cs.tips.back()[0]);
  r.set("final_crack_advance", advance.back(), "m");
  if (R.first_failure_step >= 0) {
    const auto& after = R.steps[static_cast<std::size_t>(R.first_failure_step)];
    r.set("P_after_init", after.reaction, "N");
    r.set("initiation_converged", R.initiation_unconverged ? 0.0 : 1.0, "1");
    r.set("lambda_first_failure", after.lambda, "1");
    const auto k = static_cast<std::size_t>(R.failures.front().interface);
    r.set("first_failure_x", 0.5 * (F.x0[k] + F.x1[k]), "m");
    r.set("first_failure_y", 0.5 * (F.y0[k] + F.y1[k]), "m");
  }
  std::string g_init_route;
  if (const int init = initiation_step(c, R, advance); init >= 0) {
    const auto& in = R.steps[static_cast<std::size_t>(init)];
    r.set("P_init", in.reaction, "N");
    r.set("displacement_init", in.displacement, "m");
    r.set("stored_energy_init", in.stored, "J");
    r.set("dissipated_energy_init", in.dissipated, "J");
    r.set("crack_advance_init", advance[static_cast<std::size_t>(init)], "m");
    g_init_route = record_initiation_toughness(r, c, exec, in, peak, advance[static_cast<std::size_t>(init)], B);
  }
  r.set("failed_interfaces", static_cast<double>(R.failures.size()), "1");
  r.set("instabilities", static_cast<double>(R.instabilities.size()), "1");
  r.set("load_steps", static_cast<double>(R.steps.size() - 1), "1");
  r.set("ramp_completed", R.completed ? 1.0 : 0.0, "1");  // 0: the stop condition was not reached (see solver_stats)
  r.solver_stats = ramp_stats(c, R);
  if (!g_init_route.empty()) r.solver_stats["G_init_route"] = g_init_route;
  r.curves = ramp_curves(R, advance, specimen.crack_length);
  r.events = ramp_events(R);
  if (store_fields) r.fields = ramp_fields(sys, specimen.lattice, R.q);
  return r;
}

}  // namespace

CaseResult run_ramp_case(const BrickCase& c, const core::Exec& exec, bool store_fields) {
  const auto bed = c.bed_elastic(), head = c.head_elastic();
  const auto& L = c.law;
  if (L.type == LawType::bilinear)
    return ramp_with(
        c,
        bm::MortarLaws<bm::BilinearCohesiveMortar>{bm::make_bilinear(bed, L.strength, L.work_of_fracture),
                                                   bm::make_bilinear(head, L.strength, L.work_of_fracture)},
        exec, store_fields);
  if (L.type == LawType::exponential)
    return ramp_with(
        c,
        bm::MortarLaws<bm::ExponentialCohesiveMortar>{bm::make_exponential(bed, L.strength, L.work_of_fracture),
                                                      bm::make_exponential(head, L.strength, L.work_of_fracture)},
        exec, store_fields);
  if (L.type == LawType::epp_shear) {
    const double st = L.tensile_strength > 0.0 ? L.tensile_strength : std::numeric_limits<double>::infinity();
    return ramp_with(c,
                     bm::MortarLaws<bm::EppShearMortar>{
                         bm::make_epp_shear(bed, L.shear_yield_stress, L.failure_strain, c.arch.bed_thickness, st),
                         bm::make_epp_shear(head, L.shear_yield_stress, L.failure_strain, c.arch.head_thickness, st)},
                     exec, store_fields);
  }
  return ramp_with(c, bm::MortarLaws<bm::LinearElasticMortar>{bed, head}, exec, store_fields);
}

}  // namespace toughness::studies
