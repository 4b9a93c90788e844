#include "campaign/manifest.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

#include "analysis/brick_case.hpp"
#include "analysis/fracture.hpp"
#include "analysis/specimen_spec.hpp"
#include "analysis/standard_spec.hpp"
#include "input/json_values.hpp"
#include "input/schema.hpp"
#include "input/units.hpp"
#include "specimens/sph_grid.hpp"

namespace toughness::studies {

namespace {

using namespace fields;

// ---------------------------------------------------------------------------------------------- schema

const Schema& brick_schema() {
  static const Schema s = [] {
    Schema m{"brick", {}, {}};
    m.fields.push_back(positive("length", Dimension::length));
    m.fields.push_back(positive("thickness", Dimension::length));
    m.fields.push_back(positive("youngs_modulus", Dimension::pressure, false));
    m.fields.push_back(fraction("poisson_ratio", 0.0, 0.5, false, true, false, 0.25));
    Field seg = fraction("segments", 1, 64, false, false, false, 1);
    seg.kind = Kind::integer;
    seg.choices = {"auto"};  // or graded elastic bricks
    m.fields.push_back(seg);
    return m;
  }();
  return s;
}
const Schema& law_schema() {
  static const Schema s = [] {
    Schema m{"mortar law", {}, {}};
    Field type = text("type", false, enum_names<LawType>(), name_of(LawSpec{}.type));
    m.fields.push_back(type);
    m.fields.push_back(positive("strength", Dimension::pressure, false));
    m.fields.push_back(positive("work_of_fracture", Dimension::energy_per_area, false));
    m.fields.push_back(positive("shear_yield_stress", Dimension::pressure, false));
    m.fields.push_back(positive("failure_strain", Dimension::dimensionless, false));
    m.fields.push_back(positive("tensile_strength", Dimension::pressure, false));
    return m;
  }();
  return s;
}
const Schema& mortar_schema() {
  static const Schema s = [] {
    Schema m{"mortar", {}, {}};
    m.fields.push_back(positive("youngs_modulus", Dimension::pressure));
    m.fields.push_back(fraction("poisson_ratio", 0.0, 0.5, false, true, true));
    m.fields.push_back(positive("bed_thickness", Dimension::length));
    Field head = positive("head_thickness", Dimension::length, false);
    head.default_from = "bed_thickness";
    m.fields.push_back(head);
    Field law = object("law", &law_schema(), false);
    m.fields.push_back(law);
    return m;
  }();
  return s;
}
const Schema& pd_parameters_schema() {
  static const Schema s = [] {
    Schema m{"peridynamic material", {}, {}};
    m.fields.push_back(text("law", false, {"pmb"}, "pmb"));
    m.fields.push_back(positive("youngs_modulus", Dimension::pressure));
    m.fields.push_back(positive("critical_energy_release_rate", Dimension::energy_per_area, false));
    m.fields.push_back(positive("grid_spacing", Dimension::length));
    const specimens::PdGridOptions d;  // the defaults' one home (peridynamics::GridSpec)
    m.fields.push_back(fraction("horizon_factor", 1.0, 20.0, false, false, false, d.horizon_factor));
    m.fields.push_back(text("plane", false, {"strain", "stress"}, "strain"));
    m.fields.push_back(
        text("partial_volume", false, enum_names<peridynamics::PartialVolume>(), name_of(d.partial_volume)));
    return m;
  }();
  return s;
}
const Schema& sph_parameters_schema() {
  static const Schema s = [] {
    using sp = specimens::SphOptions;  // the SPH solid's defaults and ranges' one home
    const sp d;
    Schema m{"SPH material", {}, {}};
    m.fields.push_back(positive("youngs_modulus", Dimension::pressure));
    m.fields.push_back(fraction("poisson_ratio", -1.0, 0.5, true, true, false, d.poisson_ratio));
    m.fields.push_back(positive("grid_spacing", Dimension::length));
    m.fields.push_back(
        fraction("smoothing_factor", sp::kMinSmoothing, sp::kMaxSmoothing, false, false, false, d.smoothing_factor));
    m.fields.push_back(fraction("hourglass", 0.0, sp::kMaxHourglass, false, false, false, d.hourglass));
    m.fields.push_back(text("plane", false, {"strain", "stress"}, "strain"));
    // the cohesive pairs across the ligament (both or neither: studies/analysis/pd_case.cpp)
    m.fields.push_back(positive("critical_energy_release_rate", Dimension::energy_per_area, false));
    m.fields.push_back(positive("cohesive_strength", Dimension::pressure, false));
    return m;
  }();
  return s;
}
/// A homogeneous solid discretised by SPH particles on the same grids (pd_case.hpp).
const Schema& sph_material_schema() {
  static const Schema s{
      "SPH material", {name_field(), text("model", true, {"sph"}), object("sph", &sph_parameters_schema(), true)}, {}};
  return s;
}
/// A homogeneous solid discretised by peridynamics (pd_case.hpp) instead of bricks and mortar.
const Schema& pd_material_schema() {
  static const Schema s{
      "peridynamic material",
      {name_field(), text("model", true, {"peridynamics"}), object("peridynamics", &pd_parameters_schema(), true)},
      {}};
  return s;
}
const Schema& material_schema() {
  static const Schema s{
      "material",
      {name_field(), text("model", false, {"brick_mortar", "peridynamics", "sph"}),
       object("brick", &brick_schema(), true), object("mortar", &mortar_schema(), true),
       fraction("overlap", 0.0, 1.0, true, true, false, 0.5), text("plane", false, {"strain", "stress"}, "strain")},
      {}};
  return s;
}
/// The standard types (specimens::standard_types()), then dcb.
const std::vector<std::string>& specimen_types() {
  static const std::vector<std::string> t = [] {
    std::vector<std::string> names;
    for (const auto& i : specimens::standard_types()) names.push_back(i.name);
    names.push_back(kDcbType);
    return names;
  }();
  return t;
}
/// "a specimen type (sent, senb, ..., dcb)"
std::string specimen_type_choices() {
  std::string s = "a specimen type (";
  for (const auto& t : specimen_types()) s += (t == specimen_types().front() ? "" : ", ") + t;
  return s + ")";
}
/// A standard specimen (specimens/standard.hpp): width, the crack as a length or a fraction of the width,
/// the brick orientation, and the type's own dimensions as its StandardTypeInfo names them.
Schema standard_schema(const specimens::StandardTypeInfo& info) {
  const std::string type = info.name;
  const bool kfield = info.type == specimens::StandardType::kfield;
  Schema m{type + " specimen", {}, {}};
  if (!kfield) m.exactly_one_of.push_back({"crack_length", "a_over_w"});
  Field t = text("type", true, specimen_types());
  t.sweepable = false;
  m.fields.push_back(name_field());
  m.fields.push_back(t);
  m.fields.push_back(positive("width", Dimension::length));
  if (info.height_required) m.fields.push_back(positive(info.height_key, Dimension::length));
  if (info.type == specimens::StandardType::sent) {
    Field g = text("grips", false, {"clamped", "pinned"}, "clamped");
    g.sweepable = false;
    m.fields.push_back(g);
  }
  if (info.bend_beam) {
    m.fields.push_back(positive("span", Dimension::length, false));
    if (info.inner_span) m.fields.push_back(positive("inner_span", Dimension::length, false));
    m.fields.push_back(positive(info.height_key, Dimension::length, false));
  }
  m.fields.push_back(positive("thickness", Dimension::length, false, specimens::StandardParameters{}.thickness));
  m.fields.push_back(positive("crack_length", Dimension::length, false));
  m.fields.push_back(fraction("a_over_w", 0.0, 1.0, true, true, false));
  m.fields.push_back(quantity("orientation", Dimension::angle, false, -kInf, false, 0.0));
  if (kfield) {
    m.fields.push_back(quantity("phase_angle", Dimension::angle, false, -kInf, false, 0.0));
    m.fields.push_back(positive("stress_intensity", Dimension::stress_intensity, false, kDefaultStressIntensity));
  }
  return m;
}
const Schema& sent_schema() {
  static const Schema s = standard_schema(specimens::standard_type_info(specimens::StandardType::sent));
  return s;
}
const Schema* schema_of_type(const std::string& type) {
  static const std::map<std::string, Schema> all = [] {
    std::map<std::string, Schema> m;
    for (const auto& i : specimens::standard_types()) m.emplace(i.name, standard_schema(i));
    return m;
  }();
  const auto it = all.find(type);
  return it == all.end() ? nullptr : &it->second;
}
const Schema& dcb_schema() {
  static const Schema s = [] {
    Schema m{"DCB specimen", {}, {{"crack_length", "a_over_h"}}};
    Field type = text("type", true, specimen_types());
    type.sweepable = false;
    m.fields.push_back(name_field());
    m.fields.push_back(type);
    m.fields.push_back(positive("length", Dimension::length));
    m.fields.push_back(positive("arm_height", Dimension::length));
    m.fields.push_back(positive("thickness", Dimension::length, false, specimens::DcbParameters{}.thickness));
    m.fields.push_back(positive("crack_length", Dimension::length, false));
    m.fields.push_back(positive("a_over_h", Dimension::dimensionless, false));
    return m;
  }();
  return s;
}
const Schema& loading_schema() {
  static const Schema s{"loading", {positive("opening", Dimension::length)}, {}};
  return s;
}
const Schema& solver_schema() {
  static const Schema s = [] {
    Schema m{"solver", {}, {}};
    const SolverSpec d;  // the defaults' one home (analysis/brick_case.hpp)
    m.fields.push_back(text("type", false, enum_names<SolverType>(), name_of(d.type)));
    Field gp = fraction("gauss_points", 1, 5, false, false, false, d.gauss_points);
    gp.kind = Kind::integer;
    m.fields.push_back(gp);
    m.fields.push_back(text("stop", false, enum_names<StopRule>(), name_of(d.stop)));
    m.fields.push_back(text("tangent", false, enum_names<brick_mortar::Tangent>(), name_of(d.tangent)));
    m.fields.push_back(text("initiation", false, enum_names<Initiation>(), name_of(d.initiation)));
    m.fields.push_back(positive("crack_advance", Dimension::length, false));
    m.fields.push_back(fraction("force_tolerance", 0.0, 1.0, true, true, false, d.force_tolerance));
    m.fields.push_back(fraction("initial_increment", 0.0, 1.0, true, false, false, d.initial_increment));
    m.fields.push_back(fraction("max_increment", 0.0, 1.0, true, false, false, d.max_increment));
    // (no default here: it depends on the solver type, SolverSpec::default_max_iterations)
    Field it = fraction("max_iterations", 1, 1e9, false, false, false);
    it.kind = Kind::integer;
    m.fields.push_back(it);
    // (no default value: a case that does not name a device keeps the parameters, and the hash, it had)
    m.fields.push_back(text("device", false, enum_names<ComputeDevice>()));
    return m;
  }();
  return s;
}
const Schema& output_schema() {
  static const Schema s = [] {
    Schema m{"output", {}, {}};
    Field f;
    f.key = "store_fields";
    f.kind = Kind::boolean;
    f.default_value = true;
    f.sweepable = false;
    m.fields.push_back(f);
    Field w = positive("field_window", Dimension::length, false);
    w.sweepable = false;
    m.fields.push_back(w);
    return m;
  }();
  return s;
}
const Schema& campaign_schema() {
  static const Schema s{"campaign", {name_field(), text("description", false)}, {}};
  return s;
}
const std::vector<std::string>& top_keys() {
  static const std::vector<std::string> k{"campaign", "materials", "specimens", "loading", "solver", "output"};
  return k;
}

// ----------------------------------------------------------------------------------------- validation

std::string escape_key(const std::string& k) { return escape_pointer_key(k); }
std::string show(const json& v) { return show_json(v); }

/// 64-bit FNV-1a of `text`, continuing from `h`.
std::uint64_t fnv1a(std::string_view text, std::uint64_t h = 14695981039346656037ull) {
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;  // FNV prime
  }
  return h;
}

/// h as 16 hex digits.
std::string hex(std::uint64_t h) {
  static const char* digits = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) out[static_cast<std::size_t>(i)] = digits[h & 15u];
  return out;
}

/// The hash of the model version line that every case hash starts from.
std::uint64_t case_hash_seed() {
  static const std::uint64_t version = fnv1a(std::string(kModelVersion) + "\n");
  return version;
}

/// Hash of the model version and the canonical resolved parameters: the case id's 64 bits.
std::uint64_t case_hash(const json& parameters) { return fnv1a(parameters.dump(), case_hash_seed()); }

/// "material / specimen  key=value ...", the swept values in key order.
std::string case_label(const json& parameters, const json& swept) {
  std::string s = parameters["material"].value("name", "?") + " / " + parameters["specimen"].value("name", "?");
  for (const auto& [k, v] : swept.items()) {
    auto key = k.substr(k.rfind('/') + 1);
    s += "  " + key + "=" + (v.is_number_float() ? number_text(v.get<double>()) : v.dump());
  }
  return s;
}

struct SweepDim {
  std::string case_pointer;
  std::string source;  ///< manifest pointer of the sweep object
  std::vector<json> values;
  std::vector<std::string> item_sources;
  std::string zip;
};

struct Link {  ///< default_from: target takes the value of source after sweeps are substituted
  std::string target, source;
};

struct Template {
  json value = json::object();
  std::vector<SweepDim> sweeps;
  std::vector<Link> links;
  std::map<std::string, std::string> sources;
};

/// The schema validator with the manifest's own values: sweeps and ranges (one value per case), and
/// default_from links resolved after the sweeps are substituted. `t` collects them with the manifest
/// pointer of every case value; case pointers are the manifest pointers below `ptr`, under `case_ptr`.
class Validator : public SchemaValidator {
 public:
  using SchemaValidator::SchemaValidator;

  void object(const json& in, const Schema& s, const std::string& ptr, const std::string& case_ptr, json& out,
              Template& t) {
    t_ = &t;
    root_ = ptr;
    case_root_ = case_ptr;
    SchemaValidator::object(in, s, ptr, out);
    t_ = nullptr;
  }

  bool is_sweep(const json& v) const { return v.is_object() && (v.contains("sweep") || v.contains("range")); }

  void sweep(const json& v, const Field& f, const std::string& ptr, const std::string& case_ptr, Template& t) {
    if (!f.sweepable) return error(ptr, "a single value (\"" + f.key + "\" cannot be swept)", show(v));
    SweepDim dim;
    dim.case_pointer = case_ptr;
    dim.source = ptr;
    bool ok = true;
    for (const auto& [k, _] : v.items()) {
      if (k != "sweep" && k != "range" && k != "zip") {
        std::string found = "key \"" + k + "\"";
        if (const auto n = nearest(k, {"sweep", "range", "zip"}); !n.empty()) found += " (did you mean \"" + n + "\"?)";
        error(ptr + "/" + escape_key(k), "only \"sweep\" or \"range\", and \"zip\"", found);
        ok = false;
      }
    }
    if (v.contains("sweep") && v.contains("range")) {
      error(ptr, "either \"sweep\" or \"range\", not both", show(v));
      return;
    }
    if (v.contains("zip")) {
      if (!v["zip"].is_string() || v["zip"].get<std::string>().empty())
        error(ptr + "/zip", "a non-empty group name", show(v["zip"])), ok = false;
      else
        dim.zip = v["zip"].get<std::string>();
    }
    if (v.contains("sweep"))
      ok = sweep_list(v["sweep"], f, ptr, dim) && ok;
    else
      ok = sweep_range(v["range"], f, ptr + "/range", dim) && ok;
    if (ok) t.sweeps.push_back(std::move(dim));
  }

  /// The values of a "sweep" list into dim; false when one is refused.
  bool sweep_list(const json& items, const Field& f, const std::string& ptr, SweepDim& dim) {
    bool ok = true;
    if (!items.is_array()) return error(ptr + "/sweep", "an array of values", show(items)), false;
    if (items.empty()) return error(ptr + "/sweep", "at least one value", "an empty array"), false;
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string ip = ptr + "/sweep/" + std::to_string(i);
      if (is_sweep(items[i])) {
        error(ip, "a value (sweeps do not nest)", show(items[i]));
        ok = false;
        continue;
      }
      json x = scalar(items[i], f, ip);
      if (x.is_null()) ok = false;
      dim.values.push_back(x);
      dim.item_sources.push_back(ip);
    }
    return ok;
  }

  /// The values of a "range" {start, stop, num, unit, spacing} into dim; false when it is refused.
  bool sweep_range(const json& r, const Field& f, const std::string& rp, SweepDim& dim) {
    bool ok = true;
    if (!r.is_object()) return error(rp, "an object {\"start\", \"stop\", \"num\"}", show(r)), false;
    if (f.kind != Kind::number)
      return error(rp, "a \"sweep\" list (a range needs a real-valued parameter)", show(r)), false;
    for (const auto& [k, _] : r.items())
      if (k != "start" && k != "stop" && k != "num" && k != "unit" && k != "spacing") {
        std::string found = "key \"" + k + "\"";
        if (const auto n = nearest(k, {"start", "stop", "num", "unit", "spacing"}); !n.empty())
          found += " (did you mean \"" + n + "\"?)";
        error(rp + "/" + escape_key(k), "only \"start\", \"stop\", \"num\", \"unit\", \"spacing\"", found);
        ok = false;
      }
    double factor = 1.0;
    if (r.contains("unit")) {
      const auto u = r["unit"].is_string() ? unit_factor(f.dim, r["unit"].get<std::string>()) : std::nullopt;
      if (!u) return error(rp + "/unit", "a unit of " + dimension_phrase(f.dim).substr(2), show(r["unit"])), false;
      factor = *u;
    }
    auto num_field = [&](const char* k) -> std::optional<double> {
      if (!r.contains(k)) return error(rp + "/" + k, "a number", "nothing"), std::nullopt;
      if (!r[k].is_number() || !std::isfinite(r[k].get<double>()))
        return error(rp + "/" + k, "a finite number", show(r[k])), std::nullopt;
      return r[k].get<double>();
    };
    const auto start = num_field("start"), stop = num_field("stop"), num = num_field("num");
    if (!start || !stop || !num) return false;
    if (*num < 1 || std::floor(*num) != *num || *num > static_cast<double>(kMaxRangeValues))
      return error(rp + "/num", "a positive integer of at most " + std::to_string(kMaxRangeValues), show(r["num"])),
             false;
    bool log = false;
    if (r.contains("spacing")) {
      if (r["spacing"] == "log")
        log = true;
      else if (r["spacing"] != "linear")
        return error(rp + "/spacing", "\"linear\" or \"log\"", show(r["spacing"])), false;
    }
    if (log && (*start <= 0.0 || *stop <= 0.0))
      return error(rp, "positive start and stop for log spacing", show(r)), false;
    const auto n = static_cast<std::size_t>(*num);
    for (std::size_t i = 0; i < n; ++i) {
      const double u = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
      const double x =
          log ? std::exp(std::log(*start) + u * (std::log(*stop) - std::log(*start))) : *start + u * (*stop - *start);
      json val = scalar(json(x * factor), f, rp + " (value " + std::to_string(i) + ")");
      if (val.is_null()) ok = false;
      dim.values.push_back(val);
      dim.item_sources.push_back(rp + "/" + std::to_string(i));
    }
    return ok;
  }

 protected:
  void absent(const Field& f, const std::string& fp, json& out) override {
    const std::string cp = case_pointer(fp);
    if (!f.required && f.default_value.is_null() && !f.default_from.empty()) {
      t_->links.push_back({cp, cp.substr(0, cp.rfind('/') + 1) + escape_key(f.default_from)});
      return;
    }
    SchemaValidator::absent(f, fp, out);
    if (!f.required && !f.default_value.is_null()) t_->sources[cp] = fp + " (default)";
  }
  void present(const json& v, const Field& f, const std::string& fp, json& out) override {
    const std::string cp = case_pointer(fp);
    if (is_sweep(v)) {
      out[f.key] = nullptr;  // filled at expansion
      sweep(v, f, fp, cp, *t_);
      return;
    }
    SchemaValidator::present(v, f, fp, out);
    t_->sources[cp] = fp;
  }

 private:
  std::string case_pointer(const std::string& fp) const { return case_root_ + fp.substr(root_.size()); }
  Template* t_ = nullptr;
  std::string root_, case_root_;
};

/// a * b, or SIZE_MAX when it overflows.
std::size_t saturating_product(std::size_t a, std::size_t b) { return a != 0 && b > SIZE_MAX / a ? SIZE_MAX : a * b; }

/// Cases of one material x specimen pair: the product of its sweep dimensions, a zip group counting once.
std::size_t count_combination(const std::vector<const std::vector<SweepDim>*>& parts) {
  std::size_t n = 1;
  std::set<std::string> zips;
  for (const auto* sweeps : parts)
    for (const auto& s : *sweeps)
      if (s.zip.empty() || zips.insert(s.zip).second) n = saturating_product(n, s.values.size());
  return n;
}

/// How many cases the expansion will make, counted without making them (saturating at SIZE_MAX).
std::size_t count_cases(const std::vector<Template>& materials, const std::vector<Template>& specimens,
                        const std::vector<const Template*>& shared) {
  std::size_t total = 0;
  for (const auto& mat : materials)
    for (const auto& spe : specimens) {
      std::vector<const std::vector<SweepDim>*> parts{&mat.sweeps, &spe.sweeps};
      for (const Template* t : shared) parts.push_back(&t->sweeps);
      const std::size_t n = count_combination(parts);
      total = total > SIZE_MAX - n ? SIZE_MAX : total + n;
    }
  return total;
}

std::string line_col(const std::string& text, std::size_t byte) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n')
      ++line, col = 1;
    else
      ++col;
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

/// `t` with every pointer under `root` ("/material", "/specimen").
Template prefix(Template t, const std::string& root) {
  Template o;
  o.value = json::object();
  o.value[root.substr(1)] = t.value;
  for (auto& s : t.sweeps) s.case_pointer = root + s.case_pointer, o.sweeps.push_back(s);
  for (auto& l : t.links) o.links.push_back({root + l.target, root + l.source});
  for (auto& [k, v] : t.sources) o.sources[root + k] = v;
  return o;
}

/// One material x specimen pair being expanded. The parameters are one working tree whose swept and
/// linked values are overwritten for each case, so counting and checking a case copies no tree.
class Combo {
 public:
  Combo(const std::vector<Template>& parts, Validator& val, Manifest& m);

  json params;  ///< the current case's parameters

  void apply();  ///< writes the current position's values into params
  bool next();   ///< advances to the next case; false after the last
  /// case_hash(params), from the dump's fixed pieces and the current values' dumps.
  std::uint64_t hash() const;
  /// Manifest pointer of case pointer `cp` in the current case ("" when it has none).
  std::string source(const std::string& cp) const;
  json swept() const;  ///< {case pointer: value} of the parameters that vary

 private:
  std::vector<SweepDim> sweeps_;
  std::vector<json::json_pointer> sweep_ptr_;   // parallel to sweeps_
  std::vector<std::size_t> sweep_dim_;          // parallel to sweeps_: its dimension
  std::vector<std::vector<std::size_t>> dims_;  // sweeps of each dimension (a zip group is one)
  std::vector<std::size_t> idx_;                // current position in each dimension
  std::vector<Link> links_;
  std::vector<std::pair<json::json_pointer, json::json_pointer>> link_ptr_;
  std::map<std::string, std::string> sources_;  // fixed values
  // params.dump() is pieces_[0] + dump(slot 0) + pieces_[1] + ... : slot_ptr_ in dump order, each a swept
  // or linked value; hash_head_ is the hash up to the first slot. Empty pieces_: hash the whole dump.
  std::vector<std::string> pieces_;
  std::vector<json::json_pointer> slot_ptr_;
  std::uint64_t hash_head_ = 0;
  void split_dump();
};

Combo::Combo(const std::vector<Template>& parts, Validator& val, Manifest& m) {
  params = json::object();
  for (const Template& part : parts) {
    for (auto& [k, v] : part.value.items()) params[k] = v;
    for (auto& s : part.sweeps) sweeps_.push_back(s);
    for (auto& l : part.links) links_.push_back(l);
    for (auto& [k, v] : part.sources) sources_[k] = v;
  }
  std::map<std::string, std::size_t> zip_dim;
  for (std::size_t i = 0; i < sweeps_.size(); ++i) {
    const SweepDim& s = sweeps_[i];
    sweep_ptr_.emplace_back(s.case_pointer);
    if (!s.zip.empty() && zip_dim.count(s.zip)) {
      auto& d = dims_[zip_dim[s.zip]];
      const SweepDim& first = sweeps_[d.front()];
      if (first.values.size() != s.values.size())
        val.error(s.source,
                  "as many values as the other sweeps of zip group \"" + s.zip + "\" (" +
                      std::to_string(first.values.size()) + ", as " + first.source + ")",
                  std::to_string(s.values.size()) + " values");
      d.push_back(i);
    } else {
      if (!s.zip.empty()) zip_dim[s.zip] = dims_.size();
      dims_.push_back({i});
    }
    sweep_dim_.push_back(zip_dim.count(s.zip) ? zip_dim[s.zip] : dims_.size() - 1);
    if (s.values.size() > 1 &&
        std::find(m.swept_parameters.begin(), m.swept_parameters.end(), s.case_pointer) == m.swept_parameters.end())
      m.swept_parameters.push_back(s.case_pointer);
  }
  for (const auto& l : links_) link_ptr_.emplace_back(json::json_pointer(l.target), json::json_pointer(l.source));
  idx_.assign(dims_.size(), 0);
  split_dump();
}

void Combo::split_dump() {
  // mark each slot with a string that the dump escapes to a text no other value can produce alone
  std::vector<json::json_pointer> slots = sweep_ptr_;
  for (const auto& l : link_ptr_) slots.push_back(l.first);
  json marked = params;
  const auto mark = [](std::size_t k) { return "\x01slot " + std::to_string(k) + "\x01"; };
  for (std::size_t k = 0; k < slots.size(); ++k) marked[slots[k]] = mark(k);
  const std::string text = marked.dump();
  std::vector<std::pair<std::size_t, std::size_t>> at;  // (position, slot)
  for (std::size_t k = 0; k < slots.size(); ++k) {
    const std::string m = json(mark(k)).dump();
    const std::size_t p = text.find(m);
    if (p == std::string::npos || text.find(m, p + 1) != std::string::npos) return;  // a name holds a marker
    at.emplace_back(p, k);
  }
  std::sort(at.begin(), at.end());
  std::size_t from = 0;
  for (const auto& [p, k] : at) {
    pieces_.push_back(text.substr(from, p - from));
    slot_ptr_.push_back(slots[k]);
    from = p + json(mark(k)).dump().size();
  }
  pieces_.push_back(text.substr(from));
  hash_head_ = fnv1a(pieces_[0], case_hash_seed());
}

std::uint64_t Combo::hash() const {
  if (pieces_.empty()) return case_hash(params);
  std::uint64_t h = hash_head_;
  for (std::size_t j = 0; j < slot_ptr_.size(); ++j) {
    h = fnv1a(params[slot_ptr_[j]].dump(), h);
    h = fnv1a(pieces_[j + 1], h);
  }
  return h;
}

void Combo::apply() {
  for (std::size_t i = 0; i < sweeps_.size(); ++i) params[sweep_ptr_[i]] = sweeps_[i].values[idx_[sweep_dim_[i]]];
  for (const auto& [target, from] : link_ptr_) params[target] = params[from];
}

bool Combo::next() {  // odometer: the last dimension varies fastest
  for (std::size_t d = dims_.size(); d-- > 0;) {
    if (++idx_[d] < sweeps_[dims_[d].front()].values.size()) return true;
    idx_[d] = 0;
  }
  return false;
}

std::string Combo::source(const std::string& cp) const {
  for (std::size_t i = 0; i < sweeps_.size(); ++i)
    if (sweeps_[i].case_pointer == cp) return sweeps_[i].item_sources[idx_[sweep_dim_[i]]];
  for (const auto& l : links_)
    if (l.target == cp) {
      const std::string from = source(l.source);
      return from.empty() ? l.source : from + " (default)";
    }
  const auto it = sources_.find(cp);
  return it != sources_.end() ? it->second : "";
}

json Combo::swept() const {
  json out = json::object();
  for (std::size_t i = 0; i < sweeps_.size(); ++i)
    if (sweeps_[i].values.size() > 1) out[sweeps_[i].case_pointer] = sweeps_[i].values[idx_[sweep_dim_[i]]];
  return out;
}

/// Expands combinations into cases: checks each, collects warnings, refuses repeated cases, and keeps
/// the cases when asked (validation only counts them).
class Expansion {
 public:
  Expansion(Manifest& m, Validator& val, bool keep) : m_(m), val_(val), keep_(keep) {}
  void expand(Combo c);

 private:
  CaseSize check(const Combo& c, std::size_t index);
  Manifest& m_;
  Validator& val_;
  bool keep_;
  std::unordered_map<std::uint64_t, std::size_t> first_index_;  // case hash -> first case
  std::set<std::string> warned_;                                // manifest pointers warned about
};

void Expansion::expand(Combo c) {
  if (!val_.diags.empty()) return;
  do {
    c.apply();
    const std::size_t index = m_.case_count++;
    const std::uint64_t h = c.hash();
    const CaseSize size = check(c, index);
    if (auto [it, fresh] = first_index_.emplace(h, index); !fresh)
      val_.error("/specimens", "distinct cases",
                 "case " + std::to_string(index) + " (" + case_label(c.params, c.swept()) + ") repeats case " +
                     std::to_string(it->second));
    if (keep_) m_.cases.push_back({index, hex(h), c.params, c.swept(), expected_cost(c.params, size)});
  } while (c.next());
}

/// Reports the case's problems and warnings; returns its size (zero when it could not be sized).
CaseSize Expansion::check(const Combo& c, std::size_t index) {
  const auto where = [&] { return " (case " + std::to_string(index) + ": " + case_label(c.params, c.swept()) + ")"; };
  CaseSize size;
  for (const auto& p : check_case(c.params, &size)) {
    const std::string src = c.source(p.case_pointer);
    val_.error(src.empty() ? p.case_pointer : src, p.expected, p.found + where());
  }
  const auto given = [&](const std::string& cp) {
    const std::string src = c.source(cp);
    return !src.empty() && src.find("(default)") == std::string::npos;
  };
  if (size.bytes > m_.largest.bytes)
    m_.largest = {index, case_label(c.params, c.swept()), size.particles, size.bytes, size.unit};
  for (const auto& w : ignored_options(c.params, given)) {
    const std::string src = c.source(w.case_pointer);
    const std::string at = src.substr(0, src.find(" ("));  // (a sweep's item: the sweep's pointer)
    if (warned_.insert(at).second) m_.warnings.push_back(at + ": ignored: " + w.why + where());
  }
  return size;
}

/// Unknown top-level keys, each with the nearest known one suggested.
void check_top_keys(const json& doc, Validator& val) {
  for (const auto& [k, _] : doc.items()) {
    if (std::find(top_keys().begin(), top_keys().end(), k) != top_keys().end()) continue;
    std::string found = "unknown key \"" + k + "\"";
    if (const auto n = nearest(k, top_keys()); !n.empty()) found += " (did you mean \"" + n + "\"?)";
    val.error("/" + escape_key(k), "a top-level key (campaign, materials, specimens, loading, solver, output)", found);
  }
}

/// The campaign's name and description, and the output options (plain objects, no sweeps). A value the
/// validator refused is null here (its error is already collected): the default is kept.
void read_campaign_and_output(const json& doc, Validator& val, Manifest& m) {
  Template scratch;
  json campaign = json::object(), output = json::object();
  if (!doc.contains("campaign"))
    val.error("/campaign", "an object {\"name\": ...}", "nothing");
  else
    val.object(doc["campaign"], campaign_schema(), "/campaign", "/campaign", campaign, scratch);
  val.object(doc.value("output", json::object()), output_schema(), "/output", "/output", output, scratch);
  m.name = campaign.value("name", json("")).is_string() ? campaign.value("name", "") : "";
  m.description = campaign.contains("description") && campaign["description"].is_string()
                      ? campaign["description"].get<std::string>()
                      : "";
  // a value the validator refused is null here (its error is already collected): keep the default
  if (output.contains("store_fields") && output["store_fields"].is_boolean())
    m.output.store_fields = output["store_fields"].get<bool>();
  if (output.contains("field_window") && output["field_window"].is_number())
    m.output.field_window = output["field_window"].get<double>();
}

/// The entries of the array `key` (materials, specimens), each validated against the schema `pick`
/// chooses for it, with names unique within the array.
std::vector<Template> entries(const json& doc, Validator& val, const char* key,
                              const Schema* (*pick)(const json&, const std::string&, Validator&)) {
  std::vector<Template> out;
  const std::string ptr = std::string("/") + key;
  if (!doc.contains(key)) {
    val.error(ptr, std::string("an array of ") + key, "nothing");
    return out;
  }
  const json& arr = doc[key];
  if (!arr.is_array()) {
    val.error(ptr, std::string("an array of ") + key, show(arr));
    return out;
  }
  if (arr.empty()) val.error(ptr, std::string("at least one entry in ") + key, "an empty array");
  std::set<std::string> names;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const std::string ip = ptr + "/" + std::to_string(i);
    const Schema* s = pick(arr[i], ip, val);
    Template t;
    if (s) val.object(arr[i], *s, ip, "", t.value, t);
    if (arr[i].is_object() && arr[i].contains("name") && arr[i]["name"].is_string()) {
      const auto n = arr[i]["name"].get<std::string>();
      if (!names.insert(n).second)
        val.error(ip + "/name", "a name unique within " + std::string(key), "\"" + n + "\" again");
    }
    out.push_back(std::move(t));
  }
  return out;
}

/// The schema of a material entry: peridynamic, SPH or brick-and-mortar.
const Schema* material_entry_schema(const json& e, const std::string&, Validator&) {
  if (e.is_object() && e.value("model", json()) == json("peridynamics")) return &pd_material_schema();
  if (e.is_object() && e.value("model", json()) == json("sph")) return &sph_material_schema();
  return &material_schema();
}

/// The schema of a specimen entry by its type, or null (with the error collected) for a missing or unknown type.
const Schema* specimen_entry_schema(const json& e, const std::string& ptr, Validator& v) {
  if (!e.is_object()) return &sent_schema();  // object() reports the type error
  if (!e.contains("type")) {
    v.error(ptr + "/type", specimen_type_choices(), "nothing");
    return nullptr;
  }
  if (e["type"] == kDcbType) return &dcb_schema();
  if (e["type"].is_string())
    if (const Schema* sc = schema_of_type(e["type"].get<std::string>())) return sc;
  std::string found = show(e["type"]);
  if (e["type"].is_string())
    if (const auto n = nearest(e["type"].get<std::string>(), specimen_types()); !n.empty())
      found += " (did you mean \"" + n + "\"?)";
  v.error(ptr + "/type", specimen_type_choices(), found);
  return nullptr;
}

}  // namespace

std::string hash_hex(const std::string& text) { return hex(fnv1a(text)); }

std::string case_id(const json& parameters) { return hex(case_hash(parameters)); }

std::string CaseSpec::label() const { return case_label(parameters, swept); }

std::string read_input_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError({{path, "", what, "no such file"}});
  if (std::filesystem::is_directory(path, ec)) throw InputError({{path, "", what, "a directory"}});
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({{path, "", what, "a file that cannot be read (permission)"}});
  // read in blocks up to a cap: a name of a device (/dev/zero) or a runaway file is refused, not read
  // until memory runs out
  std::string text;
  char block[1 << 16];
  while (in.read(block, sizeof block) || in.gcount() > 0) {
    text.append(block, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxInputBytes)
      throw InputError({{path, "", what, "more than " + std::to_string(kMaxInputBytes >> 20) + " MiB"}});
  }
  return text;
}

Manifest load_manifest(const std::string& path, std::size_t max_cases, CaseList list) {
  return parse_manifest(read_input_file(path), path, max_cases, list);
}

namespace {

/// A SAX pass over the text before it is parsed into a document: where the parser is (a JSON pointer)
/// and the keys seen in each open object. Refuses nesting deeper than kMaxJsonDepth before the parser
/// descends further, so no later recursion (dump, validation) meets a deep document. A SAX pass, not a
/// parser callback: nlohmann's callback parser scans the enclosing array at the end of every object,
/// quadratic in the length of an array of objects (a 200000-value sweep took a minute).
class ParseGuard {
 public:
  explicit ParseGuard(std::string file) : file_(std::move(file)) {}

  bool null() { return value(); }
  bool boolean(bool) { return value(); }
  bool number_integer(json::number_integer_t) { return value(); }
  bool number_unsigned(json::number_unsigned_t) { return value(); }
  bool number_float(json::number_float_t, const json::string_t&) { return value(); }
  bool string(json::string_t&) { return value(); }
  bool binary(json::binary_t&) { return value(); }
  bool start_object(std::size_t) { return open(true); }
  bool start_array(std::size_t) { return open(false); }
  bool key(json::string_t& k) {
    stack_.back().key = k;
    if (!stack_.back().keys.insert(k).second) fail("each key once in an object", "key \"" + k + "\" again");
    return true;
  }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  /// Stops the pass; the parse that follows reports the error with its position.
  bool parse_error(std::size_t, const std::string&, const json::exception&) { return false; }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;    ///< the current key of an object
    std::size_t index;  ///< the current element of an array
  };
  bool open(bool object) {
    if (stack_.size() >= kMaxJsonDepth)
      fail("at most " + std::to_string(kMaxJsonDepth) + " levels of nested objects and arrays", "deeper nesting");
    stack_.push_back({object, {}, {}, 0});
    return true;
  }
  bool close() {
    stack_.pop_back();
    return value();
  }
  bool value() {
    if (!stack_.empty() && !stack_.back().object) ++stack_.back().index;
    return true;
  }
  std::string pointer() const {
    std::string p;
    for (const auto& f : stack_) p += "/" + (f.object ? escape_pointer_key(f.key) : std::to_string(f.index));
    return p;
  }
  [[noreturn]] void fail(std::string expected, std::string found) const {
    throw InputError({{file_, pointer(), std::move(expected), std::move(found)}});
  }
  std::string file_;
  std::vector<Frame> stack_;
};

}  // namespace

/// JSON from text, or an InputError naming the file, line and column.
json parse_json_text(const std::string& text, const std::string& file) {
  // The parser takes a NUL byte for the end of the text: refuse it rather than ignore what follows
  if (const auto nul = text.find('\0'); nul != std::string::npos)
    throw InputError({{file, "", "valid JSON", "a NUL byte (" + line_col(text, nul) + ")"}});
  try {
    ParseGuard guard(file);
    json::sax_parse(text, &guard);
    return json::parse(text);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    if (auto p = what.find("parse error"); p != std::string::npos) what = what.substr(p);
    throw InputError({{file, "", "valid JSON", what + " (" + line_col(text, e.byte == 0 ? 0 : e.byte - 1) + ")"}});
  } catch (const json::exception& e) {  // e.g. a number literal that overflows a double
    throw InputError({{file, "", "valid JSON with finite numbers", e.what()}});
  }
}

std::vector<json> load_materials(const std::string& path, std::vector<std::string>* pointers) {
  const json doc = parse_json_text(read_input_file(path), path);
  Validator val(path);
  std::vector<std::pair<std::string, json>> inputs;  // (pointer, material object)
  if (doc.is_object() && doc.contains("materials")) {
    if (!doc["materials"].is_array() || doc["materials"].empty())
      throw InputError({{path, "/materials", "a non-empty array of materials", show(doc["materials"])}});
    for (std::size_t i = 0; i < doc["materials"].size(); ++i)
      inputs.push_back({"/materials/" + std::to_string(i), doc["materials"][i]});
  } else {
    inputs.push_back({"", doc});
  }
  std::vector<json> out;
  for (const auto& [ptr, m] : inputs) {
    Template t;
    json resolved = json::object();
    val.object(m, material_schema(), ptr, "", resolved, t);
    for (const auto& sw : t.sweeps)
      val.error(sw.source, "a single value (homogenize takes materials without sweeps)", "a sweep");
    for (const auto& l : t.links) resolved[json::json_pointer(l.target)] = resolved[json::json_pointer(l.source)];
    out.push_back(resolved);
    if (pointers) pointers->push_back(ptr);
  }
  if (!val.diags.empty()) throw InputError(val.all());
  return out;
}

Manifest parse_manifest(const std::string& text, const std::string& file, std::size_t max_cases, CaseList list) {
  json doc = parse_json_text(text, file);
  Validator val(file);
  if (!doc.is_object())
    throw InputError({{file, "", "a JSON object with keys campaign, materials, specimens, loading", show(doc)}});
  Manifest m;
  m.file = file;
  m.canonical = doc;
  m.hash = hash_hex(doc.dump());
  check_top_keys(doc, val);
  read_campaign_and_output(doc, val, m);
  const auto materials = entries(doc, val, "materials", material_entry_schema);
  const auto specimens = entries(doc, val, "specimens", specimen_entry_schema);
  Template loading, solver;
  if (!doc.contains("loading"))
    val.error("/loading", "an object {\"opening\": ...}", "nothing");
  else
    val.object(doc["loading"], loading_schema(), "/loading", "/loading", loading.value, loading);
  val.object(doc.value("solver", json::object()), solver_schema(), "/solver", "/solver", solver.value, solver);

  if (!val.diags.empty()) throw InputError(val.all());
  if (const std::size_t n = count_cases(materials, specimens, {&loading, &solver}); n > max_cases)
    throw InputError({{file, "", "at most " + std::to_string(max_cases) + " cases (--allow-large for more)",
                       (n == SIZE_MAX ? std::string("more than 10^19") : std::to_string(n)) + " cases"}});
  loading.value = json{{"loading", loading.value}};  // their pointers already start with /loading, /solver
  solver.value = json{{"solver", solver.value}};

  m.warnings = val.warnings;
  // expansion: materials x specimens x (sweep dimensions, zip groups advancing together)
  Expansion ex(m, val, list == CaseList::keep);
  for (const auto& mat : materials)
    for (const auto& spe : specimens)
      ex.expand(Combo({prefix(mat, "/material"), prefix(spe, "/specimen"), loading, solver}, val, m));
  if (!val.diags.empty()) throw InputError(val.all());
  return m;
}

}  // namespace toughness::studies
