#pragma once
// A declarative schema of a JSON input (each object's keys with their kind, physical dimension, bounds,
// choices and default) and the validator that checks a document against it, collecting every problem
// with its JSON pointer. The campaign manifest and the `toughness pd` input are both read through it.
#include <cstddef>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <unordered_set>
#include <vector>

#include "input/diagnostics.hpp"
#include "input/units.hpp"

namespace toughness::studies {

using json = nlohmann::json;

inline constexpr double kInf = std::numeric_limits<double>::infinity();

enum class Kind { number, integer, boolean, string, object, array };

struct Schema;

struct Field {
  std::string key;
  Kind kind = Kind::number;
  Dimension dim = Dimension::dimensionless;
  bool required = false;
  json default_value = nullptr;  ///< SI value used when absent; null: no default
  std::string default_from;      ///< sibling key whose value is the default (resolved by the manifest reader)
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
  std::vector<std::string> choices;
  bool sweepable = true;           ///< the manifest reader accepts a sweep or range here
  bool nonempty = false;           ///< a string that must not be ""
  const Schema* schema = nullptr;  ///< object, or the items of an array; null: the reader checks its content
  // arrays: every item is checked as a value of kind `items` with the dimension, bounds and choices above
  // (an item that is itself an array, a matrix row, only for being one: the reader checks its content)
  Kind items = Kind::number;
  std::size_t size = 0;   ///< the number of items; 0: any
  bool nullable = false;  ///< an item may be null
  std::string noun;       ///< what the items are, for messages ("region names"); "" names their kind
};

struct Schema {
  std::string what;
  std::vector<Field> fields;
  std::vector<std::vector<std::string>> exactly_one_of;
  std::vector<std::string> keys() const;
};

/// Field constructors for schemas.
namespace fields {
Field quantity(std::string key, Dimension d, bool required, double lo, bool lo_open, json def = nullptr);
Field positive(std::string key, Dimension d, bool required = true, json def = nullptr);
Field fraction(std::string key, double lo, double hi, bool lo_open, bool hi_open, bool required, json def = nullptr);
Field text(std::string key, bool required, std::vector<std::string> choices = {}, json def = nullptr);
/// A required name: a non-empty string (it labels cases, groups and the results file).
Field name_field();
Field object(std::string key, const Schema* s, bool required);
Field flag(std::string key, bool def);
/// An integer >= lo (> lo when lo_open).
Field integer(std::string key, double lo, bool lo_open, bool required, json def = nullptr);
/// An array of `size` plain numbers; with `nullable`, null leaves a component free.
Field numbers(std::string key, std::size_t size, bool required, bool nullable = false);
/// An array of strings, `noun` naming them in messages.
Field strings(std::string key, std::string noun);
/// An array of values of `items` kind whose content the reader checks (objects, rows of a matrix).
Field array(std::string key, Kind items, std::string noun, std::size_t size = 0);
}  // namespace fields

/// Checks JSON values against fields and schemas, collecting each problem once with its JSON pointer,
/// and warnings for accepted but suspicious values. Readers that take more than plain values (the
/// manifest's sweeps and default_from links) override absent() and present().
class SchemaValidator {
 public:
  explicit SchemaValidator(std::string file) : file_(std::move(file)) {}
  virtual ~SchemaValidator() = default;

  std::vector<Diagnostic> diags;
  std::vector<std::string> warnings;
  static constexpr std::size_t kMaxListed = 100;

  /// Collects a problem once; past kMaxListed distinct problems only counts them, so that a sweep whose
  /// every case fails neither floods the terminal nor costs quadratic time.
  void error(const std::string& ptr, std::string expected, std::string found);
  /// Collects a warning once (a sweep's items share their sweep's).
  void warn(const std::string& w);
  /// The problems, with one last line counting those not listed.
  std::vector<Diagnostic> all() const;

  /// `in` against `s`: unknown keys (with the nearest known one suggested), exactly_one_of groups,
  /// required keys, then every field; `out` receives the SI values, with defaults for absent keys and
  /// null for refused values.
  void object(const json& in, const Schema& s, const std::string& ptr, json& out);
  /// One plain value against its field; returns the SI value, or null when refused.
  json scalar(const json& v, const Field& f, const std::string& ptr);
  /// A value of any kind against its field (an object against its schema, an array item by item).
  json value(const json& v, const Field& f, const std::string& ptr);

  std::string bounds_phrase(const Field& f) const;
  std::string describe(const Field& f) const;

 protected:
  /// A key of the schema that `in` lacks: a required one is an error, a default fills in.
  virtual void absent(const Field& f, const std::string& ptr, json& out);
  /// A key that `in` has (not an object with a schema, which object() checks itself).
  virtual void present(const json& v, const Field& f, const std::string& ptr, json& out);

 private:
  void unknown_keys(const json& in, const Schema& s, const std::string& ptr);
  void one_of_groups(const json& in, const Schema& s, const std::string& ptr);
  json array_value(const json& v, const Field& f, const std::string& ptr);
  std::string file_;
  std::unordered_set<std::size_t> seen_;  // hashes of the problems collected (a set of strings would grow)
  std::size_t unlisted_ = 0;
};

}  // namespace toughness::studies
