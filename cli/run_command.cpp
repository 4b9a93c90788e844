// `toughness run`: runs every case of a campaign manifest into one results file, resuming an earlier run.
#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/fracture.hpp"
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

namespace {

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

int exit_code(const studies::RunSummary& s) {
  if (s.interrupted) return kExitInterrupted;
  return s.failed_total > 0 ? kExitFailedCases : 0;
}

/// The final summary of `run --json`: counts, every failed case with its message, wall time, output.
void print_json_summary(const studies::Manifest& m, const std::string& output, const studies::RunOptions& opt,
                        const studies::RunSummary& s, const json& farm) {
  json failures = json::array();
  for (const auto& row : studies::read_summary(output))
    if (row.value("status", "") != "done")
      failures.push_back(
          {{"index", row.value("index", json())}, {"id", row.value("id", "")}, {"message", row.value("message", "")}});
  const std::size_t recorded = s.done_total + s.failed_total;
  std::cout << json{{"campaign", m.name},
                    {"manifest", m.file},
                    {"output", output},
                    {"cases", m.cases.size()},
                    {"shard", std::to_string(opt.shard_index) + "/" + std::to_string(opt.shard_count)},
                    {"shard_cases", s.total},
                    {"done", s.done_total},
                    {"failed", s.failed_total},
                    {"missing", m.cases.size() - std::min(recorded, m.cases.size())},
                    {"ran_now", s.ran},
                    {"failed_now", s.failed_now},
                    {"skipped", s.skipped},
                    {"interrupted", s.interrupted},
                    {"wall_time", s.elapsed},
                    {"exit_code", exit_code(s)},
                    {"failures", failures},
                    {"farm", farm}}
                   .dump(2)
            << "\n";
}

/// A case of `run`: the study's case with the manifest's output options (the same on every rank).
studies::CaseFunction case_function(bool fields, double window) {
  return [fields, window](const studies::CaseSpec& c, const core::Exec& exec) {
    auto r = studies::run_case(c.parameters, exec, fields);
    if (window > 0.0) studies::window_fields(r, window);
    return r;
  };
}

json farm_json(const studies::farm::FarmStats& f) {
  return {{"ranks", f.ranks},
          {"slots", f.slots},
          {"remote_slots", f.remote_slots},
          {"remote_cases", f.remote_cases},
          {"overhead_per_case", f.remote_cases ? f.overhead_seconds / static_cast<double>(f.remote_cases) : 0.0},
          {"bytes_per_case", f.remote_cases ? f.result_bytes / static_cast<double>(f.remote_cases) : 0.0}};
}

/// Runs the manifest; with `farm`, rank 0's side of the task farm: the other ranks solve cases too.
int run(const std::string& file, std::string output, studies::RunOptions opt, std::size_t max_cases, bool as_json,
        studies::farm::CaseFarm* farm = nullptr) {
  const auto read = read_manifest(file, max_cases, as_json);
  if (!read) return kExitBadInput;
  const studies::Manifest& m = *read;
  if (output.empty()) output = fs::path(file).stem().string() + ".h5";
  if (const auto why = output_conflict(output, file); !why.empty()) {
    std::cerr << "error: " << why << "\n";
    return kExitBadInput;
  }
  if (const auto why = campaign_conflict(output, m.name); !why.empty() && !opt.force) {
    std::cerr << "error: " << why << "; --force replaces it (and reruns every case)\n";
    return kExitBadInput;
  }
  studies::install_interrupt_handler();
  studies::CaseFunction solve = case_function(m.output.store_fields, m.output.field_window);
  if (farm) {
    farm->start({{"store_fields", m.output.store_fields}, {"field_window", m.output.field_window}});
    opt.jobs = farm->slots();
    solve = farm->solver(std::move(solve));
  }
  studies::RunSummary s;
  try {
    s = studies::run_campaign(m, output, opt, solve);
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
    if (farm) {
      const auto f = farm->stats();
      std::fprintf(stderr,
                   "task farm: %d ranks, %d slots (%d on other ranks); %zu cases solved there, %.2f ms each "
                   "outside the solve\n",
                   f.ranks, f.slots, f.remote_slots, f.remote_cases,
                   f.remote_cases ? 1e3 * f.overhead_seconds / static_cast<double>(f.remote_cases) : 0.0);
    }
  }
  if (as_json) print_json_summary(m, output, opt, s, farm ? farm_json(farm->stats()) : json());
  return exit_code(s);
}

struct RunArgs {
  std::string file, output, shard;
  studies::RunOptions options;
  bool allow_large = false, manifest_order = false, as_json = false;
};

/// `run` once the command line is parsed: --shard is checked here, before the manifest is read.
int run_parsed(RunArgs& a) {
  if (!a.shard.empty() && !parse_shard(a.shard, a.options.shard_index, a.options.shard_count)) {
    std::cerr << "error: --shard: expected i/N with 0 <= i < N, found \"" << a.shard << "\"\n";
    return kExitBadInput;
  }
  a.options.longest_first = !a.manifest_order;
  // under an MPI launcher a task farm: rank 0 reads, schedules and stores; every other rank solves cases
  const auto make = [](const json& context) {
    return case_function(context.at("store_fields").get<bool>(), context.at("field_window").get<double>());
  };
  return studies::farm::run_as_farm(a.options.jobs, make, [&a](studies::farm::CaseFarm* farm) {
    try {
      return run(a.file, a.output, a.options, max_cases(a.allow_large), a.as_json, farm);
    } catch (const std::exception& e) {
      return run_error_exit(e);
    }
  });
}

}  // namespace

void add_run_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<RunArgs>();
  auto* sub = app.add_subcommand("run", "Run every case of a campaign manifest (resumes: finished cases are skipped)");
  sub->add_option("manifest", args->file, "Campaign manifest (JSON)")->required();
  sub->add_option("-o,--output", args->output, "Results file (default: <manifest name>.h5 in the current directory)");
  sub->add_option("-j,--jobs", args->options.jobs, "Cases run at once (default: one per core)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--force", args->options.force, "Rerun cases already in the results file");
  sub->add_flag("--retry-failed", args->options.retry_failed, "Rerun cases recorded as failed");
  sub->add_option("--shard", args->shard, "Run only shard i of N (i/N, 0-based): cases with index % N == i");
  sub->add_flag("-q,--quiet", args->options.quiet, "No progress output");
  sub->add_flag("--json", args->as_json,
                "A final JSON summary on stdout (counts, failed cases with their messages, wall time, output)");
  sub->add_flag("--manifest-order", args->manifest_order,
                "Run cases in manifest order instead of the largest expected cost first (for comparing the two)");
  add_allow_large_flag(sub, args->allow_large);
  sub->footer(
      "Example:\n  toughness run examples/campaigns/quickstart.json -o results/quickstart.h5 -j 2\n"
      "Cases run largest first (bricks or grid points, and load ramps before linear solves), so the last\n"
      "minutes are not one big case on one core; the results file keeps manifest order either way.\n"
      "Progress (cases done / total, failures, elapsed, ETA) goes to stderr. Ctrl-C (also SIGTERM, SIGHUP)\n"
      "is acknowledged at once and stops after the cases in flight; a second one stops at once. Every\n"
      "finished case is kept and the next run resumes from there.\n"
      "On a cluster: mpirun -np N toughness run manifest.json -o results.h5 runs one task farm: rank 0 reads\n"
      "the manifest, schedules the cases (largest first) and alone writes the results file; every rank solves\n"
      "cases (-j per rank, default one per core it may use; Open MPI binds a rank to one core unless given\n"
      "more, e.g. mpirun --map-by slot:PE=4 ... -j 4). Ctrl-C stops after the cases in flight on every\n"
      "rank (the exit status is then mpirun's own). A rank that dies ends the job; rerun to resume.");
  set_action_when_given(sub, action, [args] { return run_parsed(*args); });
}

}  // namespace toughness::cli
