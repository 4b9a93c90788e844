// The `toughness` program: run, validate, cases, solve, homogenize, pd, calibrate, report, inspect, version.
// Exit codes: 0 success, 1 some cases failed, 2 bad input or a refused start, 3 a write failed (disk full),
// 130 interrupted.
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/fracture.hpp"
#include "brick_mortar/homogenize.hpp"
#include "campaign/manifest.hpp"
#include "campaign/result_store.hpp"
#include "campaign/runner.hpp"
#include "commands.hpp"
#include "core/exec.hpp"
#include "core/trace.hpp"
#include "pd/pd_input.hpp"
#include "pd/pd_run.hpp"
#include "toughness/build_info.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace toughness;
using namespace toughness::studies;

using toughness::cli::kExitBadInput;
using toughness::cli::kExitFailedCases;
using toughness::cli::kExitInterrupted;

void toughness::cli::print_input_error(const InputError& e, bool as_json, const std::string& file) {
  if (as_json) {
    json errs = json::array();
    for (const auto& d : e.diagnostics())
      errs.push_back({{"file", d.file},
                      {"pointer", d.pointer},
                      {"expected", d.expected},
                      {"found", d.found},
                      {"message", d.message()}});
    std::cout << json{{"file", file}, {"valid", false}, {"errors", errs}}.dump(2) << "\n";
    return;
  }
  for (const auto& d : e.diagnostics()) std::cerr << "error: " << d.message() << "\n";
  std::cerr << e.diagnostics().size() << " error" << (e.diagnostics().size() == 1 ? "" : "s") << " in " << file
            << "; nothing was run\n";
}

int toughness::cli::run_error_exit(const std::exception& e) {
  const bool write = dynamic_cast<const WriteError*>(&e) != nullptr;
  std::cerr << "error: " << e.what() << (write ? " (results stored before are intact)" : "") << "\n";
  return write ? kExitWriteFailed : kExitBadInput;
}

namespace {

using toughness::cli::print_input_error;
using toughness::cli::run_error_exit;

std::string fmt_g(double v, int prec = 4) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", prec, v);
  return buf;
}

std::string value_text(const json& v) {
  if (v.is_number_float()) return fmt_g(v.get<double>(), 6);
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

/// "i/N" with decimal digits only and 0 <= i < N into index and count; false for anything else
/// ("0/2/3", "1/x", " 1/2", "-0/2").
bool parse_shard(const std::string& text, int& index, int& count) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return false;
  auto number = [](const std::string& t, int& out) {
    if (t.empty() || t.size() > 9 || t.find_first_not_of("0123456789") != std::string::npos) return false;
    out = std::stoi(t);
    return true;
  };
  int i = 0, n = 0;
  if (!number(text.substr(0, slash), i) || !number(text.substr(slash + 1), n) || n < 1 || i >= n) return false;
  index = i;
  count = n;
  return true;
}

/// The message for a results file that is absent or a folder, in the words of the input readers; ""
/// when it is a file.
std::string missing_results(const std::string& path) {
  std::error_code ec;
  const char* found = !fs::exists(path, ec) ? "no such file" : fs::is_directory(path, ec) ? "a directory" : nullptr;
  return found ? Diagnostic{path, "", "a results file (HDF5)", found}.message() : "";
}

/// The manifest's warnings on stderr, one line each.
void print_warnings(const Manifest& m) {
  for (const auto& w : m.warnings) std::cerr << "warning: " << m.file << ": " << w << "\n";
}

/// What kind of input `file` holds, judged by its top-level keys: a PD input has "grid", a lone material
/// has "brick" or "mortar" and no "materials"; anything else (also a file that does not parse) is read
/// as a manifest, whose reader reports what is wrong with it.
enum class InputKind { manifest, pd, material };

InputKind input_kind(const std::string& file) {
  try {
    const json doc = parse_json_text(read_input_file(file), file);
    if (!doc.is_object() || doc.contains("materials")) return InputKind::manifest;
    if (doc.contains("grid")) return InputKind::pd;
    if (doc.contains("brick") || doc.contains("mortar")) return InputKind::material;
  } catch (const InputError&) {
  }
  return InputKind::manifest;
}

/// `validate` on a PD input: every check of `toughness pd` before it builds the grid; runs nothing.
int validate_pd(const std::string& file, bool as_json) {
  try {
    const PdInput in = load_pd_input(file);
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
  } catch (const InputError& e) {
    print_input_error(e, as_json, file);
    return kExitBadInput;
  }
}

/// `validate` on a lone material (the input of `homogenize`): the checks of a manifest's materials entry.
int validate_material(const std::string& file, bool as_json) {
  try {
    const std::vector<json> materials = load_materials(file);
    const std::string name = materials.at(0).value("name", "");
    if (as_json)
      std::cout
          << json{{"file", file}, {"valid", true}, {"kind", "material"}, {"material", name}, {"errors", json::array()}}
                 .dump(2)
          << "\n";
    else
      std::cout << file << ": valid. Material \"" << name << "\"\n";
    return 0;
  } catch (const InputError& e) {
    print_input_error(e, as_json, file);
    return kExitBadInput;
  }
}

/// The largest case for validate --json: index, label, particles, unit, estimated bytes (null if none).
json largest_case_json(const LargestCase& l) {
  if (!(l.bytes > 0.0)) return nullptr;
  return {{"index", l.index}, {"label", l.label}, {"particles", l.particles}, {"unit", l.unit}, {"bytes", l.bytes}};
}

int cmd_validate(const std::string& file, bool as_json, std::size_t max_cases) {
  if (cli::is_calibration_file(file)) return cli::validate_calibration(file, as_json);
  if (const InputKind kind = input_kind(file); kind == InputKind::pd)
    return validate_pd(file, as_json);
  else if (kind == InputKind::material)
    return validate_material(file, as_json);
  try {
    const Manifest m = load_manifest(file, max_cases, CaseList::count);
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
        std::cout << "Largest case: " << describe({m.largest.particles, m.largest.bytes, m.largest.unit}) << " (case "
                  << m.largest.index << ": " << m.largest.label << ")\n";
    }
    return 0;
  } catch (const InputError& e) {
    print_input_error(e, as_json, file);
    return kExitBadInput;
  }
}

int cmd_cases(const std::string& file, bool as_json, std::size_t max_cases) {
  try {
    const Manifest m = load_manifest(file, max_cases);
    print_warnings(m);
    if (as_json) {
      json out = json::array();
      for (const auto& c : m.cases)
        out.push_back({{"index", c.index},
                       {"id", c.id},
                       {"material", c.parameters["material"]["name"]},
                       {"specimen", c.parameters["specimen"]["name"]},
                       {"swept", c.swept},
                       {"parameters", c.parameters}});
      std::cout << out.dump(2) << "\n";
      return 0;
    }
    std::cout << "index  id                 material / specimen  swept parameters (SI)\n";
    for (const auto& c : m.cases) {
      char head[64];
      std::snprintf(head, sizeof head, "%5zu  %s  ", c.index, c.id.c_str());
      std::cout << head << c.label() << "\n";
    }
    std::cout << m.cases.size() << " cases\n";
    return 0;
  } catch (const InputError& e) {
    print_input_error(e, false, file);
    return kExitBadInput;
  }
}

int cmd_run(const std::string& file, std::string output, const RunOptions& opt, std::size_t max_cases) {
  Manifest m;
  try {
    m = load_manifest(file, max_cases);
    print_warnings(m);
  } catch (const InputError& e) {
    print_input_error(e, false, file);
    return kExitBadInput;
  }
  if (output.empty()) output = fs::path(file).stem().string() + ".h5";
  if (const auto why = cli::output_conflict(output, file); !why.empty()) {
    std::cerr << "error: " << why << "\n";
    return kExitBadInput;
  }
  if (const auto why = cli::campaign_conflict(output, m.name); !why.empty() && !opt.force) {
    std::cerr << "error: " << why << "; --force replaces it (and reruns every case)\n";
    return kExitBadInput;
  }
  install_interrupt_handler();
  const bool fields = m.output.store_fields;
  const double window = m.output.field_window;
  RunSummary s;
  try {
    s = run_campaign(m, output, opt, [&](const CaseSpec& c, const core::Exec& exec) {
      auto r = run_case(c.parameters, exec, fields);
      if (window > 0.0) window_fields(r, window);
      return r;
    });
  } catch (const std::exception& e) {
    return run_error_exit(e);
  }
  if (!opt.quiet) {
    std::fprintf(stderr,
                 "%s: %zu of %zu cases done, %zu failed (%zu run now, %zu failed now, %zu skipped) in %.1f s -> %s\n",
                 s.interrupted ? "interrupted" : "finished", s.done_total, m.cases.size(), s.failed_total, s.ran,
                 s.failed_now, s.skipped, s.elapsed, output.c_str());
    if (s.failed_total > 0)
      std::fprintf(stderr, "see the messages with: toughness inspect %s; rerun failed cases with --retry-failed\n",
                   output.c_str());
  }
  if (s.interrupted) return kExitInterrupted;
  return s.failed_total > 0 ? kExitFailedCases : 0;
}

int cmd_report(const std::string& results, std::string outdir) {
  if (const auto why = missing_results(results); !why.empty()) {
    std::cerr << "error: " << why << "\n";
    return kExitBadInput;
  }
  if (outdir.empty()) outdir = fs::path(results).stem().string() + "-report";
  const char* py_env = std::getenv("TOUGHNESS_PYTHON");
  const std::string python = py_env && *py_env ? py_env : python_executable;
  const char* rp_env = std::getenv("TOUGHNESS_REPORTS_PATH");
  std::string pythonpath = rp_env && *rp_env ? rp_env : reports_source_dir;
  if (const char* old = std::getenv("PYTHONPATH"); old && *old) pythonpath += std::string(":") + old;
  const pid_t pid = fork();
  if (pid < 0) {
    std::perror("fork");
    return kExitBadInput;
  }
  if (pid == 0) {
    setenv("PYTHONPATH", pythonpath.c_str(), 1);
    std::vector<std::string> args{python, "-m", "toughness_reports", results, "-o", outdir};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(python.c_str(), argv.data());
    std::perror(("error: toughness report cannot run " + python).c_str());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : kExitBadInput;
}

int cmd_inspect(const std::string& results, const std::string& id, bool as_json) {
  if (const auto why = missing_results(results); !why.empty()) {
    std::cerr << "error: " << why << "\n";
    return kExitBadInput;
  }
  try {
    if (!id.empty()) {
      const json c = read_case(results, id);
      if (as_json) {
        std::cout << c.dump(2) << "\n";
        return 0;
      }
      std::cout << "case " << c["id"].get<std::string>() << ": " << c["status"].get<std::string>();
      if (!c["message"].get<std::string>().empty()) std::cout << " (" << c["message"].get<std::string>() << ")";
      std::cout << ", " << fmt_g(c["wall_time"].get<double>(), 3) << " s\nparameters:\n"
                << c["parameters"].dump(2) << "\nresults:\n";
      for (const auto& [k, v] : c["summary"].items())
        std::cout << "  " << k << " = " << value_text(v) << " " << c["units"].value(k, "") << "\n";
      std::cout << "solver: " << c["solver_stats"].dump() << "\n";
      if (c.contains("datasets"))
        for (const auto& [g, names] : c["datasets"].items()) std::cout << g << ": " << names.dump() << "\n";
      return 0;
    }
    const json prov = read_provenance(results);
    const json rows = read_summary(results);
    if (as_json) {
      std::cout << json{{"provenance", prov}, {"summary", rows}}.dump(2) << "\n";
      return 0;
    }
    std::cout << results << ": campaign \"" << prov["campaign"].get<std::string>() << "\", "
              << prov["n_done"].get<long long>() << " done, " << prov["n_failed"].get<long long>() << " failed of "
              << prov["n_cases"].get<long long>() << " cases\n"
              << "toughness " << prov["toolkit_version"].get<std::string>() << " ("
              << prov["git_sha"].get<std::string>() << "), model " << prov["model_version"].get<std::string>()
              << ", written " << prov["created"].get<std::string>() << "\n\n";
    std::printf("%5s  %-16s  %-6s  %-24s  %8s  %12s  %12s  %8s\n", "index", "id", "status", "material / specimen",
                "a/W", "G_energy", "G_compliance", "time/s");
    for (const auto& r : rows) {
      auto num = [&](const char* k) { return r.contains(k) && r[k].is_number() ? r[k].get<double>() : std::nan(""); };
      const std::string who = r.value("material", "") + " / " + r.value("specimen", "");
      std::printf("%5lld  %-16s  %-6s  %-24.24s  %8s  %12s  %12s  %8s\n", r.value("index", 0LL),
                  r.value("id", "").c_str(), r.value("status", "").c_str(), who.c_str(), fmt_g(num("a_over_w")).c_str(),
                  fmt_g(num("G_energy")).c_str(), fmt_g(num("G_compliance")).c_str(),
                  fmt_g(num("wall_time"), 3).c_str());
    }
    std::cout << "\n(G in J/m^2; details of one case: toughness inspect " << results << " <id>)\n";
    return 0;
  } catch (const std::out_of_range& e) {  // no such case
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << results << ": cannot read it as a toughness results file (" << e.what() << ")\n";
    return kExitBadInput;
  }
}

int cmd_pd(const std::string& file, const std::string& output, int threads, bool as_json) {
  try {
    const PdInput in = load_pd_input(file);
    for (const auto& w : in.warnings) std::cerr << "warning: " << file << ": " << w << "\n";
    PdRunOptions opt;
    opt.output = output.empty() ? std::filesystem::path(file).stem().string() + ".h5" : output;
    if (const auto why = cli::output_conflict(opt.output, file); !why.empty()) {
      std::cerr << "error: " << why << "\n";
      return kExitBadInput;
    }
    opt.threads = threads;
    opt.progress = true;
    const json s = run_pd(in, opt);
    if (as_json) {
      std::cout << s.dump(2) << "\n";
      return 0;
    }
    std::cout << s["name"].get<std::string>() << ": " << s["model"].get<std::string>() << " "
              << s["dimension"].get<std::string>() << ", " << s["points"] << " points, " << s["bonds"]
              << " bonds, horizon " << fmt_g(s["horizon"].get<double>()) << " m\n";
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
  } catch (const InputError& e) {
    print_input_error(e, as_json, file);
    return kExitBadInput;
  }
}

int cmd_version(bool as_json) {
  const json v{{"toughness", toolkit_version},
               {"git_sha", git_sha()},
               {"model_version", kModelVersion},
               {"build_type", build_type},
               {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                             std::to_string(EIGEN_MINOR_VERSION)},
               {"hdf5", hdf5_version},
               {"threads", core::available_threads()},
               {"python", python_executable}};
  if (as_json)
    std::cout << v.dump(2) << "\n";
  else
    std::cout << "toughness " << toolkit_version << " (" << git_sha() << ", " << build_type << ")\nmodel "
              << kModelVersion << "\nEigen " << v["eigen"].get<std::string>() << ", HDF5 " << hdf5_version << ", "
              << core::available_threads() << " threads\nreports: " << python_executable << "\n";
  return 0;
}

}  // namespace

namespace {

/// The periodic cell of one resolved material as the JSON row `homogenize` prints. Throws
/// std::runtime_error with the reason when the cell is singular or its moduli are not physical.
json homogenize_row(const json& m, double angle_deg) {
  BrickCase c;
  read_material(m, c);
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

}  // namespace

int cmd_homogenize(const std::string& file, double angle_deg, bool as_json) {
  std::vector<json> materials;
  std::vector<std::string> pointers;
  try {
    materials = load_materials(file, &pointers);
  } catch (const InputError& e) {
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
  if (as_json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  for (const auto& r : out) {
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
  return 0;
}

int cmd_solve(const std::string& file, const std::string& which, std::string output, int threads, bool as_json,
              std::size_t max_cases) {
  Manifest m;
  try {
    m = load_manifest(file, max_cases);
    print_warnings(m);
  } catch (const InputError& e) {
    print_input_error(e, as_json, file);
    return kExitBadInput;
  }
  std::size_t pick = 0;
  if (m.cases.size() > 1 || !which.empty()) {
    bool found = false;
    for (std::size_t i = 0; i < m.cases.size(); ++i)
      if (m.cases[i].id == which || std::to_string(i) == which) pick = i, found = true;
    if (!found) {
      std::cerr << "error: " << file << " expands to " << m.cases.size()
                << " cases; choose one with --case <index or id> (list them with: toughness cases " << file << ")\n";
      return kExitBadInput;
    }
  }
  const CaseSpec chosen = m.cases[pick];
  m.cases = {chosen};
  m.cases[0].index = 0;
  if (output.empty()) output = fs::path(file).stem().string() + ".h5";
  for (const auto& why : {cli::output_conflict(output, file), cli::campaign_conflict(output, m.name)})
    if (!why.empty()) {
      std::cerr << "error: " << why << "; choose another -o\n";
      return kExitBadInput;
    }
  RunOptions ro;
  ro.jobs = 1;
  ro.force = true;
  ro.quiet = as_json;
  CaseResult result;
  const bool fields = m.output.store_fields;
  install_interrupt_handler();
  RunSummary s;
  try {
    s = run_campaign(m, output, ro, [&](const CaseSpec& c, const core::Exec&) {
      const core::Exec exec{core::Backend::host, threads > 0 ? threads : core::available_threads()};
      result = run_case(c.parameters, exec, fields);
      if (m.output.field_window > 0.0) window_fields(result, m.output.field_window);
      return result;
    });
  } catch (const std::exception& e) {
    return run_error_exit(e);
  }
  if (s.interrupted) return kExitInterrupted;
  if (s.failed_total > 0) {
    std::cerr << "case failed; see: toughness inspect " << output << "\n";
    return kExitFailedCases;
  }
  if (as_json) {
    std::cout << json{{"file", file},
                      {"case", chosen.id},
                      {"label", chosen.label()},
                      {"results", output},
                      {"summary", result.summary},
                      {"units", result.units},
                      {"solver", result.solver_stats}}
                     .dump(2)
              << "\n";
    return 0;
  }
  std::printf("case %s: %s -> %s\n", chosen.id.c_str(), chosen.label().c_str(), output.c_str());
  for (const auto& [k, v] : result.summary.items())
    std::printf("  %-24s %14s %s\n", k.c_str(), fmt_g(v.is_number() ? v.get<double>() : NAN, 6).c_str(),
                result.units.value(k, "").c_str());
  std::printf("  solver: %s\n", result.solver_stats.dump().c_str());
  return 0;
}

int main(int argc, char** argv) {
  // HDF5 failures are reported as one line each by the code that meets them; its own stack dumps are
  // for debugging only
  if (!std::getenv("TOUGHNESS_DEBUG_HDF5")) H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  // the solvers' trace (core/trace.hpp): TOUGHNESS_TRACE=ramp,newton,region,inner,cholmod,low_rank or all
  if (const char* topics = std::getenv("TOUGHNESS_TRACE")) {
    try {
      core::set_trace(core::parse_trace_topics(topics));
    } catch (const std::invalid_argument& e) {
      std::cerr << "error: TOUGHNESS_TRACE: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  CLI::App app{
      "toughness: fracture toughness of architected materials from particle models.\n"
      "Expand a campaign manifest into cases, run them, store everything in HDF5, report."};
  app.require_subcommand(1);
  app.footer(
      "Typical session:\n"
      "  toughness validate examples/campaigns/quickstart.json\n"
      "  toughness run examples/campaigns/quickstart.json -o results/quickstart.h5\n"
      "  toughness report results/quickstart.h5 -o results/quickstart-report\n"
      "Exit codes: 0 success, 1 some cases failed, 2 bad input or a refused start (results file in use,\n"
      "-o naming an input, a folder or another campaign's results), 3 a write failed (disk full; earlier\n"
      "results intact), 130 interrupted.\n"
      "Manifest format: docs/manifest.md; results layout: docs/results.md.");

  std::string manifest, output, results, case_id_arg, shard;
  bool as_json = false, allow_large = false;
  RunOptions ro;

  auto* run = app.add_subcommand("run", "Run every case of a campaign manifest (resumes: finished cases are skipped)");
  run->add_option("manifest", manifest, "Campaign manifest (JSON)")->required();
  run->add_option("-o,--output", output, "Results file (default: <manifest name>.h5 in the current directory)");
  run->add_option("-j,--jobs", ro.jobs, "Cases run at once (default: one per core)")->check(CLI::NonNegativeNumber);
  run->add_flag("--force", ro.force, "Rerun cases already in the results file");
  run->add_flag("--retry-failed", ro.retry_failed, "Rerun cases recorded as failed");
  run->add_option("--shard", shard, "Run only shard i of N (i/N, 0-based): cases with index % N == i");
  run->add_flag("-q,--quiet", ro.quiet, "No progress output");
  run->add_flag("--allow-large", allow_large, "Expand a manifest of more than 100000 cases (refused otherwise)");
  run->footer(
      "Example:\n  toughness run examples/campaigns/quickstart.json -o results/quickstart.h5 -j 2\n"
      "Progress (cases done / total, failures, elapsed, ETA) goes to stderr. Ctrl-C (also SIGTERM, SIGHUP)\n"
      "is acknowledged at once and stops after the cases in flight; a second one stops at once. Every\n"
      "finished case is kept and the next run resumes from there.");

  auto* val = app.add_subcommand(
      "validate",
      "Parse and check a manifest (or a calibration file, PD input, material), count its cases; runs nothing");
  val->add_option("manifest", manifest, "Campaign manifest, calibration file, PD input or material (JSON)")->required();
  val->add_flag("--json", as_json, "Machine-readable output");
  val->add_flag("--allow-large", allow_large, "Expand a manifest of more than 100000 cases (refused otherwise)");
  val->footer(
      "Example:\n  toughness validate examples/campaigns/quickstart.json --json\n"
      "Every error names the file, the JSON path, what was expected and what was found (exit 2). An option\n"
      "a case's solver or material does not use (tangent with FIRE, ramp keys with the linear solver, ...)\n"
      "is accepted with a warning on stderr naming its path (docs/manifest.md, Validation). Every case is\n"
      "sized before anything is built: the largest is printed (particles, memory), and a case beyond this\n"
      "machine's memory is an error naming the width or the grid spacing (a unit typo, e.g. mm for um).");

  auto* cases = app.add_subcommand("cases", "List the expanded cases of a manifest with their ids");
  cases->add_option("manifest", manifest, "Campaign manifest (JSON)")->required();
  cases->add_flag("--json", as_json, "Machine-readable output (with each case's resolved SI parameters)");
  cases->add_flag("--allow-large", allow_large, "Expand a manifest of more than 100000 cases (refused otherwise)");
  cases->footer("Example:\n  toughness cases examples/campaigns/quickstart.json");

  std::string which;
  int threads = 0;
  double angle = 0.0;
  auto* sol = app.add_subcommand("solve",
                                 "Run one case (a manifest that expands to one case, or --case) and print its summary");
  sol->add_option("case_file", manifest, "Manifest (JSON) describing the case")->required();
  sol->add_option("--case", which, "Index or id of the case when the manifest expands to several");
  sol->add_option("-o,--output", output, "Results file (default: <file name>.h5)");
  sol->add_option("-t,--threads", threads, "Threads inside the solver (default: all)")->check(CLI::NonNegativeNumber);
  sol->add_flag("--json", as_json, "Machine-readable summary on stdout");
  sol->add_flag("--allow-large", allow_large, "Expand a manifest of more than 100000 cases (refused otherwise)");
  sol->footer(
      "Example:\n  toughness solve examples/cases/sent-cohesive.json\n"
      "Solver \"linear\" computes G by crack extension and compliance; \"newton\", \"fire\" and\n"
      "\"monte_carlo\" ramp the grip opening and record P, U, dissipation and every interface failure.");

  auto* hom =
      app.add_subcommand("homogenize", "Effective in-plane compliances and moduli of an architecture (periodic cell)");
  hom->add_option("material", manifest, "A material (JSON object as in a manifest's materials) or a manifest")
      ->required();
  hom->add_option("--angle", angle, "Report in axes turned by this angle [deg] from the brick rows");
  hom->add_flag("--json", as_json, "Machine-readable output");
  hom->footer(
      "Example:\n  toughness homogenize examples/materials/nacre.json --json\n"
      "Prints a11, a22, a12, a66 (and a16, a26), E1, E2, G12, nu12, with the closed forms of\n"
      "docs/physics.md section 1 for comparison.");

  auto* pdc = app.add_subcommand(
      "pd", "Run one peridynamic simulation (PMB or LPS, 2D or 3D; Verlet or ADR) from a JSON input");
  pdc->add_option("input", manifest, "PD input (JSON): grid, material, regions, precracks, conditions, run, observe")
      ->required();
  pdc->add_option("-o,--output", output, "Results file (default: <input name>.h5)");
  pdc->add_option("-t,--threads", threads, "Threads (default: all)")->check(CLI::NonNegativeNumber);
  pdc->add_flag("--json", as_json, "Machine-readable summary on stdout");
  pdc->footer(
      "Examples:\n  toughness pd examples/pd/plate-tension.json\n  toughness pd examples/pd/bar-adr.json --json\n"
      "Material by E (or K), Poisson's ratio (LPS) and fracture energy G0: c and s0 follow from\n"
      "docs/physics.md section 2. The time step defaults to 0.8 of the stable one. docs/pd-input.md lists every key.\n"
      "Writes /history (energies, reactions, damage, crack tip), /fields (u, v, damage, energy density),\n"
      "the resolved input and /summary.");

  int cal_jobs = 0;
  bool quiet = false;
  auto* calc = app.add_subcommand(
      "calibrate", "Fit model parameters to reference data (NLopt), with standard errors and identifiability");
  calc->add_option("calibration", manifest,
                   "Calibration file (JSON): base manifest, parameters, reference data, optimizer")
      ->required();
  calc->add_option("-o,--output", output,
                   "Results file (default: <file name>.h5); its .parts folder keeps every evaluated case");
  calc->add_option("-j,--jobs", cal_jobs, "Cases solved at once (default: one per core)")
      ->check(CLI::NonNegativeNumber);
  calc->add_flag("--json", as_json,
                 "Print the result (parameters, standard errors, objective, stopping reason) as JSON");
  calc->add_flag("-q,--quiet", quiet, "No progress output");
  calc->footer(
      "Example:\n  toughness validate examples/calibration/mortar-modulus.json\n"
      "  toughness calibrate examples/calibration/mortar-modulus.json -o results/calib.h5\n"
      "  toughness report results/calib.h5 -o results/calib-report\n"
      "Every evaluation is a set of ordinary cases stored in <output>.parts: a rerun after Ctrl-C or a crash\n"
      "replays what is stored and continues, with the same result. Progress (evaluations, best objective,\n"
      "parameters, elapsed, ETA) goes to stderr. The file format: docs/calibration.md.");

  auto* rep = app.add_subcommand("report", "Write figures (PNG, PDF) and an index.html from a results file");
  rep->add_option("results", results, "Results file (HDF5)")->required();
  rep->add_option("-o,--output", output, "Report directory (default: <results name>-report)");
  rep->footer(
      "Example:\n  toughness report results/quickstart.h5 -o results/quickstart-report\n"
      "Then open results/quickstart-report/index.html in a browser.");

  auto* ins = app.add_subcommand("inspect", "Show provenance and the summary table, or one case in detail");
  ins->add_option("results", results, "Results file (HDF5)")->required();
  ins->add_option("case_id", case_id_arg, "A case id from the summary");
  ins->add_flag("--json", as_json, "Machine-readable output");
  ins->footer(
      "Examples:\n  toughness inspect results/quickstart.h5\n  toughness inspect results/quickstart.h5 3f2a9c... "
      "--json");

  auto* ver = app.add_subcommand("version", "Print version, git sha, model version and libraries");
  ver->add_flag("--json", as_json, "Machine-readable output");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }

  const std::size_t max_cases = allow_large ? SIZE_MAX : kMaxCases;
  auto dispatch = [&]() -> int {
    if (*run) {
      if (!shard.empty() && !parse_shard(shard, ro.shard_index, ro.shard_count)) {
        std::cerr << "error: --shard: expected i/N with 0 <= i < N, found \"" << shard << "\"\n";
        return kExitBadInput;
      }
      return cmd_run(manifest, output, ro, max_cases);
    }
    if (*val) return cmd_validate(manifest, as_json, max_cases);
    if (*sol) return cmd_solve(manifest, which, output, threads, as_json, max_cases);
    if (*hom) return cmd_homogenize(manifest, angle, as_json);
    if (*pdc) return cmd_pd(manifest, output, threads, as_json);
    if (*cases) return cmd_cases(manifest, as_json, max_cases);
    if (*calc) return cli::calibrate(manifest, output, cal_jobs, as_json, quiet);
    if (*rep) return cmd_report(results, output);
    if (*ins) return cmd_inspect(results, case_id_arg, as_json);
    if (*ver) return cmd_version(as_json);
    return kExitBadInput;
  };
  try {
    return dispatch();
  } catch (const std::exception& e) {  // a last resort: every known failure has its own message above
    return run_error_exit(e);
  } catch (...) {
    std::cerr << "error: unknown exception\n";
    return kExitBadInput;
  }
}
