#include "input/json_values.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace toughness::studies {

std::string show_json(const nlohmann::json& v) {
  std::string s;
  if (v.is_string())  // escaped, so that a NUL or a newline stays visible on one line
    s = "string " + v.dump();
  else if (v.is_object())
    s = "object " + v.dump();
  else if (v.is_array())
    s = "array " + v.dump();
  else if (v.is_boolean())
    s = "boolean " + v.dump();
  else if (v.is_null())
    s = "null";
  else
    s = v.dump();
  if (s.size() > 80) s = s.substr(0, 77) + "...";
  return s;
}

std::string number_text(double v, int digits) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string escape_pointer_key(const std::string& k) {
  std::string o;
  for (char c : k) {
    if (c == '~')
      o += "~0";
    else if (c == '/')
      o += "~1";
    else
      o += c;
  }
  return o;
}

std::string implausible_bare_value(const nlohmann::json& v, Dimension dim) {
  if (!v.is_number() || dim != Dimension::pressure) return "";
  const double x = v.get<double>();
  if (!(x > 0.0 && x < kMinPlausibleBarePressure)) return "";
  return "a bare number is in Pa: " + show_json(v) +
         " Pa is implausibly small for a modulus or strength; give a unit ({\"value\": " + show_json(v) +
         ", \"unit\": \"MPa\"}) if Pa is not meant";
}

std::optional<double> quantity_to_si(const nlohmann::json& v, Dimension dim, const std::string& ptr,
                                     const ErrorSink& error, bool integer) {
  if (v.is_number()) {
    // a bare angle is in radians; beyond one turn it is almost surely degrees without a unit
    const double x = v.get<double>();
    if (dim == Dimension::angle && std::abs(x) > kMaxBareAngle) {
      error(ptr, "an angle in radians in [-2 pi, 2 pi] (or with a unit: {\"value\": x, \"unit\": \"deg\"})",
            show_json(v));
      return std::nullopt;
    }
    return x;
  }
  if (v.is_object() && dim != Dimension::dimensionless && (v.contains("value") || v.contains("unit"))) {
    bool ok = true;
    for (const auto& [k, _] : v.items())
      if (k != "value" && k != "unit") {
        error(ptr + "/" + escape_pointer_key(k), "only the keys \"value\" and \"unit\" in a quantity",
              "key \"" + k + "\"");
        ok = false;
      }
    if (!v.contains("value") || !v["value"].is_number()) {
      error(ptr + "/value", "a number", v.contains("value") ? show_json(v["value"]) : "nothing");
      ok = false;
    }
    if (!v.contains("unit") || !v["unit"].is_string()) {
      error(ptr + "/unit", "a unit of " + dimension_phrase(dim).substr(2),
            v.contains("unit") ? show_json(v["unit"]) : "nothing");
      ok = false;
    }
    if (!ok) return std::nullopt;
    const auto factor = unit_factor(dim, v["unit"].get<std::string>());
    if (!factor) {
      std::string list;
      for (const auto& u : known_units(dim)) list += (list.empty() ? "" : ", ") + u;
      error(ptr + "/unit", "a unit of " + dimension_phrase(dim).substr(2) + " (" + list + ")", show_json(v["unit"]));
      return std::nullopt;
    }
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.*g", 15, v["value"].get<double>() * *factor);
    return std::strtod(buf, nullptr);
  }
  const std::string what = dim == Dimension::dimensionless ? (integer ? "an integer" : "a number")
                                                           : dimension_phrase(dim) + " (a number in " + si_unit(dim) +
                                                                 " or {\"value\": x, \"unit\": \"...\"})";
  error(ptr, what, show_json(v));
  return std::nullopt;
}

}  // namespace toughness::studies
