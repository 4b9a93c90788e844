#include "campaign/runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "analysis/fracture.hpp"
#include "campaign/result_store.hpp"

namespace toughness::studies {

namespace {

std::atomic<int> g_interrupts{0};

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
  [[maybe_unused]] const auto n = ::write(STDERR_FILENO, msg, sizeof msg - 1);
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

CaseResult solve_safely(const CaseSpec& c, const core::Exec& exec, const CaseFunction& run_one) {
  const auto c0 = std::chrono::steady_clock::now();
  CaseResult r;
  try {
    apply_test_hooks(c.index);
    r = run_one(c, exec);
    if (r.status == "done")
      if (const std::string bad = non_finite_entry(r.summary); !bad.empty())
        r = failed_result("non-finite result " + bad + ": the inputs are outside the range the solver resolves");
  } catch (const std::bad_alloc&) {
    r = failed_result("out of memory");
  } catch (const std::exception& e) {
    r = failed_result(e.what());
  } catch (...) {
    r = failed_result("unknown exception");
  }
  r.id = c.id;
  r.index = c.index;
  r.parameters = c.parameters;
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
  return r;
}

void install_interrupt_handler() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGHUP, on_signal);  // a closed terminal or ssh session: stop as cleanly as on Ctrl-C
}
bool interrupt_requested() { return g_interrupts.load() > 0; }

RunSummary run_campaign(const Manifest& m, const std::string& results_path, const RunOptions& opt,
                        const CaseFunction& run_one) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  ResultStore store(results_path);
  const auto recorded = store.recorded();

  RunSummary sum;
  std::vector<const CaseSpec*> todo;
  for (const auto& c : m.cases) {
    if (static_cast<int>(c.index % static_cast<std::size_t>(opt.shard_count)) != opt.shard_index) continue;
    ++sum.total;
    const auto it = recorded.find(c.id);
    const bool have = it != recorded.end();
    const bool rerun = !have || opt.force || (opt.retry_failed && it->second == "failed");
    if (rerun)
      todo.push_back(&c);
    else
      ++sum.skipped;
  }

  // expected costs: the order of the cases (longest first) and the progress's ETA
  std::vector<double> cost(todo.size());
  for (std::size_t k = 0; k < todo.size(); ++k) cost[k] = std::max(expected_cost(todo[k]->parameters), 1.0);
  if (opt.longest_first) {
    std::vector<std::size_t> order(todo.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
    std::vector<const CaseSpec*> sorted_todo;
    std::vector<double> sorted_cost;
    for (std::size_t k : order) {
      sorted_todo.push_back(todo[k]);
      sorted_cost.push_back(cost[k]);
    }
    todo.swap(sorted_todo);
    cost.swap(sorted_cost);
  }
  double cost_total = 0.0, cost_done = 0.0;
  for (double c : cost) cost_total += c;

  const int avail = core::available_threads();
  int jobs = opt.jobs > 0 ? opt.jobs : avail;
  jobs = std::max(1, std::min<int>(jobs, static_cast<int>(todo.size())));
  const core::Exec case_exec{core::Backend::host, std::max(1, avail / jobs)};
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  if (!opt.quiet) {
    std::fprintf(stderr, "toughness run: %s: %zu cases, %zu already recorded, %zu to run on %d worker%s -> %s\n",
                 m.name.c_str(), sum.total, sum.skipped, todo.size(), jobs, jobs == 1 ? "" : "s", results_path.c_str());
  }

  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex progress_mutex;
  std::size_t finished = 0, failed = 0;
  double last_print = -1.0, last_checkpoint = 0.0;
  std::string store_error;  // the first failure to write the store; it ends the run

  auto record = [&](const CaseSpec& c, const CaseResult& r, double case_cost) {
    std::lock_guard lock(progress_mutex);
    ++finished;
    cost_done += case_cost;
    if (r.status != "done") {
      ++failed;
      if (!opt.quiet)
        std::fprintf(stderr, "%scase %zu (%s) failed: %s\n", tty ? "\r\033[K" : "", c.index, c.id.c_str(),
                     r.message.c_str());
    }
    const double now = elapsed();
    if (!opt.quiet && (now - last_print >= 0.5 || finished == todo.size())) {
      last_print = now;
      // by expected cost: with the longest cases first, the count of cases would overstate what is left
      const double eta = finished ? now / cost_done * std::max(cost_total - cost_done, 0.0) : -1.0;
      std::fprintf(stderr, "%s[%*zu/%zu] %3.0f%%  failed %zu  elapsed %s  ETA %s  %s%s", tty ? "\r\033[K" : "",
                   static_cast<int>(std::to_string(todo.size()).size()), finished, todo.size(),
                   100.0 * static_cast<double>(finished) / static_cast<double>(todo.size()), failed,
                   clock_text(now).c_str(), clock_text(eta).c_str(), c.label().c_str(), tty ? "" : "\n");
      std::fflush(stderr);
    }
    if (now - last_checkpoint >= opt.checkpoint_seconds && finished < todo.size()) {
      last_checkpoint = now;
      store.assemble(m);
    }
  };
  auto fail_store = [&](const std::string& why) {
    std::lock_guard lock(progress_mutex);
    if (store_error.empty()) store_error = why;
    stop = true;
  };
  // No exception leaves a worker: a case's own failure is a failed case (solve_safely), and a failure
  // to store it stops the run and is raised once every worker has returned.
  auto worker = [&] {
    while (!interrupt_requested() && !stop.load()) {
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) break;
      const CaseSpec& c = *todo[k];
      const CaseResult r = solve_safely(c, case_exec, run_one);
      try {
        store.write(r);
        record(c, r, cost[k]);
      } catch (const std::exception& e) {
        fail_store(e.what());
      } catch (...) {
        fail_store("unknown exception while storing case " + c.id);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
  if (!todo.empty()) worker();
  for (auto& t : pool) t.join();
  if (!opt.quiet && tty && !todo.empty()) std::fprintf(stderr, "\n");
  if (!store_error.empty()) throw WriteError(store_error);

  const AssemblyCounts counts = store.assemble(m);
  sum.ran = finished;
  sum.failed_now = failed;
  sum.failed_total = counts.failed;
  sum.done_total = counts.done;
  sum.interrupted = interrupt_requested();
  sum.elapsed = elapsed();
  return sum;
}

}  // namespace toughness::studies
