// `toughness report`: figures (PNG, PDF) and an index.html from a results file, drawn by toughness_reports.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common.hpp"
#include "toughness/build_info.hpp"

namespace toughness::cli {

namespace fs = std::filesystem;

namespace {

/// Runs `python -m toughness_reports RESULTS -o OUTDIR` in a child process and returns its exit code.
/// TOUGHNESS_PYTHON overrides the interpreter the program was built with.
int report(const std::string& results, std::string outdir, const std::string& figure_style) {
  if (const auto why = missing_results(results); !why.empty()) {
    std::cerr << "error: " << why << "\n";
    return kExitBadInput;
  }
  if (outdir.empty()) outdir = fs::path(results).stem().string() + "-report";
  const char* py_env = std::getenv("TOUGHNESS_PYTHON");
  const std::string python = py_env && *py_env ? py_env : python_executable;
  std::string pythonpath = reports_package_path();
  if (const char* old = std::getenv("PYTHONPATH"); old && *old) pythonpath += std::string(":") + old;
  const pid_t pid = fork();
  if (pid < 0) {
    std::perror("fork");
    return kExitBadInput;
  }
  if (pid == 0) {
    setenv("PYTHONPATH", pythonpath.c_str(), 1);
    std::vector<std::string> args{python, "-m", "toughness_reports", results, "-o", outdir, "--style", figure_style};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(python.c_str(), argv.data());
    std::perror(("error: toughness report cannot run " + python).c_str());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : kExitBadInput;
}

struct ReportArgs {
  std::string results, output, style = "slide";
};

}  // namespace

void add_report_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<ReportArgs>();
  auto* sub = app.add_subcommand("report", "Write figures (PNG, PDF) and an index.html from a results file");
  sub->add_option("results", args->results, "Results file (HDF5)")->required();
  sub->add_option("-o,--output", args->output, "Report directory (default: <results name>-report)");
  sub->add_option("--style", args->style,
                  "Figure sizes and fonts: slide (a 16:9 slide at 100 %, 10-12 pt) or paper (a 7 in page of 3.4 in "
                  "columns, 7-8 pt)")
      ->check(CLI::IsMember({"slide", "paper"}))
      ->capture_default_str();
  sub->footer(
      "Example:\n  toughness report results/quickstart.h5 -o results/quickstart-report\n"
      "Then open results/quickstart-report/index.html in a browser.\n"
      "  toughness report results/quickstart.h5 -o figures-for-the-paper --style paper");
  set_action_when_given(sub, action, [args] { return report(args->results, args->output, args->style); });
}

}  // namespace toughness::cli
