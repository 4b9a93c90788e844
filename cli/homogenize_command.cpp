// `toughness homogenize`: the effective in-plane compliances and moduli of an architecture (periodic cell).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/brick_case.hpp"
#include "brick_mortar/homogenize.hpp"
#include "campaign/manifest.hpp"
#include "commands.hpp"
#include "common.hpp"

namespace toughness::cli {

using nlohmann::json;

namespace {

/// The periodic cell of one resolved material as the JSON row `homogenize` prints. Throws
/// std::runtime_error with the reason when the cell is singular or its moduli are not physical.
json homogenize_row(const json& m, double angle_deg) {
  studies::BrickCase c;
  studies::read_material(m, c);
  const auto msg = c.arch.check();
  if (!msg.empty()) throw std::runtime_error(msg);
  if (c.arch.elastic() && !(c.brick_E > 0.0))
    throw std::runtime_error("elastic bricks (segments other than 1) need brick.youngs_modulus");
  namespace bm = toughness::brick_mortar;
  bm::Homogenized h = bm::homogenize(c.arch, c.bed_elastic(), c.head_elastic(), c.brick_elasticity(), 2);
  if (angle_deg != 0.0) h = bm::rotate(h, angle_deg * std::acos(-1.0) / 180.0);
  for (const double v : {h.E1, h.E2, h.G12})
    if (!std::isfinite(v) || !(v > 0.0))
      throw std::runtime_error("the periodic cell gives non-physical moduli (E1 " + fmt_g(h.E1) + ", E2 " +
                               fmt_g(h.E2) + ", G12 " + fmt_g(h.G12) +
                               " Pa): the moduli and sizes are outside the range the cell can resolve");
  // the mortar's constrained and shear moduli, as the bed-joint law holds them (k = modulus / h)
  const double M = c.bed_elastic().k_n * c.arch.bed_thickness, G = c.bed_elastic().k_t * c.arch.bed_thickness;
  json closed = {{"E22_bed_joints_in_series", M * c.arch.row_pitch() / c.arch.bed_thickness},
                 {"E11_shear_lag_rigid_bricks", bm::shear_lag_rigid_modulus(c.arch, M, G)}};
  if (c.brick_E > 0.0)
    closed["E11_shear_lag"] = bm::shear_lag_modulus(c.arch, M, G, c.brick_elasticity().axial_modulus);
  return {{"material", m.value("name", "")},
          {"segments", static_cast<int>(bm::segment_edges(c.arch, false).size()) - 1},
          {"segments_graded", c.arch.segments == bm::kAutoSegments},
          {"plane", c.plane_strain ? "strain" : "stress"},
          {"angle_deg", angle_deg},
          {"a11", h.a11},
          {"a22", h.a22},
          {"a12", h.a12},
          {"a66", h.a66},
          {"a16", h.a16},
          {"a26", h.a26},
          {"E1", h.E1},
          {"E2", h.E2},
          {"G12", h.G12},
          {"nu12", h.nu12},
          {"closed_forms_at_0_deg", closed},
          {"units", {{"a", "1/Pa"}, {"E", "Pa"}}}};
}

/// The rows of `homogenize` in words, one block per material.
void print_rows(const json& rows, double angle_deg) {
  for (const auto& r : rows) {
    std::printf("material \"%s\" (%s bricks%s, plane %s, axes at %g deg to the brick rows)\n",
                r["material"].get<std::string>().c_str(), r["segments"].get<int>() > 1 ? "elastic" : "rigid",
                r["segments"].get<int>() > 1 ? (", n_s = " + std::to_string(r["segments"].get<int>()) +
                                                (r["segments_graded"].get<bool>() ? " graded" : ""))
                                                   .c_str()
                                             : "",
                r["plane"].get<std::string>().c_str(), angle_deg);
    std::printf("  compliances [1/Pa]: a11 %.6g  a22 %.6g  a12 %.6g  a66 %.6g  a16 %.3g  a26 %.3g\n",
                r["a11"].get<double>(), r["a22"].get<double>(), r["a12"].get<double>(), r["a66"].get<double>(),
                r["a16"].get<double>(), r["a26"].get<double>());
    std::printf("  moduli: E1 %.6g Pa  E2 %.6g Pa  G12 %.6g Pa  nu12 %.4f\n", r["E1"].get<double>(),
                r["E2"].get<double>(), r["G12"].get<double>(), r["nu12"].get<double>());
    std::printf("  closed forms (0 deg, docs/physics.md 1):");
    for (const auto& [k, v] : r["closed_forms_at_0_deg"].items()) std::printf("  %s %.6g", k.c_str(), v.get<double>());
    std::printf("\n");
  }
}

int homogenize(const std::string& file, double angle_deg, bool as_json) {
  std::vector<json> materials;
  std::vector<std::string> pointers;
  try {
    materials = studies::load_materials(file, &pointers);
  } catch (const studies::InputError& e) {
    print_input_error(e, as_json, file);
    return kExitBadInput;
  }
  json out = json::array();
  for (std::size_t i = 0; i < materials.size(); ++i) {
    try {
      out.push_back(homogenize_row(materials[i], angle_deg));
    } catch (const std::exception& e) {
      std::cerr << "error: " << file << ": " << (pointers[i].empty() ? "(document)" : pointers[i]) << ": material \""
                << materials[i].value("name", "") << "\": " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  if (as_json)
    std::cout << out.dump(2) << "\n";
  else
    print_rows(out, angle_deg);
  return 0;
}

struct HomogenizeArgs {
  std::string material;
  double angle = 0.0;
  bool as_json = false;
};

}  // namespace

void add_homogenize_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<HomogenizeArgs>();
  auto* sub =
      app.add_subcommand("homogenize", "Effective in-plane compliances and moduli of an architecture (periodic cell)");
  sub->add_option("material", args->material, "A material (JSON object as in a manifest's materials) or a manifest")
      ->required();
  sub->add_option("--angle", args->angle, "Report in axes turned by this angle [deg] from the brick rows");
  sub->add_flag("--json", args->as_json, "Machine-readable output");
  sub->footer(
      "Example:\n  toughness homogenize examples/materials/nacre.json --json\n"
      "Prints a11, a22, a12, a66 (and a16, a26), E1, E2, G12, nu12, with the closed forms of\n"
      "docs/physics.md section 1 for comparison.");
  set_action_when_given(sub, action, [args] { return homogenize(args->material, args->angle, args->as_json); });
}

}  // namespace toughness::cli
