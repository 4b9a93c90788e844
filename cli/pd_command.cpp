// `toughness pd`: runs one simulation on a peridynamic grid (PMB, LPS or the SPH solid, 2D or 3D; Verlet or
// ADR) and prints its summary; `toughness sph` is the same for an input whose model is "sph".
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "common.hpp"
#include "pd/pd_input.hpp"
#include "pd/pd_run.hpp"

namespace toughness::cli {

using nlohmann::json;

namespace {

int pd(const std::string& file, const std::string& output, int threads, bool as_json, bool sph_only) {
  try {
    const studies::PdInput in = studies::load_pd_input(file);
    if (sph_only && in.model != "sph")
      throw studies::InputError({{file, "/material/model", "\"sph\" for toughness sph (toughness pd runs PMB and LPS)",
                                  "\"" + in.model + "\""}});
    for (const auto& w : in.warnings) std::cerr << "warning: " << file << ": " << w << "\n";
    studies::PdRunOptions opt;
    opt.output = output.empty() ? std::filesystem::path(file).stem().string() + ".h5" : output;
    if (const auto why = output_conflict(opt.output, file); !why.empty()) {
      std::cerr << "error: " << why << "\n";
      return kExitBadInput;
    }
    opt.threads = threads;
    opt.progress = true;
    const json s = studies::run_pd(in, opt);
    if (as_json) {
      std::cout << s.dump(2) << "\n";
      return 0;
    }
    const bool sph = in.model == "sph";
    std::cout << s["name"].get<std::string>() << ": " << s["model"].get<std::string>() << " "
              << s["dimension"].get<std::string>() << ", " << s["points"] << (sph ? " particles, " : " points, ")
              << s["bonds"] << (sph ? " pairs, support " : " bonds, horizon ") << fmt_g(s["horizon"].get<double>())
              << " m\n";
    if (in.integrator == "verlet")
      std::cout << "  Verlet: " << s["steps"] << " steps of " << fmt_g(s["time_step"].get<double>()) << " s (stable "
                << fmt_g(s["stable_time_step"].get<double>()) << " s), end time " << fmt_g(s["end_time"].get<double>())
                << " s\n";
    else
      std::cout << "  ADR: " << s["force_evaluations"] << " force evaluations, "
                << (s["all_steps_converged"].get<bool>() ? "every load step converged"
                                                         : "NOT every load step converged")
                << "\n";
    std::cout << "  broken bonds " << s["broken_bonds"] << " (" << s["bonds_cut_by_precracks"]
              << " by pre-cracks), max damage " << fmt_g(s["max_damage"].get<double>())
              << ", final kinetic / strain energy " << fmt_g(s["final_kinetic_energy"].get<double>()) << " / "
              << fmt_g(s["final_strain_energy"].get<double>()) << " J\n";
    if (s.contains("peak_reaction"))
      for (const auto& [reg, comps] : s["peak_reaction"].items()) {
        std::cout << "  peak reaction on " << reg << ":";
        for (const auto& [ax, v] : comps.items()) std::cout << " " << ax << " " << fmt_g(v.get<double>()) << " N";
        std::cout << "\n";
      }
    std::cout << "  " << fmt_g(s["run_seconds"].get<double>()) << " s on " << s["threads"] << " thread(s), "
              << fmt_g(s["ns_per_bond_visit"].get<double>(), 3) << " ns per bond visit; results in " << opt.output
              << "\n";
    return 0;
  } catch (const studies::InputError& e) {
    print_input_error(e, as_json, file);
    return kExitBadInput;
  }
}

struct PdArgs {
  std::string input, output;
  int threads = 0;
  bool as_json = false;
};

}  // namespace

namespace {

/// One of the two run subcommands: its input, output, threads and --json, and its action.
void add_run_subcommand(CLI::App& app, Action& action, const char* name, const char* description,
                        const char* input_help, const char* footer, bool sph_only) {
  auto args = std::make_shared<PdArgs>();
  auto* sub = app.add_subcommand(name, description);
  sub->add_option("input", args->input, input_help)->required();
  sub->add_option("-o,--output", args->output, "Results file (default: <input name>.h5)");
  sub->add_option("-t,--threads", args->threads, "Threads (default: all)")->check(CLI::NonNegativeNumber);
  sub->add_flag("--json", args->as_json, "Machine-readable summary on stdout");
  sub->footer(footer);
  set_action_when_given(
      sub, action, [args, sph_only] { return pd(args->input, args->output, args->threads, args->as_json, sph_only); });
}

}  // namespace

void add_pd_command(CLI::App& app, Action& action) {
  add_run_subcommand(
      app, action, "pd",
      "Run one simulation on a peridynamic grid (PMB, LPS or the SPH solid; 2D or 3D; Verlet or ADR) from a JSON "
      "input",
      "PD input (JSON): grid, material, regions, precracks, conditions, run, observe",
      "Examples:\n  toughness pd examples/pd/plate-tension.json\n  toughness pd examples/pd/strip-adr.json --json\n"
      "Material by E (or K), Poisson's ratio (LPS, SPH) and fracture energy G0: c and s0 follow from\n"
      "docs/physics.md section 2. The time step defaults to 0.8 of the stable one. docs/pd-input.md lists every key.\n"
      "Writes /history (energies, reactions, damage, crack tip), /fields (u, v, damage, energy density),\n"
      "the resolved input and /summary.",
      false);
  add_run_subcommand(
      app, action, "sph", "Run one SPH solid simulation (total-Lagrangian, 2D or 3D; Verlet or ADR) from a JSON input",
      "SPH input (JSON): the PD input's keys with \"model\": \"sph\"",
      "Example:\n  toughness sph examples/pd/sph-strip-adr.json\n"
      "The input is a toughness pd input (docs/pd-input.md) whose material is \"model\": \"sph\" with E (or K),\n"
      "poisson_ratio, density, smoothing_factor h/dx (default 1.3: the grid's horizon is the support 2h),\n"
      "hourglass (the zero-energy mode control's gamma, default 0.1) and solid_law (linear or\n"
      "saint_venant_kirchhoff); docs/physics.md section 6. Fracture: cohesive_lines (2D segments along x or\n"
      "y, between rows of points) with the material's fracture_energy G0 and cohesive_strength; pairs break\n"
      "only across them (docs/physics.md section 6.3), and /history gains dissipated_energy. Writes the same\n"
      "/history, /fields and out.xdmf as toughness pd.",
      true);
}

}  // namespace toughness::cli
