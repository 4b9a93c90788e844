#include "input/schema.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>

#include "input/json_values.hpp"

namespace toughness::studies {

std::vector<std::string> Schema::keys() const {
  std::vector<std::string> k;
  for (const auto& f : fields) k.push_back(f.key);
  return k;
}

namespace fields {

Field quantity(std::string key, Dimension d, bool required, double lo, bool lo_open, json def) {
  Field f;
  f.key = std::move(key);
  f.kind = Kind::number;
  f.dim = d;
  f.required = required;
  f.lo = lo;
  f.lo_open = lo_open;
  f.default_value = std::move(def);
  return f;
}
Field positive(std::string key, Dimension d, bool required, json def) {
  return quantity(std::move(key), d, required, 0.0, true, std::move(def));
}
Field fraction(std::string key, double lo, double hi, bool lo_open, bool hi_open, bool required, json def) {
  Field f = quantity(std::move(key), Dimension::dimensionless, required, lo, lo_open, std::move(def));
  f.hi = hi;
  f.hi_open = hi_open;
  return f;
}
Field text(std::string key, bool required, std::vector<std::string> choices, json def) {
  Field f;
  f.key = std::move(key);
  f.kind = Kind::string;
  f.required = required;
  f.choices = std::move(choices);
  f.default_value = std::move(def);
  f.sweepable = !f.choices.empty();
  return f;
}
Field name_field() {
  Field f = text("name", true);
  f.nonempty = true;
  return f;
}
Field object(std::string key, const Schema* s, bool required) {
  Field f;
  f.key = std::move(key);
  f.kind = Kind::object;
  f.schema = s;
  f.required = required;
  f.sweepable = false;
  return f;
}
Field flag(std::string key, bool def) {
  Field f;
  f.key = std::move(key);
  f.kind = Kind::boolean;
  f.default_value = def;
  f.sweepable = false;
  return f;
}
Field integer(std::string key, double lo, bool lo_open, bool required, json def) {
  Field f = quantity(std::move(key), Dimension::dimensionless, required, lo, lo_open, std::move(def));
  f.kind = Kind::integer;
  return f;
}
Field numbers(std::string key, std::size_t size, bool required, bool nullable) {
  Field f = array(std::move(key), Kind::number, "numbers", size);
  f.required = required;
  f.nullable = nullable;
  return f;
}
Field strings(std::string key, std::string noun) { return array(std::move(key), Kind::string, std::move(noun)); }
Field array(std::string key, Kind items, std::string noun, std::size_t size) {
  Field f;
  f.key = std::move(key);
  f.kind = Kind::array;
  f.items = items;
  f.noun = std::move(noun);
  f.size = size;
  f.sweepable = false;
  return f;
}

}  // namespace fields

void SchemaValidator::error(const std::string& ptr, std::string expected, std::string found) {
  const std::size_t h = std::hash<std::string>{}(ptr + '\0' + expected + '\0' + found);
  if (!seen_.insert(h).second) return;
  if (diags.size() < kMaxListed)
    diags.push_back({file_, ptr, std::move(expected), std::move(found)});
  else
    ++unlisted_;
}

void SchemaValidator::warn(const std::string& w) {
  if (std::find(warnings.begin(), warnings.end(), w) == warnings.end()) warnings.push_back(w);
}

std::vector<Diagnostic> SchemaValidator::all() const {
  auto out = diags;
  if (unlisted_ > 0)
    out.push_back(
        {file_, "", "at most " + std::to_string(kMaxListed) + " problems listed", std::to_string(unlisted_) + " more"});
  return out;
}

std::string SchemaValidator::bounds_phrase(const Field& f) const {
  const std::string unit = f.dim == Dimension::dimensionless ? "" : " " + si_unit(f.dim);
  std::string kind = f.kind == Kind::integer ? "an integer" : dimension_phrase(f.dim);
  if (f.lo == 0.0 && f.lo_open && f.hi == kInf) {  // "a length" -> "a positive length", "an energy ..." too
    if (f.kind == Kind::integer) return "a positive integer";
    const std::string phrase = dimension_phrase(f.dim);
    return "a positive " + phrase.substr(phrase.find(' ') + 1);
  }
  if (f.lo > -kInf || f.hi < kInf) {
    kind += " in " + std::string(f.lo_open ? "(" : "[") + (f.lo > -kInf ? number_text(f.lo) : "-inf") + ", " +
            (f.hi < kInf ? number_text(f.hi) : "inf") + (f.hi_open ? ")" : "]") + unit;
  }
  return kind;
}

namespace {

/// "one of \"a\", \"b\"" and what was found, with the nearest choice suggested.
std::pair<std::string, std::string> choice_problem(const json& v, const std::vector<std::string>& choices) {
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + ("\"" + c + "\"");
  std::string found = show_json(v);
  if (const auto n = nearest(v.get<std::string>(), choices); !n.empty()) found += " (did you mean \"" + n + "\"?)";
  return {"one of " + list, found};
}

}  // namespace

json SchemaValidator::scalar(const json& v, const Field& f, const std::string& ptr) {
  switch (f.kind) {
    case Kind::boolean:
      if (!v.is_boolean()) return error(ptr, "true or false", show_json(v)), json(nullptr);
      return v;
    case Kind::string:
      if (!v.is_string()) return error(ptr, "a string", show_json(v)), json(nullptr);
      if (v.get<std::string>().find('\0') != std::string::npos)
        return error(ptr, "a string without NUL characters", show_json(v)), json(nullptr);
      if (f.nonempty && v.get<std::string>().empty()) return error(ptr, "a non-empty string", "\"\""), json(nullptr);
      if (!f.choices.empty() &&
          std::find(f.choices.begin(), f.choices.end(), v.get<std::string>()) == f.choices.end()) {
        auto [expected, found] = choice_problem(v, f.choices);
        return error(ptr, expected, found), json(nullptr);
      }
      return v;
    default:
      break;
  }
  // an integer field may also take one of its named choices (segments: "auto")
  if (f.kind == Kind::integer && v.is_string() && !f.choices.empty()) {
    if (std::find(f.choices.begin(), f.choices.end(), v.get<std::string>()) != f.choices.end()) return v;
    return error(ptr, bounds_phrase(f) + " or \"" + f.choices.front() + "\"", show_json(v)), json(nullptr);
  }
  const auto q = quantity_to_si(
      v, f.dim, ptr, [this](const std::string& p, const std::string& e, const std::string& fd) { error(p, e, fd); },
      f.kind == Kind::integer);
  if (!q) return nullptr;
  if (const auto w = implausible_bare_value(v, f.dim); !w.empty()) warn(ptr.substr(0, ptr.find(" (")) + ": " + w);
  const double x = *q;
  if (!std::isfinite(x)) return error(ptr, "a finite number", show_json(v)), json(nullptr);
  if (f.kind == Kind::integer && std::floor(x) != x) return error(ptr, "an integer", show_json(v)), json(nullptr);
  const bool below = f.lo_open ? !(x > f.lo) : !(x >= f.lo);
  const bool above = f.hi_open ? !(x < f.hi) : !(x <= f.hi);
  if (below || above) return error(ptr, bounds_phrase(f), show_json(v)), json(nullptr);
  if (f.kind == Kind::integer) {
    if (!(std::abs(x) < 9.2e18)) return error(ptr, "an integer of magnitude below 2^63", show_json(v)), json(nullptr);
    return json(static_cast<std::int64_t>(x));
  }
  return json(x);
}

json SchemaValidator::value(const json& v, const Field& f, const std::string& ptr) {
  if (f.kind == Kind::array) return array_value(v, f, ptr);
  if (f.kind != Kind::object) return scalar(v, f, ptr);
  if (!v.is_object()) return error(ptr, describe(f), show_json(v)), json(nullptr);
  if (!f.schema) return v;
  json out = json::object();
  object(v, *f.schema, ptr, out);
  return out;
}

/// An array: its length, then every item (null where the field allows it).
json SchemaValidator::array_value(const json& v, const Field& f, const std::string& ptr) {
  if (!v.is_array() || (f.size != 0 && v.size() != f.size)) return error(ptr, describe(f), show_json(v)), json(nullptr);
  Field item = f;
  item.kind = f.items;
  json out = json::array();
  bool ok = true;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (f.nullable && v[i].is_null()) {
      out.push_back(nullptr);
      continue;
    }
    const std::string ip = ptr + "/" + std::to_string(i);
    if (f.items == Kind::array && !v[i].is_array())  // rows: their content is the reader's to check
      error(ip, "an array", show_json(v[i]));
    out.push_back(f.items == Kind::array ? (v[i].is_array() ? v[i] : json(nullptr)) : value(v[i], item, ip));
    ok = ok && !out.back().is_null();
  }
  return ok ? out : json(nullptr);
}

void SchemaValidator::object(const json& in, const Schema& s, const std::string& ptr, json& out) {
  if (!in.is_object()) return error(ptr, "an object (" + s.what + ")", show_json(in));
  unknown_keys(in, s, ptr);
  one_of_groups(in, s, ptr);
  for (const auto& f : s.fields) {
    const std::string fp = ptr + "/" + escape_pointer_key(f.key);
    if (!in.contains(f.key)) {
      absent(f, fp, out);
    } else if (f.kind == Kind::object && f.schema) {
      out[f.key] = json::object();
      object(in[f.key], *f.schema, fp, out[f.key]);
    } else {
      present(in[f.key], f, fp, out);
    }
  }
}

void SchemaValidator::unknown_keys(const json& in, const Schema& s, const std::string& ptr) {
  const auto keys = s.keys();
  for (const auto& [k, _] : in.items()) {
    if (std::find(keys.begin(), keys.end(), k) != keys.end()) continue;
    std::string found = "unknown key \"" + k + "\"";
    if (const auto n = nearest(k, keys); !n.empty()) found += " (did you mean \"" + n + "\"?)";
    std::string list;
    for (const auto& x : keys) list += (list.empty() ? "" : ", ") + x;
    error(ptr + "/" + escape_pointer_key(k), "a key of " + s.what + " (" + list + ")", found);
  }
}

void SchemaValidator::one_of_groups(const json& in, const Schema& s, const std::string& ptr) {
  for (const auto& group : s.exactly_one_of) {
    int present = 0;
    for (const auto& k : group) present += in.contains(k) ? 1 : 0;
    if (present != 1) {
      std::string list;
      for (const auto& k : group) list += (list.empty() ? "" : " or ") + ("\"" + k + "\"");
      error(ptr, "exactly one of " + list, present == 0 ? "neither" : "both");
    }
  }
}

void SchemaValidator::absent(const Field& f, const std::string& ptr, json& out) {
  if (f.required)
    error(ptr, "a value for \"" + f.key + "\" (" + describe(f) + ")", "nothing");
  else if (!f.default_value.is_null())
    out[f.key] = f.default_value;
}

void SchemaValidator::present(const json& v, const Field& f, const std::string& ptr, json& out) {
  out[f.key] = value(v, f, ptr);
}

std::string SchemaValidator::describe(const Field& f) const {
  switch (f.kind) {
    case Kind::object:
      return "an object";
    case Kind::boolean:
      return "true or false";
    case Kind::string:
      return f.choices.empty() ? "a string" : "one of the choices";
    case Kind::array: {
      const std::string of = f.size != 0 ? " of " + std::to_string(f.size) : " of";
      return "an array" + of + " " + f.noun + (f.nullable ? " (null leaves a component free)" : "");
    }
    default:
      return bounds_phrase(f);
  }
}

}  // namespace toughness::studies
