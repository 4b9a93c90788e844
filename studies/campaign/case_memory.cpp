#include "campaign/case_memory.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <string>
#include <thread>

namespace toughness::studies {

namespace {

/// The resident set of this process [bytes] from /proc/self/statm; 0 when it cannot be read.
double resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0.0;
  long size = 0, resident = 0;
  const int n = std::fscanf(f, "%ld %ld", &size, &resident);
  std::fclose(f);
  return n == 2 ? static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) : 0.0;
}

/// The process's high-water mark of resident memory (VmHWM of /proc/self/status) [bytes]; 0 if unknown.
double high_water_bytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return 1024.0 * std::atof(line.c_str() + 6);
  return 0.0;
}

/// Resets the high-water mark to the present resident set; false where the kernel does not allow it.
bool reset_high_water() {
  std::FILE* f = std::fopen("/proc/self/clear_refs", "w");
  if (!f) return false;
  const bool ok = std::fputs("5", f) >= 0;
  return std::fclose(f) == 0 && ok;
}

}  // namespace

struct CaseMemory::Tracker {
  double peak = 0.0;
  bool alone = true, reset = false;
};

namespace {

/// The cases in flight and the thread that samples the resident set while any is.
class Monitor {
 public:
  static Monitor& instance() {
    static Monitor m;
    return m;
  }
  ~Monitor() {
    {
      std::lock_guard lock(mutex_);
      quit_ = true;
    }
    if (sampler_.joinable()) sampler_.join();
  }

  void add(const std::shared_ptr<CaseMemory::Tracker>& t) {
    std::lock_guard lock(mutex_);
    if (cases_.empty())
      t->reset = reset_high_water();
    else
      for (auto* other : cases_) other->alone = false;
    t->alone = cases_.empty();
    t->peak = resident_bytes();
    cases_.insert(t.get());
    if (!sampler_.joinable()) sampler_ = std::thread([this] { sample(); });
  }
  void remove(CaseMemory::Tracker* t) {
    std::lock_guard lock(mutex_);
    cases_.erase(t);
  }
  double peak(const CaseMemory::Tracker& t) {
    std::lock_guard lock(mutex_);
    double p = std::max(t.peak, resident_bytes());
    if (t.alone && t.reset) p = std::max(p, high_water_bytes());
    return p;
  }

 private:
  void sample() {
    for (;;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      std::lock_guard lock(mutex_);
      if (quit_) return;
      if (cases_.empty()) continue;
      const double now = resident_bytes();
      for (auto* t : cases_) t->peak = std::max(t->peak, now);
    }
  }

  std::mutex mutex_;
  std::set<CaseMemory::Tracker*> cases_;
  std::thread sampler_;
  bool quit_ = false;
};

}  // namespace

CaseMemory::CaseMemory() : tracker_(std::make_shared<Tracker>()) { Monitor::instance().add(tracker_); }
CaseMemory::~CaseMemory() { Monitor::instance().remove(tracker_.get()); }
double CaseMemory::peak_bytes() const { return Monitor::instance().peak(*tracker_); }

}  // namespace toughness::studies
