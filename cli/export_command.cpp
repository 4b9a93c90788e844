// `toughness export`: XDMF documents that ParaView opens, over the fields of a results file.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common.hpp"
#include "output/field_export.hpp"
#include "pd/pd_run.hpp"

namespace toughness::cli {

namespace fs = std::filesystem;

namespace {

struct ExportArgs {
  std::string results, output;
  std::vector<std::string> cases;
};

int export_fields(const ExportArgs& a) {
  if (const auto why = missing_results(a.results); !why.empty()) {
    std::cerr << "error: " << why << "\n";
    return kExitBadInput;
  }
  try {
    std::vector<std::string> docs;
    if (studies::is_pd_results(a.results)) {
      if (!a.cases.empty())
        throw std::runtime_error("a toughness pd results file holds one run: --case does not apply");
      const std::string doc =
          a.output.empty() ? studies::xdmf_path_for(a.results)
                           : (fs::path(a.output) / fs::path(studies::xdmf_path_for(a.results)).filename()).string();
      if (!a.output.empty()) fs::create_directories(a.output);
      studies::write_pd_xdmf(a.results, doc);
      docs.push_back(doc);
    } else {
      const std::string dir = a.output.empty() ? fs::path(a.results).stem().string() + "-fields" : a.output;
      docs = studies::export_campaign_fields(a.results, dir, a.cases);
    }
    for (const auto& d : docs) std::cout << d << "\n";
    std::cerr << "export: " << docs.size() << " XDMF document(s); open them in ParaView (File > Open, "
              << "reader \"XDMF Reader\")\n";
    return 0;
  } catch (const std::exception& e) {
    return run_error_exit(e);
  }
}

}  // namespace

void add_export_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<ExportArgs>();
  auto* sub = app.add_subcommand("export", "Write XDMF documents over a results file's fields, for ParaView");
  sub->add_option("results", args->results, "Results file (HDF5) of toughness run, solve or pd")->required();
  sub->add_option("-o,--output", args->output,
                  "Folder for the documents (default: beside a pd results file; <results name>-fields for a "
                  "campaign)");
  sub->add_option("--case", args->cases, "Export only this case (an id or a row index); repeat for more");
  sub->footer(
      "A campaign's case becomes case-<index>-<id>.h5 with one document per grid: -bricks.xdmf (each brick a\n"
      "quadrilateral with its displacement and rotation), -interfaces.xdmf (each mortar interface a line with\n"
      "its damage and energies), -points.xdmf (a peridynamic case's grid). A toughness pd results file gets\n"
      "one document over its own datasets, a time series of its snapshots (output.snapshots_every) and the\n"
      "final state; toughness pd writes it itself. Layout: docs/results.md.\n"
      "Examples:\n  toughness export results/quickstart.h5 --case 0 -o quickstart-fields\n"
      "  toughness export plate-tension.h5");
  set_action_when_given(sub, action, [args] { return export_fields(*args); });
}

}  // namespace toughness::cli
