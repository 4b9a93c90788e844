// `toughness version`: prints the version, git sha, model version and libraries of this build.
#include <Eigen/Core>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "campaign/farm.hpp"
#include "campaign/manifest.hpp"
#include "commands.hpp"
#include "core/exec.hpp"
#include "toughness/build_info.hpp"

namespace toughness::cli {

using nlohmann::json;

namespace {

int version(bool as_json) {
  const json v{{"toughness", toolkit_version},
               {"git_sha", git_sha()},
               {"model_version", studies::kModelVersion},
               {"build_type", build_type},
               {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                             std::to_string(EIGEN_MINOR_VERSION)},
               {"hdf5", hdf5_version},
               {"threads", core::available_threads()},
               {"mpi", studies::farm::available()},
               {"python", python_executable}};
  if (as_json)
    std::cout << v.dump(2) << "\n";
  else
    std::cout << "toughness " << toolkit_version << " (" << git_sha() << ", " << build_type << ")\nmodel "
              << studies::kModelVersion << "\nEigen " << v["eigen"].get<std::string>() << ", HDF5 " << hdf5_version
              << ", " << core::available_threads() << " threads, MPI task farm "
              << (studies::farm::available() ? "on" : "off") << "\nreports: " << python_executable << "\n";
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
