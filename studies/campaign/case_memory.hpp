#pragma once
// The peak resident memory of a case while it runs, for /summary's peak_memory column.
//
// Linux keeps one high-water mark per process, so a case's own peak is exact only while it is the only
// case of its process: then the mark is reset when the case starts (/proc/self/clear_refs) and read when
// it ends (VmHWM), which catches even the shortest spike. While other cases run in the same process the
// value is the process's resident memory sampled every 10 ms over the case's life: an upper bound that
// includes the other cases (run with -j 1, or one case per MPI rank, for each case's own figure).
#include <cstdint>
#include <memory>

namespace toughness::studies {

class CaseMemory {
 public:
  CaseMemory();  ///< the case starts
  ~CaseMemory();
  CaseMemory(const CaseMemory&) = delete;
  CaseMemory& operator=(const CaseMemory&) = delete;
  /// The peak so far [bytes]; 0 where /proc cannot be read.
  double peak_bytes() const;

  struct Tracker;

 private:
  std::shared_ptr<Tracker> tracker_;
};

}  // namespace toughness::studies
