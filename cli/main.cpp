// The `toughness` program: run, validate, cases, solve, homogenize, pd, calibrate, report, inspect, version.
// Exit codes: 0 success, 1 some cases failed, 2 bad input or a refused start, 3 a write failed (disk full),
// 130 interrupted. Each subcommand lives in its own <name>_command.cpp (commands.hpp lists them).
#include <hdf5.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <stdexcept>

#include "campaign/provenance.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "core/trace.hpp"

using namespace toughness;

namespace {

/// The environment switches, read before anything else; false (message on stderr) for a bad TOUGHNESS_TRACE.
bool apply_environment() {
  // HDF5 failures are reported as one line each by the code that meets them; its own stack dumps are
  // for debugging only
  if (!std::getenv("TOUGHNESS_DEBUG_HDF5")) H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  // the solvers' trace (core/trace.hpp): TOUGHNESS_TRACE=ramp,newton,region,inner,cholmod,low_rank or all
  if (const char* topics = std::getenv("TOUGHNESS_TRACE")) {
    try {
      core::set_trace(core::parse_trace_topics(topics));
    } catch (const std::invalid_argument& e) {
      std::cerr << "error: TOUGHNESS_TRACE: " << e.what() << "\n";
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  toughness::studies::record_command_line(argc, argv);
  if (!apply_environment()) return cli::kExitBadInput;
  cli::Action action;  // set by the callback of the subcommand given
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
  // in the order of `toughness --help`
  for (const auto add :
       {cli::add_run_command, cli::add_validate_command, cli::add_cases_command, cli::add_solve_command,
        cli::add_homogenize_command, cli::add_pd_command, cli::add_calibrate_command, cli::add_merge_command,
        cli::add_report_command, cli::add_export_command, cli::add_inspect_command, cli::add_version_command})
    add(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help: the help on stdout, exit 0
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return cli::kExitBadInput;
  }
  try {
    return action ? action() : cli::kExitBadInput;
  } catch (const std::exception& e) {  // a last resort: every known failure has its own message
    return cli::run_error_exit(e);
  } catch (...) {
    std::cerr << "error: unknown exception\n";
    return cli::kExitBadInput;
  }
}
