// `toughness inspect`: shows a results file's provenance and summary table, or one case in detail.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "campaign/result_store.hpp"
#include "commands.hpp"
#include "common.hpp"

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
  std::printf("%5s  %-16s  %-6s  %-24s  %8s  %12s  %12s  %8s\n", "index", "id", "status", "material / specimen", "a/W",
              "G_energy", "G_compliance", "time/s");
  for (const auto& r : rows) {
    auto num = [&](const char* k) { return r.contains(k) && r[k].is_number() ? r[k].get<double>() : std::nan(""); };
    const std::string who = r.value("material", "") + " / " + r.value("specimen", "");
    std::printf("%5lld  %-16s  %-6s  %-24.24s  %8s  %12s  %12s  %8s\n", r.value("index", 0LL),
                r.value("id", "").c_str(), r.value("status", "").c_str(), who.c_str(), fmt_g(num("a_over_w")).c_str(),
                fmt_g(num("G_energy")).c_str(), fmt_g(num("G_compliance")).c_str(), fmt_g(num("wall_time"), 3).c_str());
  }
  std::cout << "\n(G in J/m^2; details of one case: toughness inspect " << results << " <id>)\n";
  return 0;
}

int inspect(const std::string& results, const std::string& id, bool as_json) {
  if (const auto why = missing_results(results); !why.empty()) {
    std::cerr << "error: " << why << "\n";
    return kExitBadInput;
  }
  try {
    return id.empty() ? print_campaign(results, as_json) : print_case(results, id, as_json);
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
  sub->add_option("case_id", args->case_id, "A case id from the summary");
  sub->add_flag("--json", args->as_json, "Machine-readable output");
  sub->footer(
      "Examples:\n  toughness inspect results/quickstart.h5\n  toughness inspect results/quickstart.h5 3f2a9c... "
      "--json");
  set_action_when_given(sub, action, [args] { return inspect(args->results, args->case_id, args->as_json); });
}

}  // namespace toughness::cli
