#include "analysis/brick_case.hpp"

#include <sstream>
#include <stdexcept>

#include "brick_mortar/homogenize.hpp"
#include "brick_mortar/laws/bilinear_cohesive.hpp"
#include "brick_mortar/laws/epp_shear.hpp"
#include "brick_mortar/laws/exponential_cohesive.hpp"

namespace toughness::studies {

using nlohmann::json;

void read_material(const json& m, BrickCase& c) {
  const json& brick = m.at("brick");
  c.arch.brick_length = brick.at("length").get<double>();
  c.arch.brick_thickness = brick.at("thickness").get<double>();
  const json segments = brick.value("segments", json(1));
  c.arch.segments = segments.is_string() ? brick_mortar::kAutoSegments : segments.get<int>();
  c.brick_E = brick.value("youngs_modulus", 0.0);
  c.brick_nu = brick.value("poisson_ratio", 0.25);
  const json& mortar = m.at("mortar");
  c.arch.bed_thickness = mortar.at("bed_thickness").get<double>();
  c.arch.head_thickness = mortar.value("head_thickness", c.arch.bed_thickness);
  c.arch.overlap = m.value("overlap", 0.5);
  c.plane_strain = m.value("plane", std::string("strain")) == "strain";
  c.E = mortar.at("youngs_modulus").get<double>();
  c.nu = mortar.at("poisson_ratio").get<double>();
  if (mortar.contains("law")) {
    const json& l = mortar["law"];
    c.law.type = enum_from<LawType>(l.value("type", name_of(LawType::linear)));
    c.law.strength = l.value("strength", 0.0);
    c.law.work_of_fracture = l.value("work_of_fracture", 0.0);
    c.law.shear_yield_stress = l.value("shear_yield_stress", 0.0);
    c.law.failure_strain = l.value("failure_strain", 0.0);
    c.law.tensile_strength = l.value("tensile_strength", 0.0);
  }
  if (c.arch.segments == brick_mortar::kAutoSegments && c.brick_E > 0.0)
    c.arch.decay_length = brick_mortar::shear_lag_decay_length(c.arch, c.bed_elastic().k_t * c.arch.bed_thickness,
                                                               c.brick_elasticity().axial_modulus);
}

BrickCase read_brick_case(const json& p) {
  BrickCase c;
  read_material(p.at("material"), c);
  c.specimen = read_specimen_spec(p.at("specimen"));
  c.opening = p.at("loading").at("opening").get<double>();
  const json& v = p.at("solver");
  const SolverSpec d;  // the one home of the solver defaults (the schema takes them from here too)
  c.solver.type = enum_from<SolverType>(v.value("type", name_of(d.type)));
  c.solver.gauss_points = v.value("gauss_points", d.gauss_points);
  c.solver.stop = enum_from<StopRule>(v.value("stop", name_of(d.stop)));
  c.solver.tangent = enum_from<brick_mortar::Tangent>(v.value("tangent", name_of(d.tangent)));
  c.solver.initiation = enum_from<Initiation>(v.value("initiation", name_of(d.initiation)));
  c.solver.crack_advance = v.value("crack_advance", d.crack_advance);
  c.solver.force_tolerance = v.value("force_tolerance", d.force_tolerance);
  c.solver.initial_increment = v.value("initial_increment", d.initial_increment);
  c.solver.max_increment = v.value("max_increment", d.max_increment);
  c.solver.max_iterations = v.value("max_iterations", SolverSpec::default_max_iterations(c.solver.type));
  c.solver.device = enum_from<ComputeDevice>(v.value("device", name_of(d.device)));
  return c;
}

std::vector<FieldProblem> check_material_and_solver(const BrickCase& c) {
  std::vector<FieldProblem> out;
  const std::string law = "/material/mortar/law";
  auto need = [&](double v, const char* key, const char* what) {
    if (!(v > 0.0))
      out.push_back(
          {law + "/" + key, std::string("a ") + what + " for the " + name_of(c.law.type) + " law", "nothing"});
  };
  if (c.law.type == LawType::bilinear || c.law.type == LawType::exponential) {
    need(c.law.strength, "strength", "strength");
    need(c.law.work_of_fracture, "work_of_fracture", "work of fracture");
    if (out.empty() && c.law.type == LawType::bilinear) {
      for (const auto& [el, name] : {std::pair{c.bed_elastic(), "bed"}, std::pair{c.head_elastic(), "head"}}) {
        const auto msg = brick_mortar::check_bilinear(el, c.law.strength, c.law.work_of_fracture);
        if (!msg.empty())
          out.push_back({law + "/work_of_fracture", std::string("a bilinear law for the ") + name + " joints", msg});
      }
    }
  } else if (c.law.type == LawType::epp_shear) {
    need(c.law.shear_yield_stress, "shear_yield_stress", "shear yield stress");
    need(c.law.failure_strain, "failure_strain", "failure strain");
  }
  if (c.law.brittle() && c.solver.type != SolverType::linear)
    out.push_back({"/solver/type",
                   "\"linear\" for a linear mortar with a strength (elastic-brittle onset); use a bilinear or "
                   "exponential law for a load ramp",
                   "\"" + name_of(c.solver.type) + "\""});
  if (c.law.type != LawType::linear && c.solver.type == SolverType::linear)
    out.push_back({"/solver/type",
                   "newton, fire or monte_carlo for a " + name_of(c.law.type) + " mortar (a failing law is nonlinear)",
                   "\"linear\""});
  if (c.arch.elastic() && !(c.brick_E > 0.0))
    out.push_back({"/material/brick/youngs_modulus",
                   "the brick's Young's modulus for elastic bricks (segments other than 1)", "nothing"});
  if (c.arch.segments == 2)
    out.push_back({"/material/brick/segments",
                   "1 (rigid bricks), 3 to 64 or \"auto\" (elastic bricks: a brick is split at the head joints of the "
                   "rows above and below, which takes at least 3 segments)",
                   "2"});
  if (c.solver.initiation == Initiation::crack_advance && !(c.solver.crack_advance > 0.0))
    out.push_back({"/solver/crack_advance", "a positive crack advance for initiation \"crack_advance\"", "nothing"});
  if (c.solver.initiation != Initiation::first_failure && c.solver.type != SolverType::linear &&
      c.solver.stop == StopRule::first_failure)
    out.push_back({"/solver/stop",
                   "\"load_drop\" or \"full_opening\" for initiation \"" + name_of(c.solver.initiation) +
                       "\" (the ramp must go on past the first failure)",
                   "\"first_failure\""});
  if (c.solver.initiation != Initiation::first_failure && c.solver.type == SolverType::linear)
    out.push_back({"/solver/initiation", "\"first_failure\" for the linear solver (the elastic-brittle onset)",
                   "\"" + name_of(c.solver.initiation) + "\""});
  if (c.is(specimens::StandardType::sent) && c.standard()->parameters.pinned)
    out.push_back({"/specimen/grips",
                   "\"clamped\" for a brick-lattice SENT (pinned ends are available on peridynamic specimens)",
                   "\"pinned\""});
  if (c.solver.device == ComputeDevice::cuda && !TOUGHNESS_HAVE_CUDA)
    out.push_back({"/solver/device",
                   "a build with CUDA for \"cuda\" (configure with -DTOUGHNESS_ENABLE_CUDA=ON; this build has none)",
                   "\"cuda\""});
  else if (c.solver.device == ComputeDevice::cuda && c.solver.type != SolverType::fire &&
           c.solver.type != SolverType::monte_carlo)
    out.push_back({"/solver/device",
                   "\"cpu\" for the " + name_of(c.solver.type) +
                       " solver (FIRE and Monte Carlo run on a GPU; Newton and the linear solver on the host)",
                   "\"cuda\""});
  if (c.solver.max_increment < c.solver.initial_increment)
    out.push_back({"/solver/max_increment", "at least the initial increment", std::to_string(c.solver.max_increment)});
  return out;
}

}  // namespace toughness::studies
