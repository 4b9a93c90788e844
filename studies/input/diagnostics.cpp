#include "input/diagnostics.hpp"

#include <algorithm>

namespace toughness::studies {

std::string Diagnostic::message() const {
  std::string s = file + ": " + (pointer.empty() ? "(document)" : pointer) + ": expected " + expected;
  if (!found.empty()) s += ", found " + found;
  return s;
}

InputError::InputError(std::vector<Diagnostic> d) : diagnostics_(std::move(d)) {
  for (const auto& x : diagnostics_) {
    if (!text_.empty()) text_ += '\n';
    text_ += x.message();
  }
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0u : 1u)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = static_cast<std::size_t>(-1);
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  return best_d <= limit ? best : std::string{};
}

}  // namespace toughness::studies
