#pragma once
// Input errors, each naming the file, the JSON path, what was expected and what was found.
#include <string>
#include <vector>

namespace toughness::studies {

struct Diagnostic {
  std::string file;
  std::string pointer;  ///< JSON pointer into the input ("/specimens/1/crack_length/sweep/2"); "" = whole file
  std::string expected;
  std::string found;
  std::string message() const;  ///< "file: /pointer: expected ..., found ..."
};

/// All problems with one input, collected before any work starts.
class InputError : public std::exception {
 public:
  explicit InputError(std::vector<Diagnostic> d);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
  const char* what() const noexcept override { return text_.c_str(); }

 private:
  std::vector<Diagnostic> diagnostics_;
  std::string text_;
};

/// Levenshtein distance, for "did you mean" suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b);
/// The candidate nearest to `word`, or "" when none is close enough to be a plausible typo.
std::string nearest(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace toughness::studies
