#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/exec.hpp"
#include "core/trace.hpp"

using namespace toughness::core;

TEST(Exec, ReduceSumIsIndependentOfThreadCount) {
  const std::size_t n = 100003;
  auto term = [](std::size_t i) {
    return std::sin(0.001 * static_cast<double>(i)) * 1e-3 + 1.0 / (1.0 + static_cast<double>(i));
  };
  const double one = reduce_sum(Exec{Backend::host, 1}, n, term);
  const double two = reduce_sum(Exec{Backend::host, 2}, n, term);
  const double four = reduce_sum(Exec{Backend::host, 4}, n, term);
  EXPECT_EQ(one, two);  // bitwise: fixed chunking
  EXPECT_EQ(one, four);
  double serial = 0.0;
  for (std::size_t i = 0; i < n; ++i) serial += term(i);
  EXPECT_NEAR(one, serial, 1e-12 * std::abs(serial));
}

TEST(Exec, ForallVisitsEveryIndexOnce) {
  std::vector<int> hits(5000, 0);
  forall(Exec{Backend::host, 2}, hits.size(), [&](std::size_t i) { hits[i] += 1; });
  for (int h : hits) EXPECT_EQ(h, 1);
}

TEST(Trace, TopicsAreParsedByNameAndSwitchedByTheProgram) {
  using toughness::core::TraceTopic;
  const unsigned two = toughness::core::parse_trace_topics("ramp,newton");
  EXPECT_EQ(two, static_cast<unsigned>(TraceTopic::ramp) | static_cast<unsigned>(TraceTopic::newton));
  EXPECT_EQ(toughness::core::parse_trace_topics(""), 0u);
  EXPECT_THROW(toughness::core::parse_trace_topics("ramp,rmp"), std::invalid_argument);
  EXPECT_FALSE(toughness::core::tracing(TraceTopic::ramp));  // off unless switched on
  toughness::core::set_trace(two);
  EXPECT_TRUE(toughness::core::tracing(TraceTopic::newton));
  EXPECT_FALSE(toughness::core::tracing(TraceTopic::cholmod));
  toughness::core::set_trace(toughness::core::parse_trace_topics("all"));
  EXPECT_TRUE(toughness::core::tracing(TraceTopic::low_rank));
  toughness::core::set_trace(0);
}
