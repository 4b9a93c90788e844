#pragma once
// The subcommands of the `toughness` program, one file each (<name>_command.cpp). Each add_*_command
// declares its subcommand on the app (arguments, options, help text) and a callback that, when the
// subcommand is the one given, sets the action main runs once the command line is parsed.
#include <CLI/CLI.hpp>
#include <functional>
#include <utility>

namespace toughness::cli {

/// The work of the subcommand given on the command line; returns the exit code. It runs after parsing,
/// so help, parse errors and missing arguments are reported before any work starts, and main's last-resort
/// handler sees what it throws.
using Action = std::function<int()>;

/// When `sub` is the subcommand given, `work` becomes the action (set by `sub`'s callback, which CLI11
/// runs at the end of a successful parse).
inline void set_action_when_given(CLI::App* sub, Action& action, Action work) {
  sub->callback([&action, work = std::move(work)] { action = work; });
}

// One per subcommand, in the order main adds them (the order of `toughness --help`).
void add_run_command(CLI::App& app, Action& action);
void add_validate_command(CLI::App& app, Action& action);
void add_cases_command(CLI::App& app, Action& action);
void add_solve_command(CLI::App& app, Action& action);
void add_homogenize_command(CLI::App& app, Action& action);
void add_pd_command(CLI::App& app, Action& action);
void add_calibrate_command(CLI::App& app, Action& action);
void add_merge_command(CLI::App& app, Action& action);
void add_report_command(CLI::App& app, Action& action);
void add_export_command(CLI::App& app, Action& action);
void add_inspect_command(CLI::App& app, Action& action);
void add_version_command(CLI::App& app, Action& action);

}  // namespace toughness::cli
