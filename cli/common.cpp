// What the subcommands share: error reports, the results-file check, number formatting, --allow-large.
#include "common.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "campaign/result_store.hpp"
#include "toughness/build_info.hpp"

namespace toughness::cli {

namespace fs = std::filesystem;
using nlohmann::json;

void print_input_error(const studies::InputError& e, bool as_json, const std::string& file) {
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

int run_error_exit(const std::exception& e) {
  const bool write = dynamic_cast<const studies::WriteError*>(&e) != nullptr;
  std::cerr << "error: " << e.what() << (write ? " (results stored before are intact)" : "") << "\n";
  return write ? kExitWriteFailed : kExitBadInput;
}

void print_warnings(const studies::Manifest& m) {
  for (const auto& w : m.warnings) std::cerr << "warning: " << m.file << ": " << w << "\n";
}

std::optional<studies::Manifest> read_manifest(const std::string& file, std::size_t max_cases, bool as_json) {
  try {
    studies::Manifest m = studies::load_manifest(file, max_cases);
    print_warnings(m);
    return m;
  } catch (const studies::InputError& e) {
    print_input_error(e, as_json, file);
    return std::nullopt;
  }
}

std::string missing_results(const std::string& path) {
  std::error_code ec;
  const char* found = !fs::exists(path, ec) ? "no such file" : fs::is_directory(path, ec) ? "a directory" : nullptr;
  return found ? studies::Diagnostic{path, "", "a results file (HDF5)", found}.message() : "";
}

std::string fmt_g(double v, int prec) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", prec, v);
  return buf;
}

void add_allow_large_flag(CLI::App* sub, bool& allow_large) {
  sub->add_flag("--allow-large", allow_large, "Expand a manifest of more than 100000 cases (refused otherwise)");
}

std::size_t max_cases(bool allow_large) { return allow_large ? SIZE_MAX : studies::kMaxCases; }

/// The folder holding the toughness_reports package: TOUGHNESS_REPORTS_PATH where set, else
/// <prefix>/share/toughness/reports beside an installed program (<prefix>/bin/toughness), else the
/// source tree the program was built from.
std::string reports_package_path() {
  if (const char* env = std::getenv("TOUGHNESS_REPORTS_PATH"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "toughness" / "reports";
    if (fs::exists(installed / "toughness_reports" / "__main__.py", ec)) return installed.string();
  }
  return reports_source_dir;
}

}  // namespace toughness::cli
