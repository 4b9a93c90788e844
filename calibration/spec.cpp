#include "calibration/spec.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "input/diagnostics.hpp"
#include "input/json_values.hpp"
#include "input/units.hpp"

namespace toughness::calibration {

namespace fs = std::filesystem;
using studies::Diagnostic;
using studies::Dimension;
using studies::InputError;

namespace {

struct QuantityInfo {
  Quantity q;
  const char* name;
  const char* unit;
  Dimension dim;  ///< for unit conversion; compliance has its own units
  bool positive;  ///< data must be > 0
};

const std::vector<QuantityInfo>& quantities() {
  static const std::vector<QuantityInfo> t{
      {Quantity::G_init, "G_init", "J/m^2", Dimension::energy_per_area, true},
      {Quantity::K_init, "K_init", "Pa*m^0.5", Dimension::stress_intensity, true},
      {Quantity::P_init, "P_init", "N", Dimension::force, true},
      {Quantity::peak_load, "peak_load", "N", Dimension::force, true},
      {Quantity::lambda_init, "lambda_init", "1", Dimension::dimensionless, true},
      {Quantity::compliance, "compliance", "m/N", Dimension::dimensionless, true},
      {Quantity::G_energy, "G_energy", "J/m^2", Dimension::energy_per_area, true},
      {Quantity::E1, "E1", "Pa", Dimension::pressure, true},
      {Quantity::E2, "E2", "Pa", Dimension::pressure, true},
      {Quantity::G12, "G12", "Pa", Dimension::pressure, true},
      {Quantity::nu12, "nu12", "1", Dimension::dimensionless, false},
      {Quantity::load_displacement, "load_displacement", "N", Dimension::force, false},
      {Quantity::r_curve, "r_curve", "m", Dimension::length, false},
  };
  return t;
}

const QuantityInfo& info(Quantity q) {
  for (const auto& i : quantities())
    if (i.q == q) return i;
  return quantities().front();
}

std::vector<std::string> quantity_names() {
  std::vector<std::string> out;
  for (const auto& i : quantities()) out.push_back(i.name);
  return out;
}

/// Factor to SI of a compliance unit (length per force).
std::optional<double> compliance_factor(const std::string& unit) {
  const auto slash = unit.find('/');
  if (slash == std::string::npos) return std::nullopt;
  const auto len = studies::unit_factor(Dimension::length, unit.substr(0, slash));
  const auto force = studies::unit_factor(Dimension::force, unit.substr(slash + 1));
  if (!len || !force) return std::nullopt;
  return *len / *force;
}

/// SI factor of a unit of any dimension the manifests know (for parameters and selector values).
std::optional<double> any_unit_factor(const std::string& unit) {
  for (Dimension d : {Dimension::length, Dimension::pressure, Dimension::energy_per_area, Dimension::force,
                      Dimension::angle, Dimension::stress_intensity})
    if (const auto f = studies::unit_factor(d, unit)) return f;
  return std::nullopt;
}

std::string show(const json& v) { return studies::show_json(v); }

/// Collects diagnostics for one file.
struct Checker {
  std::string file;
  std::vector<Diagnostic> diags;
  void error(const std::string& ptr, const std::string& expected, const std::string& found) {
    diags.push_back({file, ptr, expected, found});
  }
  /// Unknown keys of `obj` (not in `known`), with the nearest known key suggested.
  void keys(const json& obj, const std::string& ptr, const std::vector<std::string>& known, const std::string& what) {
    for (const auto& [k, _] : obj.items()) {
      if (std::find(known.begin(), known.end(), k) != known.end()) continue;
      std::string found = "unknown key \"" + k + "\"";
      if (const auto n = studies::nearest(k, known); !n.empty()) found += " (did you mean \"" + n + "\"?)";
      std::string list;
      for (const auto& s : known) list += (list.empty() ? "" : ", ") + s;
      error(ptr + "/" + studies::escape_pointer_key(k), "a key of " + what + " (" + list + ")", found);
    }
  }
  std::optional<double> number(const json& obj, const std::string& key, const std::string& ptr) {
    if (!obj.contains(key)) return std::nullopt;
    const auto& v = obj[key];
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      error(ptr + "/" + key, "a finite number", show(v));
      return std::nullopt;
    }
    return v.get<double>();
  }
  std::string string(const json& obj, const std::string& key, const std::string& ptr, const std::string& def) {
    if (!obj.contains(key)) return def;
    if (!obj[key].is_string()) {
      error(ptr + "/" + key, "a string", show(obj[key]));
      return def;
    }
    return obj[key].get<std::string>();
  }
  template <class E>
  E choice(const json& obj, const std::string& key, const std::string& ptr,
           const std::vector<std::pair<std::string, E>>& options, E def) {
    if (!obj.contains(key)) return def;
    const std::string s = string(obj, key, ptr, "");
    std::string list;
    for (const auto& [name, e] : options) {
      if (name == s) return e;
      list += (list.empty() ? "" : ", ") + name;
    }
    if (obj[key].is_string()) error(ptr + "/" + key, "one of " + list, show(obj[key]));
    return def;
  }
};

/// A quantity (bare SI number or {"value", "unit"}) of dimension `dim` in SI; nullopt with an error.
std::optional<double> quantity_si(Checker& ck, const json& v, Dimension dim, const std::string& ptr) {
  return studies::quantity_to_si(
      v, dim, ptr, [&](const std::string& p, const std::string& e, const std::string& f) { ck.error(p, e, f); });
}

json read_json_file(const std::string& path) { return studies::parse_json_text(studies::read_input_file(path), path); }

}  // namespace

const char* quantity_name(Quantity q) { return info(q).name; }
const char* quantity_unit(Quantity q) { return info(q).unit; }
bool is_modulus(Quantity q) {
  return q == Quantity::E1 || q == Quantity::E2 || q == Quantity::G12 || q == Quantity::nu12;
}
bool is_curve(Quantity q) { return q == Quantity::load_displacement || q == Quantity::r_curve; }

std::string Selector::text() const {
  std::string s;
  if (!specimen.empty()) s += "specimen " + specimen;
  if (!material.empty()) s += std::string(s.empty() ? "" : ", ") + "material " + material;
  for (const auto& [p, v] : values) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    s += std::string(s.empty() ? "" : ", ") + p + " = " + buf;
  }
  return s.empty() ? "any case" : s;
}

bool is_calibration(const json& doc) { return doc.is_object() && doc.contains("base") && doc.contains("parameters"); }

namespace {

// ------------------------------------------------------------------------------------------ parameters

void parse_parameter(Checker& ck, const json& p, const std::string& ptr, const json& base, CalibrationSpec& spec) {
  ck.keys(p, ptr, {"name", "pointers", "pointer", "unit", "lower", "upper", "start", "scale"}, "a parameter");
  ParameterSpec out;
  out.name = ck.string(p, "name", ptr, "");
  if (out.name.empty())
    ck.error(ptr + "/name", "a non-empty parameter name", p.contains("name") ? show(p["name"]) : "nothing");
  for (const auto& q : spec.parameters)
    if (!out.name.empty() && q.name == out.name)
      ck.error(ptr + "/name", "a name no other parameter has", show(p["name"]));
  json pointers =
      p.contains("pointers") ? p["pointers"] : (p.contains("pointer") ? json::array({p["pointer"]}) : json());
  const std::string pptr = ptr + (p.contains("pointers") ? "/pointers" : "/pointer");
  if (!pointers.is_array() || pointers.empty())
    ck.error(pptr, "a non-empty array of JSON pointers into the base manifest",
             pointers.is_null() ? "nothing" : show(pointers));
  else
    for (std::size_t j = 0; j < pointers.size(); ++j) {
      const std::string jp = pptr + (p.contains("pointers") ? "/" + std::to_string(j) : "");
      if (!pointers[j].is_string()) {
        ck.error(jp, "a JSON pointer (string)", show(pointers[j]));
        continue;
      }
      const std::string s = pointers[j].get<std::string>();
      bool exists = false;
      try {
        exists = !s.empty() && base.contains(json::json_pointer(s));
      } catch (const json::exception&) {
      }
      if (!exists) ck.error(jp, "a JSON pointer to a value of the base manifest", "\"" + s + "\", which is not in it");
      out.pointers.push_back(s);
    }
  out.unit = ck.string(p, "unit", ptr, "");
  if (!out.unit.empty()) {
    if (const auto f = any_unit_factor(out.unit))
      out.si_factor = *f;
    else
      ck.error(ptr + "/unit", "a unit the manifests know (m, um, MPa, GPa, J/m^2, N, deg, MPa*m^0.5, ...)",
               show(p["unit"]));
  }
  out.log_scale = ck.choice<bool>(p, "scale", ptr, {{"linear", false}, {"log", true}}, false);
  const auto lo = ck.number(p, "lower", ptr), hi = ck.number(p, "upper", ptr), st = ck.number(p, "start", ptr);
  if (!p.contains("lower")) ck.error(ptr + "/lower", "a lower bound", "nothing");
  if (!p.contains("upper")) ck.error(ptr + "/upper", "an upper bound", "nothing");
  if (lo && hi && !(*lo < *hi))
    ck.error(ptr + "/upper", "an upper bound above the lower bound " + show(*lo), show(*hi));
  if (out.log_scale && lo && !(*lo > 0.0))
    ck.error(ptr + "/lower", "a positive lower bound (the scale is log)", show(*lo));
  if (lo && hi && st && (*st < *lo || *st > *hi))
    ck.error(ptr + "/start", "a start inside the bounds [" + show(*lo) + ", " + show(*hi) + "]", show(*st));
  out.lower = lo.value_or(0.0);
  out.upper = hi.value_or(1.0);
  // default start: the middle of the box in the parameter's scale
  out.start =
      st ? *st : (out.log_scale && out.lower > 0.0 ? std::sqrt(out.lower * out.upper) : 0.5 * (out.lower + out.upper));
  spec.parameters.push_back(out);
}

// ----------------------------------------------------------------------------------------- observations

std::optional<Quantity> quantity_of(const std::string& name) {
  for (const auto& i : quantities())
    if (name == i.name) return i.q;
  return std::nullopt;
}

/// A value with unit as the observation's quantity measures it, in SI.
std::optional<double> observed_si(Checker& ck, const json& row, const std::string& key, Quantity q,
                                  const std::string& ptr, const std::string& unit) {
  const auto v = ck.number(row, key, ptr);
  if (!v) return std::nullopt;
  if (unit.empty()) return v;
  const auto f = q == Quantity::compliance ? compliance_factor(unit) : studies::unit_factor(info(q).dim, unit);
  if (!f) return std::nullopt;  // reported once by the caller
  return *v * *f;
}

void parse_selector(Checker& ck, const json& row, const std::string& ptr, Selector& s) {
  s.specimen = ck.string(row, "specimen", ptr, "");
  s.material = ck.string(row, "material", ptr, "");
  if (!row.contains("where")) return;
  const auto& w = row["where"];
  if (!w.is_object()) {
    ck.error(ptr + "/where", "an object {case pointer: value}", show(w));
    return;
  }
  for (const auto& [k, v] : w.items()) {
    const std::string vp = ptr + "/where/" + studies::escape_pointer_key(k);
    double si = 0.0;
    if (v.is_number())
      si = v.get<double>();
    else if (v.is_object() && v.contains("value") && v["value"].is_number() && v.contains("unit") &&
             v["unit"].is_string()) {
      const auto f = any_unit_factor(v["unit"].get<std::string>());
      if (!f) {
        ck.error(vp + "/unit", "a unit the manifests know", show(v["unit"]));
        continue;
      }
      si = v["value"].get<double>() * *f;
    } else {
      ck.error(vp, "a number (SI) or {\"value\", \"unit\"}", show(v));
      continue;
    }
    s.values.push_back({k, si});
  }
}

void parse_observation(Checker& ck, const json& row, const std::string& ptr, CalibrationSpec& spec) {
  if (!row.is_object()) {
    ck.error(ptr, "an observation object {specimen, quantity, value, unit, sigma, ...}", show(row));
    return;
  }
  ck.keys(row, ptr, {"specimen", "material", "where", "quantity", "value", "unit", "sigma", "sigma_rel", "at", "note"},
          "an observation");
  Observation o;
  o.pointer = ptr;
  parse_selector(ck, row, ptr, o.select);
  const std::string qn = ck.string(row, "quantity", ptr, "");
  const auto q = quantity_of(qn);
  if (!q) {
    std::string found = row.contains("quantity") ? show(row["quantity"]) : "nothing";
    if (const auto n = studies::nearest(qn, quantity_names()); !n.empty() && row.contains("quantity"))
      found += " (did you mean \"" + n + "\"?)";
    std::string list;
    for (const auto& n : quantity_names()) list += (list.empty() ? "" : ", ") + n;
    ck.error(ptr + "/quantity", "one of " + list, found);
    return;
  }
  o.quantity = *q;
  o.unit = ck.string(row, "unit", ptr, "");
  if (!o.unit.empty()) {
    const bool ok = *q == Quantity::compliance ? compliance_factor(o.unit).has_value()
                                               : studies::unit_factor(info(*q).dim, o.unit).has_value();
    if (!ok) {
      std::string list;
      if (*q == Quantity::compliance)
        list = "m/N, mm/N, um/N, nm/N, ...";
      else
        for (const auto& u : studies::known_units(info(*q).dim)) list += (list.empty() ? "" : ", ") + u;
      ck.error(
          ptr + "/unit",
          std::string("a unit of ") + info(*q).name + " (" + (list.empty() ? "none: it is dimensionless" : list) + ")",
          show(row["unit"]));
      return;
    }
  }
  const auto value = observed_si(ck, row, "value", *q, ptr, o.unit);
  if (!row.contains("value")) ck.error(ptr + "/value", "the observed value", "nothing");
  if (value) {
    o.value = *value;
    if (info(*q).positive && !(o.value > 0.0))
      ck.error(ptr + "/value", std::string("a positive ") + info(*q).name, show(row["value"]));
    if (spec.objective.residual == Residual::log && !(o.value > 0.0))
      ck.error(ptr + "/value", "a positive value (the residuals are logarithmic)", show(row["value"]));
  }
  if (row.contains("sigma") && row.contains("sigma_rel"))
    ck.error(ptr + "/sigma_rel", "either sigma or sigma_rel", "both");
  if (const auto s = observed_si(ck, row, "sigma", *q, ptr, o.unit)) {
    if (!(*s > 0.0)) ck.error(ptr + "/sigma", "a positive uncertainty", show(row["sigma"]));
    o.sigma = *s;
    o.has_sigma = true;
  } else if (const auto r = ck.number(row, "sigma_rel", ptr)) {
    if (!(*r > 0.0)) ck.error(ptr + "/sigma_rel", "a positive relative uncertainty", show(row["sigma_rel"]));
    o.sigma = *r;
    o.sigma_relative = o.has_sigma = true;
  }
  if (!o.has_sigma && spec.objective.residual == Residual::absolute && !row.contains("sigma") &&
      !row.contains("sigma_rel"))
    ck.error(ptr + "/sigma", "an uncertainty sigma or sigma_rel (the residuals are (model - data)/sigma)", "nothing");
  if (is_curve(*q)) {
    if (!row.contains("at"))
      ck.error(ptr + "/at", "the load-point displacement of this point of the curve", "nothing");
    else if (const auto at = quantity_si(ck, row["at"], Dimension::length, ptr + "/at")) {
      if (!(*at > 0.0)) ck.error(ptr + "/at", "a positive displacement", show(row["at"]));
      o.at = *at;
    }
  } else if (row.contains("at")) {
    ck.error(ptr + "/at", "no \"at\" (only load_displacement and r_curve are curves)", show(row["at"]));
  }
  spec.observations.push_back(o);
}

/// Splits one CSV line (no quoting beyond plain double quotes around a field).
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (char c : line) {
    if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted) {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r')
      cur += c;
  }
  out.push_back(cur);
  for (auto& f : out) {
    const auto b = f.find_first_not_of(" \t"), e = f.find_last_not_of(" \t");
    f = b == std::string::npos ? "" : f.substr(b, e - b + 1);
  }
  return out;
}

/// Rows of a CSV file as observation objects: columns specimen, material, quantity, value, unit, sigma,
/// sigma_rel, at (SI metres); a column named by a case pointer ("/specimen/width", SI) selects on it.
json csv_rows(const std::string& path, Checker& ck) {
  json rows = json::array();
  std::istringstream in;
  try {  // the 64 MiB cap and the wording of every reader
    in.str(studies::read_input_file(path, "a readable CSV file"));
  } catch (const studies::InputError& e) {
    const auto& d = e.diagnostics().front();
    ck.error("/reference/file", d.expected, "\"" + path + "\": " + d.found);
    return rows;
  }
  std::string line;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    const auto f = csv_fields(line);
    if (header.empty()) {
      header = f;
      continue;
    }
    if (f.size() != header.size())
      ck.error(path + ": data row " + std::to_string(rows.size() + 1),
               std::to_string(header.size()) + " fields, as the header has", std::to_string(f.size()) + " fields");
    json row = json::object();
    for (std::size_t i = 0; i < header.size() && i < f.size(); ++i) {
      if (f[i].empty()) continue;
      const std::string& h = header[i];
      const bool numeric = h == "value" || h == "sigma" || h == "sigma_rel" || h == "at" || (!h.empty() && h[0] == '/');
      json v = f[i];
      if (numeric) {
        char* end = nullptr;
        const double d = std::strtod(f[i].c_str(), &end);
        v = (end && *end == '\0') ? json(d) : json(f[i]);
      }
      if (!h.empty() && h[0] == '/')
        row["where"][h] = v;
      else
        row[h] = v;
    }
    rows.push_back(row);
  }
  return rows;
}

void parse_reference(Checker& ck, const json& doc, const std::string& dir, CalibrationSpec& spec) {
  if (!doc.contains("reference")) {
    ck.error("/reference", "the reference observations (an array, or {\"file\": ...})", "nothing");
    return;
  }
  json rows = doc["reference"];
  std::string prefix = "/reference";
  spec.reference_source = "inline";
  if (rows.is_object()) {
    ck.keys(rows, "/reference", {"file"}, "a reference file entry");
    const std::string f = ck.string(rows, "file", "/reference", "");
    const std::string path = (fs::path(f).is_absolute() ? fs::path(f) : fs::path(dir) / f).string();
    spec.reference_source = path;
    if (fs::path(f).extension() == ".csv") {
      rows = csv_rows(path, ck);
      prefix = path + ": data row";
    } else {
      try {
        rows = read_json_file(path);
      } catch (const InputError& e) {
        for (const auto& d : e.diagnostics()) ck.error("/reference/file", d.expected, d.file + ": " + d.found);
        return;
      }
      prefix = path + ":";
    }
  }
  if (!rows.is_array() || rows.empty()) {
    ck.error("/reference", "a non-empty array of observations", show(rows));
    return;
  }
  for (std::size_t k = 0; k < rows.size(); ++k)
    parse_observation(ck, rows[k],
                      prefix == "/reference" ? "/reference/" + std::to_string(k) : prefix + " " + std::to_string(k + 1),
                      spec);
  json canonical = json::array();
  for (const auto& o : spec.observations)
    canonical.push_back({quantity_name(o.quantity), o.select.text(), o.value, o.sigma, o.sigma_relative, o.at});
  spec.reference_hash = studies::hash_hex(canonical.dump());
}

// ------------------------------------------------------------------------------- objective, optimiser

void parse_objective(Checker& ck, const json& doc, CalibrationSpec& spec) {
  if (!doc.contains("objective")) return;
  const auto& o = doc["objective"];
  if (!o.is_object()) return ck.error("/objective", "an object", show(o));
  ck.keys(o, "/objective", {"residual", "loss", "loss_scale"}, "the objective");
  spec.objective.residual = ck.choice<Residual>(
      o, "residual", "/objective",
      {{"absolute", Residual::absolute}, {"relative", Residual::relative}, {"log", Residual::log}}, Residual::absolute);
  spec.objective.loss =
      ck.choice<Loss>(o, "loss", "/objective",
                      {{"linear", Loss::linear}, {"huber", Loss::huber}, {"soft_l1", Loss::soft_l1}}, Loss::linear);
  if (const auto s = ck.number(o, "loss_scale", "/objective")) {
    if (!(*s > 0.0)) ck.error("/objective/loss_scale", "a positive scale", show(*s));
    spec.objective.loss_scale = *s;
  }
}

bool known_algorithm(const std::string& name) {
  return !name.empty() && static_cast<int>(nlopt_algorithm_from_string(name.c_str())) >= 0;
}

void parse_optimizer(Checker& ck, const json& doc, CalibrationSpec& spec) {
  if (!doc.contains("optimizer")) return;
  const auto& o = doc["optimizer"];
  if (!o.is_object()) return ck.error("/optimizer", "an object", show(o));
  ck.keys(o, "/optimizer",
          {"algorithm", "local_algorithm", "max_evaluations", "xtol_rel", "ftol_rel", "max_time", "multistart", "seed",
           "gradient_step", "failure_penalty"},
          "the optimizer");
  auto& s = spec.optimizer;
  for (const char* key : {"algorithm", "local_algorithm"}) {
    std::string& target = std::string(key) == "algorithm" ? s.algorithm : s.local_algorithm;
    target = ck.string(o, key, "/optimizer", target);
    if (!known_algorithm(target))
      ck.error(std::string("/optimizer/") + key,
               "an NLopt algorithm name (LN_BOBYQA, LN_NELDERMEAD, LN_SBPLX, LN_COBYLA, GN_DIRECT_L, GN_CRS2_LM, "
               "GN_ISRES, GN_MLSL_LDS, LD_LBFGS, LD_SLSQP, ...)",
               show(o[key]));
  }
  if (s.local_algorithm.size() > 1 && s.local_algorithm[1] == 'D' && !s.gradient_based())
    ck.error("/optimizer/local_algorithm",
             "a derivative-free local algorithm (LN_...) under a derivative-free global one", show(s.local_algorithm));
  auto count = [&](const char* key, int& target, int lo, int hi) {
    if (const auto v = ck.number(o, key, "/optimizer")) {
      if (*v != std::floor(*v) || *v < lo || *v > hi)
        ck.error(std::string("/optimizer/") + key,
                 "an integer from " + std::to_string(lo) + " to " + std::to_string(hi), show(o[key]));
      else
        target = static_cast<int>(*v);
    }
  };
  count("max_evaluations", s.max_evaluations, 1, 1000000);
  count("multistart", s.multistart, 1, 1000);
  int seed = static_cast<int>(s.seed);
  count("seed", seed, 0, 2147483647);
  s.seed = static_cast<unsigned>(seed);
  auto nonneg = [&](const char* key, double& target, bool positive) {
    if (const auto v = ck.number(o, key, "/optimizer")) {
      if (positive ? !(*v > 0.0) : !(*v >= 0.0))
        ck.error(std::string("/optimizer/") + key, positive ? "a positive number" : "a number >= 0", show(*v));
      target = *v;
    }
  };
  nonneg("xtol_rel", s.xtol_rel, false);
  nonneg("ftol_rel", s.ftol_rel, false);
  nonneg("max_time", s.max_time, false);
  nonneg("gradient_step", s.gradient_step, true);
  nonneg("failure_penalty", s.failure_penalty, true);
  if (s.gradient_step >= 0.5)
    ck.error("/optimizer/gradient_step", "a step below 0.5 (a fraction of the unit box)", show(s.gradient_step));
  if (s.max_evaluations < s.multistart)
    ck.error("/optimizer/max_evaluations", "at least one evaluation per start (" + std::to_string(s.multistart) + ")",
             std::to_string(s.max_evaluations));
}

void parse_uncertainty(Checker& ck, const json& doc, CalibrationSpec& spec) {
  if (!doc.contains("uncertainty")) return;
  const auto& u = doc["uncertainty"];
  if (!u.is_object()) return ck.error("/uncertainty", "an object", show(u));
  ck.keys(u, "/uncertainty", {"enabled", "step", "profiles", "profile_points"}, "the uncertainty analysis");
  auto flag = [&](const char* key, bool& target) {
    if (!u.contains(key)) return;
    if (!u[key].is_boolean())
      ck.error(std::string("/uncertainty/") + key, "true or false", show(u[key]));
    else
      target = u[key].get<bool>();
  };
  flag("enabled", spec.uncertainty.enabled);
  flag("profiles", spec.uncertainty.profiles);
  if (const auto s = ck.number(u, "step", "/uncertainty")) {
    if (!(*s > 0.0 && *s < 0.25)) ck.error("/uncertainty/step", "a step in (0, 0.25) of the unit box", show(*s));
    spec.uncertainty.step = *s;
  }
  if (const auto n = ck.number(u, "profile_points", "/uncertainty")) {
    if (*n != std::floor(*n) || *n < 3 || *n > 101)
      ck.error("/uncertainty/profile_points", "an integer from 3 to 101", show(*n));
    else
      spec.uncertainty.profile_points = static_cast<int>(*n);
  }
}

// ------------------------------------------------------------------------------------------------ base

json read_base(Checker& ck, const json& doc, const std::string& dir, CalibrationSpec& spec) {
  const auto& b = doc["base"];
  if (b.is_object()) return b;
  if (!b.is_string()) {
    ck.error("/base", "a campaign manifest: a path (relative to this file) or an inline object", show(b));
    return json();
  }
  const std::string f = b.get<std::string>();
  spec.base_file = (fs::path(f).is_absolute() ? fs::path(f) : fs::path(dir) / f).lexically_normal().string();
  try {
    return read_json_file(spec.base_file);
  } catch (const InputError& e) {
    for (const auto& d : e.diagnostics()) ck.error("/base", "a readable campaign manifest", d.file + ": " + d.found);
  }
  return json();
}

/// A problem of the base manifest with the parameters written in: named at the parameter that wrote the
/// value (its unit, or the bound that was set) when its pointer leads there, else as the manifest's own.
void report_against_parameter(Checker& ck, const CalibrationSpec& spec, const Diagnostic& d, const std::string& which) {
  for (std::size_t i = 0; i < spec.parameters.size(); ++i)
    for (const auto& ptr : spec.parameters[i].pointers)
      if (d.pointer == ptr || d.pointer.rfind(ptr + "/", 0) == 0) {
        const bool unit = d.pointer.size() > 5 && d.pointer.compare(d.pointer.size() - 5, 5, "/unit") == 0;
        ck.error(
            "/parameters/" + std::to_string(i) + "/" + (unit ? "unit" : which), d.expected,
            d.found + " (the base manifest's " + d.pointer + " with the parameter's " + which + " value written in)");
        return;
      }
  // A problem of the base itself: named by the file that holds it and the JSON path there (an inline
  // base lies under /base of the calibration file).
  Diagnostic out = d;
  if (spec.base_file.empty()) {
    out.file = ck.file;
    out.pointer = "/base" + d.pointer;
  } else {
    out.file = spec.base_file;
  }
  out.found += (out.found.empty() ? "" : " ") + ("(with the parameters at their " + which + " values)");
  ck.diags.push_back(out);
}

/// The base manifest at the parameters' lower bounds, upper bounds and start must each be a valid
/// manifest; its problems are reported against the parameter that was set.
void check_manifest_at(Checker& ck, const CalibrationSpec& spec) {
  const std::string base_name = spec.base_file.empty() ? ck.file : spec.base_file;
  for (const char* which : {"start", "lower", "upper"}) {
    std::vector<double> v;
    for (const auto& p : spec.parameters)
      v.push_back(std::string(which) == "start" ? p.start : (std::string(which) == "lower" ? p.lower : p.upper));
    try {
      studies::parse_manifest(manifest_at(spec, v).dump(), base_name);
    } catch (const InputError& e) {
      for (const auto& d : e.diagnostics()) report_against_parameter(ck, spec, d, which);
      return;
    }
  }
}

}  // namespace

json manifest_at(const CalibrationSpec& spec, const std::vector<double>& values) {
  json m = spec.base;
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const auto& p = spec.parameters[i];
    const json v = p.unit.empty() ? json(values[i]) : json{{"value", values[i]}, {"unit", p.unit}};
    for (const auto& ptr : p.pointers) m[json::json_pointer(ptr)] = v;
  }
  return m;
}

CalibrationSpec parse_calibration(const json& doc, const std::string& file, const std::string& dir) {
  Checker ck{file, {}};
  CalibrationSpec spec;
  spec.file = file;
  if (!doc.is_object())
    throw InputError({{file, "", "a calibration object {name, base, parameters, reference, ...}", show(doc)}});
  spec.canonical = doc;
  spec.hash = studies::hash_hex(doc.dump());
  ck.keys(doc, "", {"name", "description", "base", "parameters", "reference", "objective", "optimizer", "uncertainty"},
          "a calibration file");
  spec.name = ck.string(doc, "name", "", fs::path(file).stem().string());
  spec.description = ck.string(doc, "description", "", "");
  if (!doc.contains("base"))
    ck.error("/base", "the base campaign manifest (a path or an inline object)", "nothing");
  else
    spec.base = read_base(ck, doc, dir, spec);
  parse_objective(ck, doc, spec);
  parse_optimizer(ck, doc, spec);
  parse_uncertainty(ck, doc, spec);
  if (!doc.contains("parameters") || !doc["parameters"].is_array() || doc["parameters"].empty())
    ck.error("/parameters", "a non-empty array of parameters",
             doc.contains("parameters") ? show(doc["parameters"]) : "nothing");
  else
    for (std::size_t i = 0; i < doc["parameters"].size(); ++i) {
      const auto& p = doc["parameters"][i];
      const std::string ptr = "/parameters/" + std::to_string(i);
      if (!p.is_object())
        ck.error(ptr, "a parameter object {name, pointers, lower, upper, ...}", show(p));
      else
        parse_parameter(ck, p, ptr, spec.base, spec);
    }
  parse_reference(ck, doc, dir, spec);
  if (ck.diags.empty()) check_manifest_at(ck, spec);
  if (!ck.diags.empty()) throw InputError(ck.diags);
  return spec;
}

CalibrationSpec load_calibration(const std::string& path) {
  const json doc = read_json_file(path);
  return parse_calibration(doc, path, fs::path(path).parent_path().string());
}

}  // namespace toughness::calibration
