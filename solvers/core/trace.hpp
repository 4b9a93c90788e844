#pragma once
// The solvers' diagnostic trace on stderr, for profiling a slow case: one line per load step, Newton
// iteration, region solve or factorisation of the topics switched on. Off unless the program switches it
// on (the CLI and the benchmarks from TOUGHNESS_TRACE, docs/testing.md); the solvers never read the
// environment themselves.
#include <string>

namespace toughness::core {

enum class TraceTopic : unsigned {
  ramp = 1u << 0,      ///< every load-step attempt and the ramp's time split
  newton = 1u << 1,    ///< every Newton iteration (full tangent and condensed region)
  region = 1u << 2,    ///< the condensed region's growth and factorisations
  inner = 1u << 3,     ///< the region's inner Newton iterations
  cholmod = 1u << 4,   ///< CHOLMOD's analysis and factorisation times
  low_rank = 1u << 5,  ///< the low-rank tangent's time profile
};

/// Switches the topics on (a bit set of TraceTopic; 0: all off).
void set_trace(unsigned topics);
bool tracing(TraceTopic t);

/// The topics named in `spec`, comma-separated ("ramp,newton"; "all"); throws std::invalid_argument
/// naming an unknown topic.
unsigned parse_trace_topics(const std::string& spec);

}  // namespace toughness::core
