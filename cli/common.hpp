#pragma once
// What the subcommands of the `toughness` program share: exit codes, the reports of bad input and failed
// runs, checks on input and output paths, number formatting and the --allow-large flag.
#include <CLI/CLI.hpp>
#include <cstddef>
#include <exception>
#include <optional>
#include <string>

#include "campaign/manifest.hpp"
#include "input/diagnostics.hpp"

namespace toughness::cli {

constexpr int kExitFailedCases = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitWriteFailed = 3;  ///< disk full or I/O error; what was stored before is intact
constexpr int kExitInterrupted = 130;

/// Prints "error: <what>" for an exception that ended a run and returns its exit code: kExitWriteFailed
/// for a failed write, kExitBadInput for the rest (a busy store, a refused output path).
int run_error_exit(const std::exception& e);

/// Every diagnostic of `e` on stderr (or as JSON on stdout), then "N errors in FILE; nothing was run".
void print_input_error(const studies::InputError& e, bool as_json, const std::string& file);

/// The manifest's warnings on stderr, one line each.
void print_warnings(const studies::Manifest& m);

/// The manifest `file` with its warnings printed, or nothing when it is invalid, its diagnostics printed
/// (as JSON on stdout with `as_json`).
std::optional<studies::Manifest> read_manifest(const std::string& file, std::size_t max_cases, bool as_json);

/// Why a command reading `input` must not write `output` (a folder, or the input itself); "" when it may.
std::string output_conflict(const std::string& output, const std::string& input);
/// Why the results of `campaign` must not replace `output` unless asked (a file that is not a results
/// file, or another campaign's results); "" when `output` is absent or holds this campaign.
std::string campaign_conflict(const std::string& output, const std::string& campaign);
/// The message for a results file that is absent or a folder, in the words of the input readers; ""
/// when it is a file.
std::string missing_results(const std::string& path);

/// The folder holding the toughness_reports package that `toughness report` runs: TOUGHNESS_REPORTS_PATH
/// where set, else <prefix>/share/toughness/reports beside an installed program, else the source tree.
std::string reports_package_path();

/// `v` with `prec` significant digits (printf %g); "-" when it is not finite.
std::string fmt_g(double v, int prec = 4);

/// The --allow-large flag of the subcommands that expand a manifest.
void add_allow_large_flag(CLI::App* sub, bool& allow_large);
/// The most cases a manifest may expand to: studies::kMaxCases unless --allow-large was given.
std::size_t max_cases(bool allow_large);

// Defined in calibrate_command.cpp; `toughness validate` runs them on calibration files.

/// True when `file` holds a calibration file (a JSON object with "base" and "parameters").
bool is_calibration_file(const std::string& file);
/// `toughness validate` on a calibration file: the file, its base manifest and the matching of every
/// observation to a case, before any case runs.
int validate_calibration(const std::string& file, bool as_json);

}  // namespace toughness::cli
