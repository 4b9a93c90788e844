#include "core/trace.hpp"

#include <atomic>
#include <stdexcept>
#include <utility>

namespace toughness::core {

namespace {

std::atomic<unsigned> g_topics{0};

constexpr std::pair<const char*, TraceTopic> kNames[] = {
    {"ramp", TraceTopic::ramp},   {"newton", TraceTopic::newton},   {"region", TraceTopic::region},
    {"inner", TraceTopic::inner}, {"cholmod", TraceTopic::cholmod}, {"low_rank", TraceTopic::low_rank},
};

}  // namespace

void set_trace(unsigned topics) { g_topics.store(topics, std::memory_order_relaxed); }

bool tracing(TraceTopic t) { return (g_topics.load(std::memory_order_relaxed) & static_cast<unsigned>(t)) != 0; }

unsigned parse_trace_topics(const std::string& spec) {
  unsigned out = 0;
  std::size_t from = 0;
  while (from <= spec.size()) {
    const std::size_t comma = std::min(spec.find(',', from), spec.size());
    const std::string name = spec.substr(from, comma - from);
    from = comma + 1;
    if (name.empty()) continue;
    if (name == "all" || name == "1") {
      out = ~0u;
      continue;
    }
    bool known = false;
    for (const auto& [n, t] : kNames)
      if (name == n) out |= static_cast<unsigned>(t), known = true;
    if (!known)
      throw std::invalid_argument("unknown trace topic \"" + name +
                                  "\" (ramp, newton, region, inner, cholmod, low_rank or all)");
  }
  return out;
}

}  // namespace toughness::core
