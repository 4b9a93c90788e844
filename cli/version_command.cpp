// `toughness version`: prints the version, git sha, model version and libraries of this build.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "campaign/farm.hpp"
#include "campaign/manifest.hpp"
#include "campaign/provenance.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "core/exec.hpp"
#include "toughness/build_info.hpp"

namespace toughness::cli {

using nlohmann::json;

namespace {

int version(bool as_json) {
  const json libraries = studies::library_versions();
  const json v{{"toughness", toolkit_version},
               {"git_sha", git_sha()},
               {"model_version", studies::kModelVersion},
               {"build_type", build_type},
               {"libraries", libraries},
               {"threads", core::available_threads()},
               {"mpi", studies::farm::available()},
               {"cuda", std::string(cuda_version) != ""},
               {"python", python_executable},
               {"reports_package", reports_package_path()}};
  if (as_json) {
    std::cout << v.dump(2) << "\n";
    return 0;
  }
  std::cout << "toughness " << toolkit_version << " (" << git_sha() << ", " << build_type << ")\nmodel "
            << studies::kModelVersion << "\n"
            << core::available_threads() << " threads, MPI task farm " << (studies::farm::available() ? "on" : "off")
            << ", CUDA " << (*cuda_version ? cuda_version : "off") << "\nreports: " << python_executable
            << " -m toughness_reports from " << reports_package_path() << "\nbuilt with:\n";
  for (const auto& [name, text] : libraries.items())
    std::cout << "  " << name << ": "
              << (text.get<std::string>().empty() ? "(not in this build)" : text.get<std::string>()) << "\n";
  return 0;
}

struct VersionArgs {
  bool as_json = false;
};

}  // namespace

void add_version_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<VersionArgs>();
  auto* sub = app.add_subcommand("version", "Print version, git sha, model version and libraries");
  sub->add_flag("--json", args->as_json, "Machine-readable output");
  set_action_when_given(sub, action, [args] { return version(args->as_json); });
}

}  // namespace toughness::cli
