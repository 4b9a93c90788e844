// `toughness calibrate`: fits model parameters to reference data (NLopt); also validates calibration files.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/fracture.hpp"
#include "calibration/calibrate.hpp"
#include "calibration/results.hpp"
#include "campaign/farm.hpp"
#include "campaign/manifest.hpp"
#include "campaign/result_store.hpp"
#include "campaign/runner.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "core/exec.hpp"

namespace toughness::cli {

namespace fs = std::filesystem;
using nlohmann::json;
namespace cal = toughness::calibration;

namespace {

std::string parameters_text(const cal::CalibrationSpec& spec, const std::vector<double>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < spec.parameters.size(); ++i) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%s%s=%.5g%s%s", s.empty() ? "" : "  ", spec.parameters[i].name.c_str(), v[i],
                  spec.parameters[i].unit.empty() ? "" : " ", spec.parameters[i].unit.c_str());
    s += buf;
  }
  return s;
}

/// The cases of a calibration run like campaign cases, without fields (the calibration reads summaries
/// and load paths; hundreds of evaluations would otherwise fill the disk).
studies::CaseResult solve_case(const studies::CaseSpec& c, const core::Exec& exec) {
  return studies::run_case(c.parameters, exec, false);
}

void print_summary(const cal::Model& model, const cal::CalibrationResult& r) {
  const auto& spec = model.spec();
  if (r.best_start < 0) return;
  std::fprintf(stderr, "best (start %d, objective %.6g, chi2 %.6g):\n", r.best_start, r.best.objective, r.best.chi2);
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const auto& p = spec.parameters[i];
    std::fprintf(stderr, "  %-20s %.6g %s", p.name.c_str(), r.best.values[i], p.unit.c_str());
    if (r.uncertainty.computed)
      std::fprintf(stderr, "  +- %.3g (%.2f %%)", r.uncertainty.standard_error(static_cast<int>(i)),
                   100.0 * r.uncertainty.relative_standard_error(static_cast<int>(i)));
    std::fprintf(stderr, "\n");
  }
  for (const auto& w : r.uncertainty.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (!r.uncertainty.computed && !r.uncertainty.note.empty())
    std::fprintf(stderr, "no uncertainty: %s\n", r.uncertainty.note.c_str());
}

/// The cases per evaluation of `spec`, from a model on a scratch store in the temporary folder that is
/// removed again (lock file included) however this ends. Throws InputError for observations that do not
/// select exactly one case: run before a model opens the real store, a refused start leaves nothing.
std::size_t check_model(const cal::CalibrationSpec& spec) {
  struct Scratch {
    fs::path path;
    ~Scratch() {
      std::error_code ec;
      fs::remove_all(path.string() + ".parts", ec);
      fs::remove(path.string() + ".lock", ec);
      fs::remove(path, ec);
    }
  } scratch{fs::temp_directory_path() / ("toughness-validate-" + std::to_string(::getpid()) + ".h5")};
  const cal::Model model(spec, scratch.path.string(), 1, solve_case);
  return model.cases_per_evaluation();
}

}  // namespace

bool is_calibration_file(const std::string& file) {
  try {
    return cal::is_calibration(studies::parse_json_text(studies::read_input_file(file), file));
  } catch (const studies::InputError&) {
    return false;  // the manifest reader reports it
  }
}

int validate_calibration(const std::string& file, bool as_json) {
  try {
    const auto spec = cal::load_calibration(file);
    const std::size_t cases = check_model(spec);
    if (as_json) {
      json params = json::array();
      for (const auto& p : spec.parameters) params.push_back(p.name);
      std::cout << json{{"file", file},
                        {"valid", true},
                        {"kind", "calibration"},
                        {"calibration", spec.name},
                        {"parameters", params},
                        {"observations", spec.observations.size()},
                        {"cases_per_evaluation", cases},
                        {"algorithm", spec.optimizer.algorithm},
                        {"max_evaluations", spec.optimizer.max_evaluations},
                        {"errors", json::array()}}
                       .dump(2)
                << "\n";
    } else {
      std::cout << file << ": valid. Calibration \"" << spec.name << "\": " << spec.parameters.size() << " parameter"
                << (spec.parameters.size() == 1 ? "" : "s") << ", " << spec.observations.size() << " observation"
                << (spec.observations.size() == 1 ? "" : "s") << ", " << cases << " case" << (cases == 1 ? "" : "s")
                << " per evaluation, " << spec.optimizer.algorithm << " with at most " << spec.optimizer.max_evaluations
                << " evaluations\n";
    }
    return 0;
  } catch (const studies::InputError& e) {
    print_input_error(e, as_json, file);
    return kExitBadInput;
  }
}

namespace {

/// The end of a calibration on stderr: evaluations, cases solved and reused, why each start stopped,
/// and the best parameters with their standard errors.
void print_finished(const cal::Model& model, const cal::CalibrationResult& r, const std::string& output, bool tty) {
  std::fprintf(stderr, "%s%s: %zu evaluations (%zu cases solved, %zu read from the store) in %.1f s -> %s\n",
               tty ? "\n" : "", r.interrupted ? "interrupted" : "finished", r.records.size(), r.cases_solved,
               r.cases_reused, r.elapsed, output.c_str());
  for (std::size_t s = 0; s < r.starts.size(); ++s)
    std::fprintf(stderr, "  start %zu: %s after %d evaluations\n", s, r.starts[s].stop_reason.c_str(),
                 r.starts[s].evaluations);
  print_summary(model, r);
}

/// Fits the calibration; with `farm`, rank 0's side of the task farm: the other ranks solve cases too.
int calibrate(const std::string& file, std::string output, int jobs, bool as_json, bool quiet,
              studies::farm::CaseFarm* farm = nullptr) {
  cal::CalibrationSpec spec;
  try {
    spec = cal::load_calibration(file);
  } catch (const studies::InputError& e) {
    print_input_error(e, false, file);
    return kExitBadInput;
  }
  if (output.empty()) output = fs::path(file).stem().string() + ".h5";
  if (const auto why = output_conflict(output, file); !why.empty()) {
    std::cerr << "error: " << why << "\n";
    return kExitBadInput;
  }
  if (jobs <= 0) jobs = core::available_threads();
  studies::CaseFunction solve = solve_case;
  if (farm) {
    farm->start(json::object());
    jobs = farm->slots();
    solve = farm->solver(std::move(solve));
  }
  std::unique_ptr<cal::Model> model;
  try {
    check_model(spec);
    model = std::make_unique<cal::Model>(spec, output, jobs, solve);
  } catch (const studies::InputError& e) {
    print_input_error(e, false, file);
    return kExitBadInput;
  } catch (const std::exception& e) {
    return run_error_exit(e);
  }
  studies::install_interrupt_handler();
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  if (!quiet)
    std::fprintf(stderr,
                 "toughness calibrate: %s: %zu parameters, %zu observations, %zu cases per evaluation, %s, %d start%s, "
                 "%d jobs -> %s\n",
                 spec.name.c_str(), spec.parameters.size(), spec.observations.size(), model->cases_per_evaluation(),
                 spec.optimizer.algorithm.c_str(), spec.optimizer.multistart, spec.optimizer.multistart == 1 ? "" : "s",
                 jobs, output.c_str());
  double last = -1.0;
  auto progress = [&](int done, int budget, double best, const std::vector<double>& values, double t) {
    if (quiet || (t - last < 0.5 && done < budget)) return;
    last = t;
    const double eta = done > 0 ? t / done * std::max(0, budget - done) : -1.0;
    std::fprintf(stderr, "%s[eval %d/%d] best %.6g  %s  elapsed %s  ETA %s%s", tty ? "\r\033[K" : "", done, budget,
                 best, parameters_text(spec, values).c_str(), studies::clock_text(t).c_str(),
                 studies::clock_text(eta).c_str(), tty ? "" : "\n");
    std::fflush(stderr);
  };
  cal::CalibrationResult r;
  try {
    r = cal::calibrate(*model, progress, studies::interrupt_requested);
    cal::write_results(*model, r);
  } catch (const studies::WriteError& e) {
    if (tty) std::cerr << "\n";
    return run_error_exit(e);
  } catch (const std::exception& e) {
    std::cerr << (tty ? "\n" : "") << "error: " << e.what() << "\n";
    return kExitFailedCases;
  }
  if (!quiet) print_finished(*model, r, output, tty);
  if (as_json) std::cout << cal::result_json(*model, r).dump(2) << "\n";
  if (r.interrupted) return kExitInterrupted;
  if (r.best_start < 0) {
    std::cerr << "error: no evaluation succeeded: " << r.failure << "\n";
    return kExitFailedCases;
  }
  return 0;
}

struct CalibrateArgs {
  std::string file, output;
  int jobs = 0;
  bool as_json = false, quiet = false;
};

/// `calibrate`; under an MPI launcher a task farm: rank 0 runs the optimiser and the store, every rank
/// solves the evaluations' cases.
int calibrate_parsed(const CalibrateArgs& a) {
  const auto make = [](const json&) { return studies::CaseFunction(solve_case); };
  return studies::farm::run_as_farm(a.jobs, make, [&a](studies::farm::CaseFarm* farm) {
    try {
      return calibrate(a.file, a.output, a.jobs, a.as_json, a.quiet, farm);
    } catch (const std::exception& e) {
      return run_error_exit(e);
    }
  });
}

}  // namespace

void add_calibrate_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<CalibrateArgs>();
  auto* sub = app.add_subcommand(
      "calibrate", "Fit model parameters to reference data (NLopt), with standard errors and identifiability");
  sub->add_option("calibration", args->file,
                  "Calibration file (JSON): base manifest, parameters, reference data, optimizer")
      ->required();
  sub->add_option("-o,--output", args->output,
                  "Results file (default: <file name>.h5); its .parts folder keeps every evaluated case");
  sub->add_option("-j,--jobs", args->jobs, "Cases solved at once (default: one per core)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--json", args->as_json,
                "Print the result (parameters, standard errors, objective, stopping reason) as JSON");
  sub->add_flag("-q,--quiet", args->quiet, "No progress output");
  sub->footer(
      "Example:\n  toughness validate examples/calibration/mortar-modulus.json\n"
      "  toughness calibrate examples/calibration/mortar-modulus.json -o results/calib.h5\n"
      "  toughness report results/calib.h5 -o results/calib-report\n"
      "Every evaluation is a set of ordinary cases stored in <output>.parts: a rerun after Ctrl-C or a crash\n"
      "replays what is stored and continues, with the same result. Progress (evaluations, best objective,\n"
      "parameters, elapsed, ETA) goes to stderr. The file format: docs/calibration.md.\n"
      "On a cluster: mpirun -np N toughness calibrate file.json runs the optimiser on rank 0 and spreads the\n"
      "cases of each evaluation (and of concurrent evaluations) over every rank (-j per rank).");
  set_action_when_given(sub, action, [args] { return calibrate_parsed(*args); });
}

}  // namespace toughness::cli
