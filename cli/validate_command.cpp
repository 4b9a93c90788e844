// `toughness validate`: checks a manifest, calibration file, PD input or material and counts its cases; runs nothing.
#include <cstddef>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/case_size.hpp"
#include "campaign/manifest.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "pd/pd_input.hpp"

namespace toughness::cli {

using nlohmann::json;

namespace {

/// What kind of input `file` holds, judged by its top-level keys: a PD input has "grid", a lone material
/// has "brick" or "mortar" and no "materials"; anything else (also a file that does not parse) is read
/// as a manifest, whose reader reports what is wrong with it.
enum class InputKind { manifest, pd, material };

InputKind input_kind(const std::string& file) {
  try {
    const json doc = studies::parse_json_text(studies::read_input_file(file), file);
    if (!doc.is_object() || doc.contains("materials")) return InputKind::manifest;
    if (doc.contains("grid")) return InputKind::pd;
    if (doc.contains("brick") || doc.contains("mortar")) return InputKind::material;
  } catch (const studies::InputError&) {
  }
  return InputKind::manifest;
}

/// `validate` on a PD input: every check of `toughness pd` before it builds the grid; runs nothing.
int validate_pd(const std::string& file, bool as_json) {
  try {
    const studies::PdInput in = studies::load_pd_input(file);
    for (const auto& w : in.warnings) std::cerr << "warning: " << file << ": " << w << "\n";
    const std::string dim = in.resolved["grid"].value("dimension", "");
    if (as_json)
      std::cout << json{{"file", file},
                        {"valid", true},
                        {"kind", "pd"},
                        {"name", in.name},
                        {"model", in.model},
                        {"dimension", dim},
                        {"integrator", in.integrator},
                        {"errors", json::array()},
                        {"warnings", in.warnings}}
                       .dump(2)
                << "\n";
    else
      std::cout << file << ": valid. PD input \"" << in.name << "\": " << in.model << " " << dim << ", "
                << in.integrator << "\n";
    return 0;
  } catch (const studies::InputError& e) {
    print_input_error(e, as_json, file);
    return kExitBadInput;
  }
}

/// `validate` on a lone material (the input of `homogenize`): the checks of a manifest's materials entry.
int validate_material(const std::string& file, bool as_json) {
  try {
    const std::vector<json> materials = studies::load_materials(file);
    const std::string name = materials.at(0).value("name", "");
    if (as_json)
      std::cout
          << json{{"file", file}, {"valid", true}, {"kind", "material"}, {"material", name}, {"errors", json::array()}}
                 .dump(2)
          << "\n";
    else
      std::cout << file << ": valid. Material \"" << name << "\"\n";
    return 0;
  } catch (const studies::InputError& e) {
    print_input_error(e, as_json, file);
    return kExitBadInput;
  }
}

/// The largest case for validate --json: index, label, particles, unit, estimated bytes (null if none).
json largest_case_json(const studies::LargestCase& l) {
  if (!(l.bytes > 0.0)) return nullptr;
  return {{"index", l.index}, {"label", l.label}, {"particles", l.particles}, {"unit", l.unit}, {"bytes", l.bytes}};
}

/// `validate` on a campaign manifest: every check, and the cases counted and sized without expanding them.
int validate_manifest(const std::string& file, bool as_json, std::size_t max_cases) {
  try {
    const studies::Manifest m = studies::load_manifest(file, max_cases, studies::CaseList::count);
    print_warnings(m);
    std::size_t nmat = m.canonical["materials"].size(), nspec = m.canonical["specimens"].size();
    if (as_json) {
      std::cout << json{{"file", file},
                        {"valid", true},
                        {"campaign", m.name},
                        {"cases", m.case_count},
                        {"materials", nmat},
                        {"specimens", nspec},
                        {"swept", m.swept_parameters},
                        {"manifest_hash", m.hash},
                        {"largest_case", largest_case_json(m.largest)},
                        {"errors", json::array()},
                        {"warnings", m.warnings}}
                       .dump(2)
                << "\n";
    } else {
      std::cout << file << ": valid. Campaign \"" << m.name << "\": " << m.case_count << " cases (" << nmat
                << " material" << (nmat == 1 ? "" : "s") << " x " << nspec << " specimen" << (nspec == 1 ? "" : "s");
      if (!m.swept_parameters.empty()) {
        std::cout << "; swept:";
        for (const auto& p : m.swept_parameters) std::cout << " " << p;
      }
      std::cout << ")\n";
      if (m.largest.bytes > 0.0)
        std::cout << "Largest case: " << studies::describe({m.largest.particles, m.largest.bytes, m.largest.unit})
                  << " (case " << m.largest.index << ": " << m.largest.label << ")\n";
    }
    return 0;
  } catch (const studies::InputError& e) {
    print_input_error(e, as_json, file);
    return kExitBadInput;
  }
}

int validate(const std::string& file, bool as_json, std::size_t max_cases) {
  if (is_calibration_file(file)) return validate_calibration(file, as_json);
  if (const InputKind kind = input_kind(file); kind == InputKind::pd)
    return validate_pd(file, as_json);
  else if (kind == InputKind::material)
    return validate_material(file, as_json);
  return validate_manifest(file, as_json, max_cases);
}

struct ValidateArgs {
  std::string file;
  bool as_json = false, allow_large = false;
};

}  // namespace

void add_validate_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<ValidateArgs>();
  auto* sub = app.add_subcommand(
      "validate",
      "Parse and check a manifest (or a calibration file, PD input, material), count its cases; runs nothing");
  sub->add_option("manifest", args->file, "Campaign manifest, calibration file, PD input or material (JSON)")
      ->required();
  sub->add_flag("--json", args->as_json, "Machine-readable output");
  add_allow_large_flag(sub, args->allow_large);
  sub->footer(
      "Example:\n  toughness validate examples/campaigns/quickstart.json --json\n"
      "Every error names the file, the JSON path, what was expected and what was found (exit 2). An option\n"
      "a case's solver or material does not use (tangent with FIRE, ramp keys with the linear solver, ...)\n"
      "is accepted with a warning on stderr naming its path (docs/manifest.md, Validation). Every case is\n"
      "sized before anything is built: the largest is printed (particles, memory), and a case beyond this\n"
      "machine's memory is an error naming the width or the grid spacing (a unit typo, e.g. mm for um).");
  set_action_when_given(sub, action,
                        [args] { return validate(args->file, args->as_json, max_cases(args->allow_large)); });
}

}  // namespace toughness::cli
