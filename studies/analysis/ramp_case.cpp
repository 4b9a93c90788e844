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

namespace toughness::studies {

namespace bm = toughness::brick_mortar;

namespace {

bm::RampOptions ramp_options(const BrickCase& c) {
  bm::RampOptions o;
  o.minimizer = c.solver.type == "fire"          ? bm::Minimizer::fire
                : c.solver.type == "monte_carlo" ? bm::Minimizer::monte_carlo
                                                 : bm::Minimizer::newton;
  o.stop = c.solver.stop == "first_failure" ? bm::StopAt::first_failure
           : c.solver.stop == "load_drop"   ? bm::StopAt::load_drop
                                            : bm::StopAt::lambda_max;
  o.tangent = c.solver.tangent == "low_rank" ? bm::Tangent::low_rank
              : c.solver.tangent == "full"   ? bm::Tangent::full
                                             : bm::Tangent::condensed;
  o.d_lambda = c.solver.initial_increment;
  o.d_lambda_max = c.solver.max_increment;
  o.minimize.force_tolerance = c.solver.force_tolerance;
  o.minimize.max_iterations = c.solver.max_iterations;
  return o;
}

template <class Law>
CaseResult ramp_with(const BrickCase& c, const bm::MortarLaws<Law>& laws, const core::Exec& exec, bool store_fields) {
  const CaseSpecimen cs = build_case_specimen(c, requested_crack_length(c));
  const specimens::BrickSpecimen& specimen = cs.base;
  const bm::LoadPattern& load = cs.load;
  const double B = cs.thickness;
  bm::BrickSystem<Law> sys(specimen.lattice, laws, c.solver.gauss_points, B, exec, c.brick_elasticity());
  const auto opt = ramp_options(c);
  const bm::RampResult R = bm::run_load_ramp(sys, load, opt);
  if (R.steps.size() <= 1) throw std::runtime_error("load ramp made no step: " + R.message);

  CaseResult r;
  const double nan = std::numeric_limits<double>::quiet_NaN();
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
  std::string g_init_route;
  const auto& F = specimen.lattice.interfaces;
  // crack advance at every step: the farthest failed interface ahead of the initial tip (along +x, the
  // crack direction of the ramp's specimens)
  const double tip_x = cs.tips.empty() ? specimen.crack_length : cs.tips.back()[0];
  std::vector<double> advance(R.steps.size(), 0.0);
  for (const auto& f : R.failures) {
    const auto k = static_cast<std::size_t>(f.interface);
    double& at = advance[static_cast<std::size_t>(f.step)];
    at = std::max(at, 0.5 * (F.x0[k] + F.x1[k]) - tip_x);
  }
  for (std::size_t s = 1; s < advance.size(); ++s) advance[s] = std::max(advance[s], advance[s - 1]);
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
  // The initiation step by the case's criterion (solver.initiation): the last equilibrium before the
  // first complete failure (the step control puts it within the event resolution of the failure's load
  // factor), the peak load, or the last equilibrium before the crack has advanced by solver.crack_advance.
  int init_step = -1;
  if (c.solver.initiation == "peak_load") {
    init_step = R.peak_step;
  } else if (c.solver.initiation == "crack_advance") {
    for (std::size_t s = 1; s < advance.size(); ++s)
      if (advance[s] >= c.solver.crack_advance * (1.0 - 1e-9)) {
        init_step = static_cast<int>(s) - 1;
        break;
      }
  } else if (R.first_failure_step >= 0) {
    init_step = R.first_failure_step - 1;
  }
  if (init_step >= 0) {
    const auto& in = R.steps[static_cast<std::size_t>(init_step)];
    r.set("P_init", in.reaction, "N");
    r.set("displacement_init", in.displacement, "m");
    r.set("stored_energy_init", in.stored, "J");
    r.set("dissipated_energy_init", in.dissipated, "J");
    r.set("crack_advance_init", advance[static_cast<std::size_t>(init_step)], "m");
    // Initiation toughness G_init = G(a, P_init) by the elastic compliance route (two linear solves, a
    // and a plus one brick period), K_init from G_init through the architecture's anisotropic solid.
    try {
      // at the crack length of the initiation state: a + the advance (crack_advance criterion)
      const double da = advance[static_cast<std::size_t>(init_step)];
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
      g_init_route =
          "compliance: P_init^2/(2B) dC/da of the elastic specimen (a, a + one brick period; a includes the "
          "crack advance at initiation); initiation: " +
          c.solver.initiation;
    } catch (const std::exception& ex) {
      g_init_route = std::string("none: ") + ex.what();
    }
  }
  r.set("failed_interfaces", static_cast<double>(R.failures.size()), "1");
  r.set("instabilities", static_cast<double>(R.instabilities.size()), "1");
  r.set("load_steps", static_cast<double>(R.steps.size() - 1), "1");
  r.set("ramp_completed", R.completed ? 1.0 : 0.0, "1");  // 0: the stop condition was not reached (see solver_stats)
  r.solver_stats = {{"type", c.solver.type},
                    {"completed", R.completed},
                    {"message", R.message},
                    {"iterations", R.iterations},
                    {"factorizations", R.factorizations},
                    {"energy_evaluations", R.energy_evaluations},
                    {"seconds", R.seconds},
                    {"seconds_factorizing", R.seconds_factorizing}};
  if (!R.completed) r.solver_stats["warning"] = "stop condition not reached: " + R.message;
  // (the step from which the condensed region was solved by sparse factorisations, docs/decisions.md 39)
  if (R.sparse_region_from >= 0) r.solver_stats["sparse_region_from_step"] = R.sparse_region_from;
  if (!g_init_route.empty()) r.solver_stats["G_init_route"] = g_init_route;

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
  for (double da : advance) a.values.push_back(specimen.crack_length + da);
  r.curves = {lf, disp, P, U, D, nf, it, a};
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
  if (!ek.values.empty()) r.events = {ek, ei, es, el, eb, ea};

  if (store_fields) {
    const std::size_t n_lattice = specimen.lattice.interfaces.size();
    std::vector<double> damage(n_lattice, 0.0), stored(n_lattice, 0.0), diss(n_lattice, 0.0);
    const auto e = sys.interface_energies(R.q.data());
    const auto d = sys.damage();
    const auto w = sys.interface_dissipation();
    for (std::size_t k = 0; k < sys.num_interfaces(); ++k) {
      const auto li = static_cast<std::size_t>(sys.lattice_interface(k));
      damage[li] = d[k];
      diss[li] = w[k];
      stored[li] = e[k] - w[k];
    }
    r.fields = lattice_fields(
        specimen.lattice, R.q,
        {{"interface_damage", "1", damage}, {"interface_energy", "J", stored}, {"interface_dissipated", "J", diss}});
  }
  return r;
}

}  // namespace

CaseResult run_ramp_case(const BrickCase& c, const core::Exec& exec, bool store_fields) {
  const auto bed = c.bed_elastic(), head = c.head_elastic();
  const auto& L = c.law;
  if (L.type == "bilinear")
    return ramp_with(
        c,
        bm::MortarLaws<bm::BilinearCohesiveMortar>{bm::make_bilinear(bed, L.strength, L.work_of_fracture),
                                                   bm::make_bilinear(head, L.strength, L.work_of_fracture)},
        exec, store_fields);
  if (L.type == "exponential")
    return ramp_with(
        c,
        bm::MortarLaws<bm::ExponentialCohesiveMortar>{bm::make_exponential(bed, L.strength, L.work_of_fracture),
                                                      bm::make_exponential(head, L.strength, L.work_of_fracture)},
        exec, store_fields);
  if (L.type == "epp_shear") {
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
