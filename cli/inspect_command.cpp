// `toughness inspect`: shows a results file's provenance and summary table, or one case in detail; a
// `toughness pd` results file's summary and histories.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "campaign/result_store.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "pd/pd_run.hpp"

namespace toughness::cli {

using nlohmann::json;

namespace {

std::string value_text(const json& v) {
  if (v.is_number_float()) return fmt_g(v.get<double>(), 6);
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

/// One case of `results` in detail: status, parameters, summary with units, solver statistics, datasets.
int print_case(const std::string& results, const std::string& id, bool as_json) {
  const json c = studies::read_case(results, id);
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

/// The swept columns of a results file (its "swept_columns" attribute, a JSON list).
std::vector<std::string> swept_columns(const json& prov) {
  const json& raw = prov.contains("swept_columns") ? prov["swept_columns"] : json();
  const json list = raw.is_string() ? json::parse(raw.get<std::string>()) : raw;
  std::vector<std::string> out;
  if (list.is_array())
    for (const auto& c : list) out.push_back(c.get<std::string>());
  return out;
}

/// A column's short header: its last dotted component ("specimen.a_over_w" -> "a_over_w").
std::string short_name(const std::string& column) {
  const auto dot = column.rfind('.');
  return dot == std::string::npos ? column : column.substr(dot + 1);
}

double number(const json& row, const std::string& k) {
  return row.contains(k) && row[k].is_number() ? row[k].get<double>() : std::nan("");
}

/// The summary table: who, the swept values, G_init, K_init (MPa m^0.5), G_energy and the time; then
/// the failed cases with their reasons.
void print_rows(const json& rows, const std::vector<std::string>& swept) {
  std::printf("%5s  %-16s  %-6s  %-24s", "index", "id", "status", "material / specimen");
  for (const auto& c : swept) std::printf("  %12.12s", short_name(c).c_str());
  std::printf("  %10s  %10s  %10s  %8s\n", "G_init", "K_init", "G_energy", "time/s");
  for (const auto& r : rows) {
    const std::string who = r.value("material", "") + " / " + r.value("specimen", "");
    std::printf("%5lld  %-16s  %-6s  %-24.24s", r.value("index", 0LL), r.value("id", "").c_str(),
                r.value("status", "").c_str(), who.c_str());
    for (const auto& c : swept) std::printf("  %12s", fmt_g(number(r, c)).c_str());
    std::printf("  %10s  %10s  %10s  %8s\n", fmt_g(number(r, "G_init")).c_str(),
                fmt_g(number(r, "K_init") * 1e-6).c_str(), fmt_g(number(r, "G_energy")).c_str(),
                fmt_g(number(r, "wall_time"), 3).c_str());
  }
  bool header = false;
  for (const auto& r : rows) {
    if (r.value("status", "") == "done") continue;
    if (!header) std::cout << "\nnot done:\n";
    header = true;
    std::cout << "  " << r.value("index", 0LL) << " " << r.value("id", "") << " " << r.value("status", "") << ": "
              << r.value("message", "") << "\n";
  }
}

/// The provenance of `results` and its summary table, one row per case.
int print_campaign(const std::string& results, bool as_json) {
  const json prov = studies::read_provenance(results);
  const json rows = studies::read_summary(results);
  if (as_json) {
    std::cout << json{{"provenance", prov}, {"summary", rows}}.dump(2) << "\n";
    return 0;
  }
  std::cout << results << ": campaign \"" << prov["campaign"].get<std::string>() << "\", "
            << prov["n_done"].get<long long>() << " done, " << prov["n_failed"].get<long long>() << " failed of "
            << prov["n_cases"].get<long long>() << " cases\n"
            << "toughness " << prov["toolkit_version"].get<std::string>() << " (" << prov["git_sha"].get<std::string>()
            << "), model " << prov["model_version"].get<std::string>() << ", written "
            << prov["created"].get<std::string>() << "\n\n";
  print_rows(rows, swept_columns(prov));
  std::cout << "\n(G in J/m^2, K in MPa m^0.5, swept values in SI; one case: toughness inspect " << results
            << " <index or id>)\n";
  return 0;
}

/// A `toughness pd` results file: provenance, the summary and the histories it holds.
int print_pd(const std::string& results, bool as_json) {
  const json pd = studies::read_pd_results(results);
  if (as_json) {
    std::cout << pd.dump(2) << "\n";
    return 0;
  }
  const json& p = pd["provenance"];
  std::cout << results << ": toughness pd results\ntoughness " << p.value("toolkit_version", "") << " ("
            << p.value("git_sha", "") << "), written " << p.value("created", "") << "\nsummary:\n";
  for (const auto& [k, v] : pd["summary"].items()) std::cout << "  " << k << " = " << value_text(v) << "\n";
  if (pd.contains("history"))
    for (const auto& [group, columns] : pd["history"].items()) {
      std::cout << "history" << (group.empty() ? "" : "/" + group) << ":";
      for (const auto& [name, n] : columns.items()) std::cout << " " << name << " (" << n.get<long long>() << ")";
      std::cout << "\n";
    }
  return 0;
}

/// The case id that `which` names: a 16-digit id as it is, or a row index of the summary.
std::string case_id_of(const std::string& results, const std::string& which) {
  const bool hex = which.size() == 16 && which.find_first_not_of("0123456789abcdef") == std::string::npos;
  if (hex) return which;
  if (which.empty() || which.size() > 12 || which.find_first_not_of("0123456789") != std::string::npos)
    throw std::out_of_range(results + ": '" + which + "' is neither a case id (16 hex digits) nor a row index");
  const long long index = std::stoll(which);
  for (const auto& r : studies::read_summary(results))
    if (r.value("index", -1LL) == index) return r.value("id", "");
  throw std::out_of_range(results + ": no case with index " + which);
}

int inspect(const std::string& results, const std::string& which, bool as_json) {
  if (const auto why = missing_results(results); !why.empty()) {
    std::cerr << "error: " << why << "\n";
    return kExitBadInput;
  }
  try {
    if (studies::is_pd_results(results)) return print_pd(results, as_json);
    return which.empty() ? print_campaign(results, as_json) : print_case(results, case_id_of(results, which), as_json);
  } catch (const std::out_of_range& e) {  // no such case
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << results << ": cannot read it as a toughness results file (" << e.what() << ")\n";
    return kExitBadInput;
  }
}

struct InspectArgs {
  std::string results, case_id;
  bool as_json = false;
};

}  // namespace

void add_inspect_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<InspectArgs>();
  auto* sub = app.add_subcommand("inspect", "Show provenance and the summary table, or one case in detail");
  sub->add_option("results", args->results, "Results file (HDF5)")->required();
  sub->add_option("case", args->case_id, "A case: its id (16 hex digits) or its row index in the summary");
  sub->add_flag("--json", args->as_json, "Machine-readable output");
  sub->footer(
      "Examples:\n  toughness inspect results/quickstart.h5          # provenance, every case, the failures\n"
      "  toughness inspect results/quickstart.h5 3        # one case by its row index\n"
      "  toughness inspect results/quickstart.h5 3f2a9c0d41e2b7a8 --json\n"
      "  toughness inspect plate-tension.h5               # a toughness pd results file");
  set_action_when_given(sub, action, [args] { return inspect(args->results, args->case_id, args->as_json); });
}

}  // namespace toughness::cli
