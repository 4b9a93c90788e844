#pragma once
// Runs the cases of a manifest on a thread pool, hands finished results to the one result store, prints
// progress, and stops cleanly on Ctrl-C with every finished case saved.
#include <functional>
#include <string>

#include "analysis/case_result.hpp"
#include "campaign/manifest.hpp"
#include "core/exec.hpp"

namespace toughness::studies {

struct RunOptions {
  int jobs = 0;                          ///< concurrent cases; 0: one per available thread
  bool force = false;                    ///< rerun cases already recorded
  bool retry_failed = false;             ///< rerun cases recorded as failed
  int shard_index = 0, shard_count = 1;  ///< run only cases with index % count == index
  bool quiet = false;
  /// reassemble the results file at most this often while running, and at least ten times the last
  /// assembly's duration apart
  double checkpoint_seconds = 30.0;
  /// Take the cases with the largest expected cost first (CaseSpec::expected_cost), so that the last minutes of a
  /// campaign are not one big case on one worker; false: in manifest order (for comparing the two).
  bool longest_first = true;
};

struct RunSummary {
  std::size_t total = 0;    ///< cases in this shard
  std::size_t skipped = 0;  ///< already recorded, not rerun
  std::size_t ran = 0;
  std::size_t failed_now = 0;    ///< failures in this run
  std::size_t failed_total = 0;  ///< cases of the manifest recorded as failed after this run
  std::size_t done_total = 0;
  double elapsed = 0.0;
  bool interrupted = false;
};

using CaseFunction = std::function<CaseResult(const CaseSpec&, const core::Exec&)>;

RunSummary run_campaign(const Manifest& manifest, const std::string& results_path, const RunOptions& options,
                        const CaseFunction& run_one);

/// One case through `run_one`, never throwing: an exception, or a non-finite summary entry, becomes a
/// failed result with the reason as its message.
CaseResult solve_guarded(const CaseSpec& c, const core::Exec& exec, const CaseFunction& run_one);

/// One case through `run_one` with the test hooks, never throwing: any exception becomes a failed result
/// with the reason as its message. Id, index, parameters and wall time are filled in.
CaseResult solve_safely(const CaseSpec& c, const core::Exec& exec, const CaseFunction& run_one);

/// Seconds as "mm:ss" (or "h:mm:ss"); "--:--" when negative or absurd. For progress lines.
std::string clock_text(double seconds);

/// The test hooks of docs/testing.md for the case at `index`: sleeps TOUGHNESS_TEST_CASE_DELAY_MS, and
/// throws "injected failure" when the index is in TOUGHNESS_TEST_FAIL_CASES.
void apply_test_hooks(std::size_t index);

/// Installs the SIGINT/SIGTERM/SIGHUP handler: the first signal is acknowledged on stderr at once (unless
/// `announce` is false: a task farm's solver ranks leave that to rank 0) and asks the runner to stop after
/// the cases in flight, a second one exits at once.
void install_interrupt_handler(bool announce = true);
bool interrupt_requested();

}  // namespace toughness::studies
