#pragma once
// Numbers in specimen error messages: six significant digits.
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace toughness::specimens {

inline std::string fmt(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

/// Throws std::invalid_argument "<what>: problem; problem; ..." when there are problems.
template <class Problems>
void throw_if_problems(const std::string& what, const Problems& problems) {
  if (problems.empty()) return;
  std::string all;
  for (const auto& x : problems) all += (all.empty() ? "" : "; ") + x.message;
  throw std::invalid_argument(what + ": " + all);
}

}  // namespace toughness::specimens
