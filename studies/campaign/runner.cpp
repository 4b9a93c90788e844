#include "campaign/runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "campaign/case_memory.hpp"
#include "campaign/result_store.hpp"

namespace toughness::studies {

namespace {

std::atomic<int> g_interrupts{0};
std::atomic<bool> g_announce{true};

// The first signal is acknowledged at once (write(2) is async-signal-safe; the progress line follows
// only when the cases in flight end); a second one ends the process by the signal's default action.
extern "C" void on_signal(int sig) {
  if (g_interrupts.fetch_add(1) >= 1) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  static const char msg[] =
      "\ninterrupted: stopping after the cases in flight (their results are kept; run again to resume). "
      "Interrupt again to stop at once.\n";
  if (g_announce.load()) {
    [[maybe_unused]] const auto n = ::write(STDERR_FILENO, msg, sizeof msg - 1);
  }
}

}  // namespace

std::string clock_text(double s) {
  if (!(s >= 0.0) || s > 1e7) return "--:--";
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%02ld:%02ld", t / 60, t % 60);
  return buf;
}

namespace {

/// Test hooks (documented in docs/testing.md): make chosen cases throw, or slow every case down.
std::set<std::size_t> injected_failures() {
  std::set<std::size_t> out;
  if (const char* e = std::getenv("TOUGHNESS_TEST_FAIL_CASES")) {
    std::stringstream ss(e);
    std::string item;
    while (std::getline(ss, item, ','))
      if (!item.empty()) out.insert(static_cast<std::size_t>(std::stoul(item)));
  }
  return out;
}
int injected_delay_ms() {
  const char* e = std::getenv("TOUGHNESS_TEST_CASE_DELAY_MS");
  return e ? std::atoi(e) : 0;
}

/// "name = value" of the first summary entry that is not a finite number (JSON stores inf and NaN as
/// null), or "" when all are finite.
std::string non_finite_entry(const nlohmann::json& summary) {
  for (const auto& [k, v] : summary.items())
    if (v.is_null() || (v.is_number() && !std::isfinite(v.get<double>())))
      return k + " = " + (v.is_null() ? std::string("null") : std::to_string(v.get<double>()));
  return "";
}

CaseResult failed_result(std::string why) {
  CaseResult r;
  r.status = "failed";
  r.message = std::move(why);
  return r;
}

}  // namespace

void apply_test_hooks(std::size_t index) {
  static const std::set<std::size_t> fail_set = injected_failures();
  static const int delay = injected_delay_ms();
  if (delay > 0) std::this_thread::sleep_for(std::chrono::milliseconds(delay));
  if (fail_set.count(index)) throw std::runtime_error("injected failure (TOUGHNESS_TEST_FAIL_CASES)");
}

CaseResult solve_guarded(const CaseSpec& c, const core::Exec& exec, const CaseFunction& run_one) {
  try {
    CaseResult r = run_one(c, exec);
    if (r.status == "done")
      if (const std::string bad = non_finite_entry(r.summary); !bad.empty())
        r = failed_result("non-finite result " + bad + ": the inputs are outside the range the solver resolves");
    return r;
  } catch (const std::bad_alloc&) {
    return failed_result("out of memory");
  } catch (const std::exception& e) {
    return failed_result(e.what());
  } catch (...) {
    return failed_result("unknown exception");
  }
}

CaseResult solve_safely(const CaseSpec& c, const core::Exec& exec, const CaseFunction& run_one) {
  const auto c0 = std::chrono::steady_clock::now();
  const CaseMemory memory;
  CaseResult r = solve_guarded(c, exec, [&](const CaseSpec& cs, const core::Exec& ex) {
    apply_test_hooks(cs.index);
    return run_one(cs, ex);
  });
  r.id = c.id;
  r.index = c.index;
  r.parameters = c.parameters;
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
  if (!(r.peak_memory > 0.0)) r.peak_memory = memory.peak_bytes();  // a case solved on another rank brings its own
  return r;
}

void install_interrupt_handler(bool announce) {
  g_announce = announce;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGHUP, on_signal);  // a closed terminal or ssh session: stop as cleanly as on Ctrl-C
}
bool interrupt_requested() { return g_interrupts.load() > 0; }

namespace {

/// The cases of this run: those of the shard that are not recorded (or are to be rerun), each with its
/// expected cost, largest first unless asked for manifest order.
struct Work {
  std::vector<const CaseSpec*> cases;
  std::vector<double> cost;
  double total_cost = 0.0;
};

Work select_cases(const Manifest& m, const std::map<std::string, std::string>& recorded, const RunOptions& opt,
                  RunSummary& sum) {
  Work w;
  for (const auto& c : m.cases) {
    if (static_cast<int>(c.index % static_cast<std::size_t>(opt.shard_count)) != opt.shard_index) continue;
    ++sum.total;
    const auto it = recorded.find(c.id);
    const bool have = it != recorded.end();
    if (!have || opt.force || (opt.retry_failed && it->second == "failed"))
      w.cases.push_back(&c);
    else
      ++sum.skipped;
  }
  for (const CaseSpec* c : w.cases) w.cost.push_back(std::max(c->expected_cost, 1.0));
  if (opt.longest_first) {
    std::vector<std::size_t> order(w.cases.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return w.cost[a] > w.cost[b]; });
    Work sorted;
    for (std::size_t k : order) {
      sorted.cases.push_back(w.cases[k]);
      sorted.cost.push_back(w.cost[k]);
    }
    w.cases.swap(sorted.cases);
    w.cost.swap(sorted.cost);
  }
  for (double c : w.cost) w.total_cost += c;
  return w;
}

/// Progress of a run on stderr (cases done, failures, elapsed, ETA by expected cost) and the periodic
/// reassembly of the results file; called under one lock by every worker.
class Progress {
 public:
  Progress(const Manifest& m, ResultStore& store, const RunOptions& opt, const Work& w,
           std::chrono::steady_clock::time_point t0)
      : m_(m), store_(store), opt_(opt), work_(w), tty_(::isatty(STDERR_FILENO) == 1), t0_(t0) {}

  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  bool tty() const { return tty_; }
  std::size_t finished() const { return finished_; }
  std::size_t failed() const { return failed_; }

  void record(const CaseSpec& c, const CaseResult& r, double case_cost) {
    std::lock_guard lock(mutex_);
    ++finished_;
    cost_done_ += case_cost;
    if (r.status != "done") {
      ++failed_;
      if (!opt_.quiet)
        std::fprintf(stderr, "%scase %zu (%s) failed: %s\n", tty_ ? "\r\033[K" : "", c.index, c.id.c_str(),
                     r.message.c_str());
    }
    const double now = elapsed();
    const std::size_t n = work_.cases.size();
    if (!opt_.quiet && (now - last_print_ >= 0.5 || finished_ == n)) {
      last_print_ = now;
      // by expected cost: with the largest cases first, the count of cases would overstate what is left
      const double eta = now / cost_done_ * std::max(work_.total_cost - cost_done_, 0.0);
      std::fprintf(stderr, "%s[%*zu/%zu] %3.0f%%  failed %zu  elapsed %s  ETA %s  %s%s", tty_ ? "\r\033[K" : "",
                   static_cast<int>(std::to_string(n).size()), finished_, n,
                   100.0 * static_cast<double>(finished_) / static_cast<double>(n), failed_, clock_text(now).c_str(),
                   clock_text(eta).c_str(), c.label().c_str(), tty_ ? "" : "\n");
      std::fflush(stderr);
    }
    // the assembly reads every part stored so far and holds up the recording meanwhile: waiting at least
    // ten times its last duration keeps a campaign of many thousand cases from stalling on it
    if (now - last_checkpoint_ >= std::max(opt_.checkpoint_seconds, 10.0 * last_assembly_) && finished_ < n) {
      store_.assemble(m_);
      last_checkpoint_ = elapsed();
      last_assembly_ = last_checkpoint_ - now;
    }
  }

 private:
  const Manifest& m_;
  ResultStore& store_;
  const RunOptions& opt_;
  const Work& work_;
  const bool tty_;
  const std::chrono::steady_clock::time_point t0_;  ///< the start of the run
  std::mutex mutex_;
  std::size_t finished_ = 0, failed_ = 0;
  double cost_done_ = 0.0, last_print_ = -1.0, last_checkpoint_ = 0.0;
  double last_assembly_ = 0.0;  ///< seconds the last checkpoint's assembly took
};

/// Runs the work on `jobs` workers (this thread one of them). No exception leaves a worker: a case's own
/// failure is a failed case (solve_safely), and a failure to store it stops the run and is raised once
/// every worker has returned.
void run_workers(const Work& w, int jobs, const core::Exec& exec, ResultStore& store, Progress& progress,
                 const CaseFunction& run_one) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex error_mutex;
  std::string store_error;  // the first failure to write the store; it ends the run
  auto fail_store = [&](const std::string& why) {
    std::lock_guard lock(error_mutex);
    if (store_error.empty()) store_error = why;
    stop = true;
  };
  auto worker = [&] {
    while (!interrupt_requested() && !stop.load()) {
      const std::size_t k = next.fetch_add(1);
      if (k >= w.cases.size()) break;
      const CaseSpec& c = *w.cases[k];
      const CaseResult r = solve_safely(c, exec, run_one);
      try {
        store.write(r);
        progress.record(c, r, w.cost[k]);
      } catch (const std::exception& e) {
        fail_store(e.what());
      } catch (...) {
        fail_store("unknown exception while storing case " + c.id);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
  if (!w.cases.empty()) worker();
  for (auto& t : pool) t.join();
  if (!store_error.empty()) throw WriteError(store_error);
}

}  // namespace

RunSummary run_campaign(const Manifest& m, const std::string& results_path, const RunOptions& opt,
                        const CaseFunction& run_one) {
  const auto t0 = std::chrono::steady_clock::now();
  ResultStore store(results_path);
  RunSummary sum;
  const Work work = select_cases(m, store.recorded(), opt, sum);
  const int avail = core::available_threads();
  int jobs = opt.jobs > 0 ? opt.jobs : avail;
  jobs = std::max(1, std::min<int>(jobs, static_cast<int>(work.cases.size())));
  const core::Exec case_exec{core::Backend::host, std::max(1, avail / jobs)};
  if (!opt.quiet)
    std::fprintf(stderr, "toughness run: %s: %zu cases, %zu already recorded, %zu to run on %d worker%s -> %s\n",
                 m.name.c_str(), sum.total, sum.skipped, work.cases.size(), jobs, jobs == 1 ? "" : "s",
                 results_path.c_str());
  Progress progress(m, store, opt, work, t0);
  try {
    run_workers(work, jobs, case_exec, store, progress, run_one);
  } catch (...) {
    if (!opt.quiet && progress.tty() && !work.cases.empty()) std::fprintf(stderr, "\n");
    throw;
  }
  if (!opt.quiet && progress.tty() && !work.cases.empty()) std::fprintf(stderr, "\n");
  const AssemblyCounts counts = store.assemble(m);
  sum.ran = progress.finished();
  sum.failed_now = progress.failed();
  sum.failed_total = counts.failed;
  sum.done_total = counts.done;
  sum.interrupted = interrupt_requested();
  sum.elapsed = progress.elapsed();
  return sum;
}

}  // namespace toughness::studies
