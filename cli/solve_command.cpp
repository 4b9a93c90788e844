// `toughness solve`: runs one case of a manifest (its only one, or the one --case names), prints its summary.
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/fracture.hpp"
#include "campaign/manifest.hpp"
#include "campaign/result_store.hpp"
#include "campaign/runner.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "core/exec.hpp"

namespace toughness::cli {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// The solved case on stdout: summary, units and solver statistics (as JSON, or one line per value).
void print_result(const std::string& file, const studies::CaseSpec& chosen, const std::string& output,
                  const studies::CaseResult& result, bool as_json) {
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
    return;
  }
  std::printf("case %s: %s -> %s\n", chosen.id.c_str(), chosen.label().c_str(), output.c_str());
  for (const auto& [k, v] : result.summary.items())
    std::printf("  %-24s %14s %s\n", k.c_str(), fmt_g(v.is_number() ? v.get<double>() : NAN, 6).c_str(),
                result.units.value(k, "").c_str());
  std::printf("  solver: %s\n", result.solver_stats.dump().c_str());
}

int solve(const std::string& file, const std::string& which, std::string output, int threads, bool as_json,
          std::size_t max_cases) {
  auto read = read_manifest(file, max_cases, as_json);
  if (!read) return kExitBadInput;
  studies::Manifest& m = *read;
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
  const studies::CaseSpec chosen = m.cases[pick];
  m.cases = {chosen};
  m.cases[0].index = 0;
  if (output.empty()) output = fs::path(file).stem().string() + ".h5";
  for (const auto& why : {output_conflict(output, file), campaign_conflict(output, m.name)})
    if (!why.empty()) {
      std::cerr << "error: " << why << "; choose another -o\n";
      return kExitBadInput;
    }
  studies::RunOptions ro;
  ro.jobs = 1;
  ro.force = true;
  ro.quiet = as_json;
  studies::CaseResult result;
  const bool fields = m.output.store_fields;
  studies::install_interrupt_handler();
  studies::RunSummary s;
  try {
    s = studies::run_campaign(m, output, ro, [&](const studies::CaseSpec& c, const core::Exec&) {
      const core::Exec exec{core::Backend::host, threads > 0 ? threads : core::available_threads()};
      result = studies::run_case(c.parameters, exec, fields);
      if (m.output.field_window > 0.0) studies::window_fields(result, m.output.field_window);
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
  print_result(file, chosen, output, result, as_json);
  return 0;
}

struct SolveArgs {
  std::string file, which, output;
  int threads = 0;
  bool as_json = false, allow_large = false;
};

}  // namespace

void add_solve_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<SolveArgs>();
  auto* sub = app.add_subcommand("solve",
                                 "Run one case (a manifest that expands to one case, or --case) and print its summary");
  sub->add_option("case_file", args->file, "Manifest (JSON) describing the case")->required();
  sub->add_option("--case", args->which, "Index or id of the case when the manifest expands to several");
  sub->add_option("-o,--output", args->output, "Results file (default: <file name>.h5)");
  sub->add_option("-t,--threads", args->threads, "Threads inside the solver (default: all)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--json", args->as_json, "Machine-readable summary on stdout");
  add_allow_large_flag(sub, args->allow_large);
  sub->footer(
      "Example:\n  toughness solve examples/cases/sent-cohesive.json\n"
      "Solver \"linear\" computes G by crack extension and compliance; \"newton\", \"fire\" and\n"
      "\"monte_carlo\" ramp the grip opening and record P, U, dissipation and every interface failure.\n"
      "With \"device\": \"cuda\" in the solver (a build with CUDA), FIRE and Monte Carlo run on the GPU\n"
      "(docs/manifest.md).");
  set_action_when_given(sub, action, [args] {
    return solve(args->file, args->which, args->output, args->threads, args->as_json, max_cases(args->allow_large));
  });
}

}  // namespace toughness::cli
