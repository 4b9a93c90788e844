// Per-case peak memory: a case's peak includes what it touched, a case alone in the process does not
// inherit the peak of an earlier one (the high-water mark is reset), and a case sharing the process is
// sampled while it runs.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <memory>
#include <thread>

#include "campaign/case_memory.hpp"

namespace toughness::studies {
namespace {

constexpr std::size_t kBig = 256u << 20;  // 256 MiB: far above the test process's own few tens of MiB

/// Touches `bytes` of fresh memory (so that it is resident), holds it for `hold`, then frees it.
void touch(std::size_t bytes, std::chrono::milliseconds hold) {
  auto block = std::make_unique<char[]>(bytes);
  std::memset(block.get(), 1, bytes);
  std::this_thread::sleep_for(hold);
  volatile char keep = block[bytes / 2];
  (void)keep;
}

TEST(CaseMemory, AloneTheCaseSeesItsOwnSpikeAndNotAnEarlierOne) {
  double big = 0.0;
  {
    const CaseMemory m;
    touch(kBig, std::chrono::milliseconds(0));  // shorter than the sampling period: only the mark sees it
    big = m.peak_bytes();
  }
  EXPECT_GT(big, static_cast<double>(kBig));
  const CaseMemory small;
  touch(1u << 20, std::chrono::milliseconds(0));
  EXPECT_GT(small.peak_bytes(), 1e6);
  EXPECT_LT(small.peak_bytes(), big - 0.5 * static_cast<double>(kBig));
}

TEST(CaseMemory, SharingTheProcessTheCaseIsSampled) {
  const CaseMemory first;
  double peak = 0.0;
  std::thread other([&] {
    const CaseMemory second;
    touch(kBig, std::chrono::milliseconds(100));  // ten sampling periods
    peak = second.peak_bytes();
  });
  other.join();
  EXPECT_GT(peak, static_cast<double>(kBig));
  EXPECT_GT(first.peak_bytes(), static_cast<double>(kBig));  // the upper bound includes the other case
}

}  // namespace
}  // namespace toughness::studies
