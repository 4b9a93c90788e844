// `toughness merge`: combines the results files of shards (or of separate runs) of one manifest into one
// results file, the same as a single run of the manifest writes.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaign/merge.hpp"
#include "commands.hpp"
#include "common.hpp"

namespace toughness::cli {

using nlohmann::json;

namespace {

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string output;
  bool as_json = false;
};

void print_merged(const studies::MergeSummary& s, const std::string& output, bool as_json) {
  const auto& c = s.counts;
  if (as_json) {
    std::cout << json{{"campaign", s.campaign}, {"inputs", s.inputs},       {"cases", s.cases},
                      {"added", s.added},       {"identical", s.identical}, {"done", c.done},
                      {"failed", c.failed},     {"missing", c.missing},     {"output", output}}
                     .dump(2)
              << "\n";
    return;
  }
  std::cout << "merged " << s.inputs << " file" << (s.inputs == 1 ? "" : "s") << " of campaign \"" << s.campaign
            << "\": " << s.added << " cases added, " << s.identical
            << " found twice with the same results (kept once)\n"
            << c.done << " done, " << c.failed << " failed, " << c.missing << " missing of " << s.cases << " cases -> "
            << output << "\n";
  if (c.missing > 0)
    std::cout << "the missing cases run with: toughness run MANIFEST -o " << output << " (it resumes from " << output
              << ".parts)\n";
}

int merge(const MergeArgs& a) {
  try {
    const auto s = studies::merge_results(a.inputs, a.output);
    print_merged(s, a.output, a.as_json);
    return 0;
  } catch (const studies::MergeRefused& e) {
    std::cerr << "error: " << e.what() << "\nnothing was merged\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    return run_error_exit(e);
  }
}

}  // namespace

void add_merge_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<MergeArgs>();
  auto* sub = app.add_subcommand(
      "merge", "Combine results files of one manifest (the shards of `run --shard i/N`, or separate runs) into one");
  sub->footer(
      "Every input must hold results of the same manifest and model version. A case in several inputs is kept\n"
      "once when its results agree (wall time and solver statistics aside) and refused when they differ.\n"
      "The output is what one run of the whole manifest writes; cases no input holds are missing, and\n"
      "`toughness run MANIFEST -o OUTPUT` runs just those.\n"
      "Example: toughness merge part-0.h5 part-1.h5 part-2.h5 -o all.h5");
  sub->add_option("inputs", args->inputs, "Results files (HDF5) to combine")->required()->check(CLI::ExistingFile);
  sub->add_option("-o,--output", args->output, "Merged results file")->required();
  sub->add_flag("--json", args->as_json, "Machine-readable summary on stdout");
  set_action_when_given(sub, action, [args] { return merge(*args); });
}

}  // namespace toughness::cli
