// `toughness cases`: lists the expanded cases of a manifest with their ids (and, as JSON, SI parameters).
#include <cstddef>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "campaign/manifest.hpp"
#include "commands.hpp"
#include "common.hpp"

namespace toughness::cli {

using nlohmann::json;

namespace {

int cases(const std::string& file, bool as_json, std::size_t max_cases) {
  try {
    const studies::Manifest m = studies::load_manifest(file, max_cases);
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
  } catch (const studies::InputError& e) {
    print_input_error(e, false, file);
    return kExitBadInput;
  }
}

struct CasesArgs {
  std::string file;
  bool as_json = false, allow_large = false;
};

}  // namespace

void add_cases_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<CasesArgs>();
  auto* sub = app.add_subcommand("cases", "List the expanded cases of a manifest with their ids");
  sub->add_option("manifest", args->file, "Campaign manifest (JSON)")->required();
  sub->add_flag("--json", args->as_json, "Machine-readable output (with each case's resolved SI parameters)");
  add_allow_large_flag(sub, args->allow_large);
  sub->footer("Example:\n  toughness cases examples/campaigns/quickstart.json");
  set_action_when_given(sub, action, [args] { return cases(args->file, args->as_json, max_cases(args->allow_large)); });
}

}  // namespace toughness::cli
