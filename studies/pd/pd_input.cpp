#include "pd/pd_input.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>

#include "analysis/case_size.hpp"
#include "campaign/manifest.hpp"
#include "input/diagnostics.hpp"
#include "input/json_values.hpp"
#include "input/solver_names.hpp"
#include "input/units.hpp"

namespace toughness::studies {

namespace pd = toughness::peridynamics;

const PdRegion* PdInput::region(const std::string& n) const {
  for (const auto& r : regions)
    if (r.name == n) return &r;
  return nullptr;
}

namespace {

/// Refuses a grid whose points do not fit the solver's 32-bit point indices, or whose estimated memory
/// (about 256 bytes per point for positions, volumes and the state vectors, and 16 per bond slot for the
/// neighbour lists and per-bond state) exceeds the machine's: such a grid would die of bad_alloc, or
/// swap for hours, inside the run instead of being refused here.
template <class R>
void check_grid_size(R& r, const pd::GridSpec& grid, int d, const std::string& found_dx) {
  double points = 1.0;
  for (int k = 0; k < d; ++k) points *= std::round((grid.hi[k] - grid.lo[k]) / grid.dx);
  const double m = grid.horizon_factor, pi = 3.141592653589793;
  const double family = d == 2 ? pi * m * m : 4.0 / 3.0 * pi * m * m * m;  // bonds per point
  const double bytes = points * (256.0 + 16.0 * family), gib = 1024.0 * 1024.0 * 1024.0;
  char what[160];
  std::snprintf(what, sizeof what, "%.3g points with about %.0f bonds each (about %.3g GiB)", points, family,
                bytes / gib);
  if (points > static_cast<double>(std::numeric_limits<std::int32_t>::max()))
    r.error("/grid/dx", "a grid of at most 2^31 - 1 points (a coarser dx or a smaller box)", found_dx + ": " + what);
  else if (const double mem = physical_memory(); mem > 0.0 && bytes > mem) {
    char fits[96];
    std::snprintf(fits, sizeof fits, "a grid that fits in this machine's memory (%.3g GiB)", mem / gib);
    r.error("/grid/dx", fits, found_dx + ": " + what);
  }
}

std::string show(const json& v) { return show_json(v); }

/// Reads values out of a JSON document, collecting every problem with its JSON pointer.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  void error(const std::string& ptr, const std::string& expected, const std::string& found) {
    diags_.push_back({file_, ptr, expected, found});
  }
  const std::vector<Diagnostic>& diagnostics() const { return diags_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

  /// Unknown keys are errors, with a suggestion when one is a plausible typo.
  void only(const json& obj, const std::string& ptr, const std::vector<std::string>& keys) {
    if (!obj.is_object()) return;
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      bool ok = false;
      for (const auto& k : keys) ok = ok || k == it.key();
      if (ok) continue;
      const std::string near = nearest(it.key(), keys);
      error(ptr + "/" + it.key(),
            near.empty() ? "one of the keys of " + (ptr.empty() ? std::string("the input") : ptr)
                         : "\"" + near + "\" (did you mean it?)",
            "unknown key \"" + it.key() + "\"");
    }
  }

  const json* object(const json& obj, const std::string& ptr, const std::string& key, bool required) {
    if (!obj.contains(key)) {
      if (required) error(ptr + "/" + key, "an object", "nothing");
      return nullptr;
    }
    const json& v = obj[key];
    if (!v.is_object()) {
      error(ptr + "/" + key, "an object", show(v));
      return nullptr;
    }
    return &v;
  }

  /// A number, or {"value": x, "unit": u} for dimensions with units; checked against (lo, hi).
  std::optional<double> number(const json& obj, const std::string& ptr, const std::string& key, bool required,
                               Dimension dim = Dimension::dimensionless, double lo = -INFINITY, bool lo_open = false,
                               double hi = INFINITY) {
    const std::string p = ptr + "/" + key;
    if (!obj.contains(key) || obj[key].is_null()) {
      if (required)
        error(p, "a number" + (dim == Dimension::dimensionless ? std::string() : " (" + dimension_phrase(dim) + ")"),
              "nothing");
      return std::nullopt;
    }
    const json& v = obj[key];
    const auto q = quantity_to_si(
        v, dim, p, [this](const std::string& pp, const std::string& e, const std::string& f) { error(pp, e, f); });
    if (!q) return std::nullopt;
    if (const auto w = implausible_bare_value(v, dim); !w.empty()) warnings_.push_back(p + ": " + w);
    const double x = *q;
    if (!std::isfinite(x) || (lo_open ? !(x > lo) : !(x >= lo)) || !(x <= hi)) {
      std::ostringstream e;
      e << "a number " << (lo_open ? "> " : ">= ") << lo;
      if (std::isfinite(hi)) e << " and <= " << hi;
      error(p, e.str(), show(v));
      return std::nullopt;
    }
    return x;
  }

  std::optional<long long> integer(const json& obj, const std::string& ptr, const std::string& key, bool required,
                                   long long lo) {
    const std::string p = ptr + "/" + key;
    if (!obj.contains(key)) {
      if (required) error(p, "an integer", "nothing");
      return std::nullopt;
    }
    const json& v = obj[key];
    if (!v.is_number_integer() || v.get<long long>() < lo) {
      error(p, "an integer >= " + std::to_string(lo), show(v));
      return std::nullopt;
    }
    return v.get<long long>();
  }

  std::string choice(const json& obj, const std::string& ptr, const std::string& key,
                     const std::vector<std::string>& choices, const std::string& def) {
    if (!obj.contains(key)) {
      if (def.empty()) {
        std::string list;
        for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
        error(ptr + "/" + key, "one of " + list, "nothing");
      }
      return def;
    }
    const json& v = obj[key];
    if (v.is_string())
      for (const auto& c : choices)
        if (v.get<std::string>() == c) return c;
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    const std::string near = v.is_string() ? nearest(v.get<std::string>(), choices) : "";
    error(ptr + "/" + key, "one of " + list + (near.empty() ? "" : " (did you mean \"" + near + "\"?)"), show(v));
    return def.empty() ? choices.front() : def;
  }

  bool flag(const json& obj, const std::string& ptr, const std::string& key, bool def) {
    if (!obj.contains(key)) return def;
    if (!obj[key].is_boolean()) {
      error(ptr + "/" + key, "true or false", show(obj[key]));
      return def;
    }
    return obj[key].get<bool>();
  }

  std::string string(const json& obj, const std::string& ptr, const std::string& key, bool required) {
    if (!obj.contains(key)) {
      if (required) error(ptr + "/" + key, "a string", "nothing");
      return {};
    }
    if (!obj[key].is_string()) {
      error(ptr + "/" + key, "a string", show(obj[key]));
      return {};
    }
    return obj[key].get<std::string>();
  }

  /// A vector of n numbers (SI); null entries allowed (and reported as inactive) when nullable.
  bool vec(const json& obj, const std::string& ptr, const std::string& key, int n, bool required,
           std::array<double, 3>& out, std::array<bool, 3>* active = nullptr) {
    const std::string p = ptr + "/" + key;
    if (!obj.contains(key)) {
      if (required) error(p, "an array of " + std::to_string(n) + " numbers", "nothing");
      return false;
    }
    const json& v = obj[key];
    if (!v.is_array() || static_cast<int>(v.size()) != n) {
      error(p, "an array of " + std::to_string(n) + " numbers" + (active ? " (null leaves a component free)" : ""),
            show(v));
      return false;
    }
    for (int k = 0; k < n; ++k) {
      const json& e = v[static_cast<std::size_t>(k)];
      if (active && e.is_null()) {
        (*active)[k] = false;
        continue;
      }
      if (!e.is_number() || !std::isfinite(e.get<double>())) {
        error(p + "/" + std::to_string(k), active ? "a number or null" : "a number", show(e));
        return false;
      }
      out[k] = e.get<double>();
      if (active) (*active)[k] = true;
    }
    return true;
  }

 private:
  std::string file_;
  std::vector<Diagnostic> diags_;
  std::vector<std::string> warnings_;
};

std::vector<std::string> string_list(Reader& r, const json& obj, const std::string& ptr, const std::string& key) {
  std::vector<std::string> out;
  if (!obj.contains(key)) return out;
  const json& v = obj[key];
  if (!v.is_array()) {
    r.error(ptr + "/" + key, "an array of region names", show(v));
    return out;
  }
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!v[k].is_string())
      r.error(ptr + "/" + key + "/" + std::to_string(k), "a region name", show(v[k]));
    else
      out.push_back(v[k].get<std::string>());
  }
  return out;
}

/// Reads a PD input section by section into a PdInput, collecting every problem with its JSON pointer.
class PdInputReader {
 public:
  PdInputReader(const json& doc, const std::string& file) : r(file), doc(doc) { in.file = file; }
  PdInput read();

 private:
  Reader r;
  const json& doc;
  PdInput in;
  int d = 3;  ///< spatial dimension of the grid

  void grid();
  void material();
  void pmb_moduli(const json& m, std::optional<double> E, std::optional<double> K, std::optional<double> nu);
  void lps_moduli(const json& m, std::optional<double> E, std::optional<double> K, std::optional<double> nu);
  void regions();
  void check_region(const std::string& name, const std::string& ptr, bool allow_all);
  void precracks();
  std::vector<PdCondition> conditions(const std::string& key, bool body);
  void initial_velocities();
  void run();
  void observe_and_output();
  json resolved() const;
};

PdInput PdInputReader::read() {
  if (!doc.is_object()) throw InputError({{in.file, "", "a JSON object with keys grid, material, run", show(doc)}});
  r.only(doc, "",
         {"name", "description", "grid", "material", "regions", "no_fail", "precracks", "boundary_conditions",
          "body_forces", "initial_velocity", "run", "observe", "output"});
  in.name = doc.contains("name") ? r.string(doc, "", "name", false) : "pd";
  r.string(doc, "", "description", false);
  grid();
  material();
  regions();
  precracks();
  in.conditions = conditions("boundary_conditions", false);
  in.body_forces = conditions("body_forces", true);
  initial_velocities();
  run();
  observe_and_output();
  if (!r.diagnostics().empty()) throw InputError(r.diagnostics());
  in.warnings = r.warnings();
  in.resolved = resolved();
  return in;
}

void PdInputReader::grid() {
  if (const json* g = r.object(doc, "", "grid", true)) {
    r.only(*g, "/grid",
           {"dimension", "lo", "hi", "dx", "horizon_factor", "thickness", "partial_volume", "surface_correction",
            "remove"});
    const std::string dim = r.choice(*g, "/grid", "dimension", {"3d", "plane_stress", "plane_strain"}, "3d");
    in.grid.dim = dim == "3d" ? pd::Dimension::three
                              : (dim == "plane_stress" ? pd::Dimension::plane_stress : pd::Dimension::plane_strain);
    d = pd::spatial_dimension(in.grid.dim);
    std::array<double, 3> lo{}, hi{};
    const bool lo_ok = r.vec(*g, "/grid", "lo", d, true, lo);
    const bool hi_ok = r.vec(*g, "/grid", "hi", d, true, hi);
    if (lo_ok && hi_ok)
      for (int k = 0; k < d; ++k)
        if (!(hi[k] > lo[k])) r.error("/grid/hi/" + std::to_string(k), "a coordinate above lo's", show((*g)["hi"]));
    in.grid.lo = lo;
    in.grid.hi = hi;
    if (d == 2) in.grid.hi[2] = 1.0;
    const auto dx = r.number(*g, "/grid", "dx", true, Dimension::length, 0.0, true);
    in.grid.dx = dx.value_or(1.0);
    in.grid.horizon_factor = r.number(*g, "/grid", "horizon_factor", false, Dimension::dimensionless, 1.0, false)
                                 .value_or(pd::GridSpec{}.horizon_factor);
    if (d == 2)
      in.grid.thickness = r.number(*g, "/grid", "thickness", true, Dimension::length, 0.0, true).value_or(1.0);
    else if (g->contains("thickness"))
      r.error("/grid/thickness", "no thickness in 3D (the grid has its own z extent)", show((*g)["thickness"]));
    const pd::GridSpec defaults;
    in.grid.partial_volume = enum_from<pd::PartialVolume>(
        r.choice(*g, "/grid", "partial_volume", enum_names<pd::PartialVolume>(), name_of(defaults.partial_volume)));
    in.surface_correction = r.flag(*g, "/grid", "surface_correction", false);
    in.remove = string_list(r, *g, "/grid", "remove");
    if (lo_ok && hi_ok && dx)  // a bad dx is reported once, not again as every side's misfit
      for (int k = 0; k < d; ++k) {
        const double cells = (hi[k] - lo[k]) / in.grid.dx;
        if (cells > 0 && std::abs(cells - std::round(cells)) > 1e-6 * std::max(1.0, cells))
          r.error("/grid/hi/" + std::to_string(k), "a box side that is a whole number of dx",
                  json(hi[k] - lo[k]).dump() + " m = " + json(cells).dump() + " dx");
      }
  }

  if (const json* g = doc.contains("grid") ? &doc["grid"] : nullptr; g && r.diagnostics().empty())
    check_grid_size(r, in.grid, d, show((*g)["dx"]));
}

void PdInputReader::material() {
  const json* m = r.object(doc, "", "material", true);
  if (!m) return;
  r.only(*m, "/material",
         {"model", "youngs_modulus", "bulk_modulus", "poisson_ratio", "density", "fracture_energy", "critical_stretch",
          "influence"});
  in.model = r.choice(*m, "/material", "model", {"pmb", "lps"}, "");
  const auto E = r.number(*m, "/material", "youngs_modulus", false, Dimension::pressure, 0.0, true);
  const auto K = r.number(*m, "/material", "bulk_modulus", false, Dimension::pressure, 0.0, true);
  const auto nu = r.number(*m, "/material", "poisson_ratio", false, Dimension::dimensionless, -1.0, true, 0.5);
  if (in.model == "pmb")
    pmb_moduli(*m, E, K, nu);
  else if (in.model == "lps")
    lps_moduli(*m, E, K, nu);
  if (in.model == "pmb" && m->contains("influence"))
    r.error("/material/influence", "no influence function for PMB (LPS only)", show((*m)["influence"]));
  in.density = r.number(*m, "/material", "density", true, Dimension::dimensionless, 0.0, true).value_or(1.0);
  if (m->contains("fracture_energy") && m->contains("critical_stretch"))
    r.error("/material/critical_stretch", "fracture_energy or critical_stretch, not both",
            show((*m)["critical_stretch"]));
  if (const auto G0 = r.number(*m, "/material", "fracture_energy", false, Dimension::energy_per_area, 0.0, true))
    in.fracture_energy = *G0;
  if (const auto s0 = r.number(*m, "/material", "critical_stretch", false, Dimension::dimensionless, 0.0, true))
    in.critical_stretch = *s0;
}

/// Bond-based PMB has one Poisson's ratio per dimension; the modulus is E, or K in 3D.
void PdInputReader::pmb_moduli(const json& m, std::optional<double> E, std::optional<double> K,
                               std::optional<double> nu) {
  const double nu_pmb = pd::pmb_poisson_ratio(in.grid.dim);
  if (nu && std::abs(*nu - nu_pmb) > 1e-12)
    r.error("/material/poisson_ratio",
            "no Poisson's ratio, or " + std::string(nu_pmb > 0.3 ? "1/3" : "1/4") + ": bond-based PMB in " +
                pd::dimension_name(in.grid.dim) + " has only that one (use \"lps\")",
            show(m["poisson_ratio"]));
  in.poisson_ratio = nu_pmb;
  if (E && K) r.error("/material/bulk_modulus", "youngs_modulus or bulk_modulus, not both", show(m["bulk_modulus"]));
  if (K && d == 2) r.error("/material/bulk_modulus", "youngs_modulus in 2D", "bulk_modulus");
  if (E)
    in.youngs_modulus = *E;
  else if (K)
    in.youngs_modulus = 3.0 * *K * (1.0 - 2.0 * nu_pmb);
  else if (!(m.contains("youngs_modulus") || m.contains("bulk_modulus")))
    r.error("/material/youngs_modulus", "youngs_modulus (or bulk_modulus in 3D)", "nothing");
}

/// State-based LPS takes any Poisson's ratio (below 1/2 outside plane stress) and E or K.
void PdInputReader::lps_moduli(const json& m, std::optional<double> E, std::optional<double> K,
                               std::optional<double> nu) {
  if (!nu) {
    if (!m.contains("poisson_ratio"))
      r.error("/material/poisson_ratio", "a Poisson's ratio (LPS takes any)", "nothing");
  } else {
    in.poisson_ratio = *nu;
    if (in.grid.dim != pd::Dimension::plane_stress && !(*nu < 0.5))
      r.error("/material/poisson_ratio", "a Poisson's ratio below 1/2", show(m["poisson_ratio"]));
  }
  if (E && K) r.error("/material/bulk_modulus", "youngs_modulus or bulk_modulus, not both", show(m["bulk_modulus"]));
  if (E)
    in.youngs_modulus = *E;
  else if (K && nu)
    in.youngs_modulus = 3.0 * *K * (1.0 - 2.0 * *nu);
  else if (!(m.contains("youngs_modulus") || m.contains("bulk_modulus")))
    r.error("/material/youngs_modulus", "youngs_modulus or bulk_modulus", "nothing");
  const std::string w = r.choice(m, "/material", "influence", {"constant", "inverse_length"}, "constant");
  in.influence = w == "constant" ? pd::Influence::constant : pd::Influence::inverse_length;
}

void PdInputReader::regions() {
  if (const json* regs = r.object(doc, "", "regions", false))
    for (auto it = regs->begin(); it != regs->end(); ++it) {
      const std::string p = "/regions/" + it.key();
      if (!it->is_object()) {
        r.error(p, "an object {\"lo\": [...], \"hi\": [...]}", show(*it));
        continue;
      }
      r.only(*it, p, {"lo", "hi", "outside"});
      PdRegion reg;
      reg.name = it.key();
      if (reg.name == "all") r.error(p, "another name (\"all\" means every point)", "\"all\"");
      std::array<double, 3> lo{-INFINITY, -INFINITY, -INFINITY}, hi{INFINITY, INFINITY, INFINITY};
      std::array<double, 3> a{}, b{};
      if (r.vec(*it, p, "lo", d, true, a))
        for (int k = 0; k < d; ++k) lo[k] = a[k];
      if (r.vec(*it, p, "hi", d, true, b))
        for (int k = 0; k < d; ++k) hi[k] = b[k];
      reg.box = {lo, hi};
      reg.outside = r.flag(*it, p, "outside", false);
      in.regions.push_back(reg);
    }
  for (std::size_t k = 0; k < in.remove.size(); ++k)
    check_region(in.remove[k], "/grid/remove/" + std::to_string(k), false);
  in.no_fail = string_list(r, doc, "", "no_fail");
  for (std::size_t k = 0; k < in.no_fail.size(); ++k)
    check_region(in.no_fail[k], "/no_fail/" + std::to_string(k), false);
}

void PdInputReader::check_region(const std::string& name, const std::string& ptr, bool allow_all) {
  if (allow_all && (name.empty() || name == "all")) return;
  if (in.region(name)) return;
  std::vector<std::string> names;
  for (const auto& g : in.regions) names.push_back(g.name);
  const std::string near = nearest(name, names);
  r.error(ptr, "the name of a region in /regions" + (near.empty() ? "" : " (did you mean \"" + near + "\"?)"),
          "\"" + name + "\"");
}

void PdInputReader::precracks() {
  if (doc.contains("precracks")) {
    const json& pcs = doc["precracks"];
    if (!pcs.is_array())
      r.error("/precracks", "an array of pre-cracks", show(pcs));
    else
      for (std::size_t k = 0; k < pcs.size(); ++k) {
        const std::string p = "/precracks/" + std::to_string(k);
        const json& c = pcs[k];
        if (!c.is_object()) {
          r.error(p, "an object", show(c));
          continue;
        }
        PdPrecrack pc;
        if (d == 2) {
          r.only(c, p, {"from", "to"});
          r.vec(c, p, "from", 2, true, pc.a);
          r.vec(c, p, "to", 2, true, pc.b);
        } else {
          r.only(c, p, {"origin", "edge1", "edge2"});
          pc.plane = true;
          r.vec(c, p, "origin", 3, true, pc.a);
          r.vec(c, p, "edge1", 3, true, pc.b);
          r.vec(c, p, "edge2", 3, true, pc.c);
        }
        in.precracks.push_back(pc);
      }
  }
}

std::vector<PdCondition> PdInputReader::conditions(const std::string& key, bool body) {
  std::vector<PdCondition> out;
  if (!doc.contains(key)) return out;
  const json& arr = doc[key];
  if (!arr.is_array()) {
    r.error("/" + key, "an array", show(arr));
    return out;
  }
  for (std::size_t k = 0; k < arr.size(); ++k) {
    const std::string p = "/" + key + "/" + std::to_string(k);
    const json& c = arr[k];
    if (!c.is_object()) {
      r.error(p, "an object", show(c));
      continue;
    }
    PdCondition bc;
    if (body) {
      r.only(c, p, {"region", "value"});
      bc.region = r.string(c, p, "region", false);
      check_region(bc.region, p + "/region", true);
      r.vec(c, p, "value", d, true, bc.value);
    } else {
      const std::string t = r.choice(c, p, "type", {"displacement", "velocity", "k_field"}, "displacement");
      bc.region = r.string(c, p, "region", true);
      if (!bc.region.empty()) check_region(bc.region, p + "/region", false);
      bc.ramp_time = r.number(c, p, "ramp_time", false, Dimension::dimensionless, 0.0, false).value_or(0.0);
      if (t == "k_field") {
        r.only(c, p, {"region", "type", "KI", "KII", "tip", "crack_angle", "ramp_time"});
        if (d != 2) r.error(p + "/type", "a 2D grid for a K field (plane stress or plane strain)", "\"k_field\" in 3D");
        bc.k_field = true;
        bc.kind = pd::PrescribedMotion::Kind::displacement;
        bc.active = {true, true, false};
        bc.KI = r.number(c, p, "KI", false).value_or(0.0);
        bc.KII = r.number(c, p, "KII", false).value_or(0.0);
        if (!c.contains("KI") && !c.contains("KII")) r.error(p + "/KI", "KI and/or KII [Pa sqrt(m)]", "neither");
        r.vec(c, p, "tip", 2, true, bc.tip);
        bc.crack_angle = r.number(c, p, "crack_angle", false, Dimension::angle).value_or(0.0);
      } else {
        r.only(c, p, {"region", "type", "value", "ramp_time"});
        bc.kind = t == "velocity" ? pd::PrescribedMotion::Kind::velocity : pd::PrescribedMotion::Kind::displacement;
        r.vec(c, p, "value", d, true, bc.value, &bc.active);
      }
    }
    out.push_back(bc);
  }
  return out;
}

void PdInputReader::initial_velocities() {
  if (doc.contains("initial_velocity")) {
    const json& arr = doc["initial_velocity"];
    if (!arr.is_array())
      r.error("/initial_velocity", "an array", show(arr));
    else
      for (std::size_t k = 0; k < arr.size(); ++k) {
        const std::string p = "/initial_velocity/" + std::to_string(k);
        const json& c = arr[k];
        if (!c.is_object()) {
          r.error(p, "an object", show(c));
          continue;
        }
        r.only(c, p, {"region", "value", "gradient", "origin"});
        PdInitialVelocity iv;
        iv.region = r.string(c, p, "region", false);
        check_region(iv.region, p + "/region", true);
        if (!r.vec(c, p, "value", d, false, iv.value) && !c.contains("gradient"))
          r.error(p + "/value", "a velocity (and/or a gradient)", "nothing");
        if (c.contains("gradient")) {
          iv.linear = true;
          const json& gm = c["gradient"];
          if (!gm.is_array() || static_cast<int>(gm.size()) != d)
            r.error(p + "/gradient", "a " + std::to_string(d) + "x" + std::to_string(d) + " matrix dv_i/dx_j [1/s]",
                    show(gm));
          else
            for (int a = 0; a < d; ++a) {
              json row = {{"row", gm[static_cast<std::size_t>(a)]}};
              r.vec(row, p + "/gradient", "row", d, true, iv.gradient[static_cast<std::size_t>(a)]);
            }
          r.vec(c, p, "origin", d, false, iv.origin);
        }
        in.initial_velocities.push_back(iv);
      }
  }
}

void PdInputReader::run() {
  if (const json* run = r.object(doc, "", "run", true)) {
    in.integrator = r.choice(*run, "/run", "integrator", {"verlet", "adr"}, "");
    if (in.integrator == "verlet") {
      r.only(*run, "/run",
             {"integrator", "steps", "time_step", "safety_factor", "allow_unstable_time_step", "output_every",
              "fracture"});
      in.verlet.steps = static_cast<std::size_t>(r.integer(*run, "/run", "steps", true, 1).value_or(1));
      in.time_step = r.number(*run, "/run", "time_step", false, Dimension::dimensionless, 0.0, true);
      in.safety_factor =
          r.number(*run, "/run", "safety_factor", false, Dimension::dimensionless, 0.0, true, 1.0).value_or(0.8);
      in.allow_unstable_time_step = r.flag(*run, "/run", "allow_unstable_time_step", false);
      in.verlet.output_every = static_cast<std::size_t>(
          r.integer(*run, "/run", "output_every", false, 1)
              .value_or(std::max<long long>(1, static_cast<long long>(in.verlet.steps / 100))));
      in.verlet.fracture = r.flag(*run, "/run", "fracture", true);
    } else if (in.integrator == "adr") {
      r.only(*run, "/run",
             {"integrator", "load_steps", "max_iterations", "tolerance", "settle_iterations", "density_scale",
              "fracture"});
      in.adr.load_steps = static_cast<std::size_t>(r.integer(*run, "/run", "load_steps", true, 1).value_or(1));
      in.adr.max_iterations =
          static_cast<std::size_t>(r.integer(*run, "/run", "max_iterations", false, 1).value_or(20000));
      in.adr.tolerance =
          r.number(*run, "/run", "tolerance", false, Dimension::dimensionless, 0.0, true, 1.0).value_or(1e-6);
      in.adr.settle_iterations =
          static_cast<std::size_t>(r.integer(*run, "/run", "settle_iterations", false, 0).value_or(20));
      in.adr.density_scale =
          r.number(*run, "/run", "density_scale", false, Dimension::dimensionless, 0.25, false).value_or(0.35);
      in.adr.fracture = r.flag(*run, "/run", "fracture", true);
      for (std::size_t k = 0; k < in.conditions.size(); ++k)
        if (in.conditions[k].kind == pd::PrescribedMotion::Kind::velocity)
          r.error("/boundary_conditions/" + std::to_string(k) + "/type",
                  "\"displacement\" (ADR ramps displacements to their values over the load steps)", "\"velocity\"");
    }
  }
}

void PdInputReader::observe_and_output() {
  if (const json* ob = r.object(doc, "", "observe", false)) {
    r.only(*ob, "/observe", {"regions", "crack_direction", "crack_damage_threshold"});
    in.observe = string_list(r, *ob, "/observe", "regions");
    for (std::size_t k = 0; k < in.observe.size(); ++k)
      check_region(in.observe[k], "/observe/regions/" + std::to_string(k), false);
    std::array<double, 3> dir{1, 0, 0};
    if (r.vec(*ob, "/observe", "crack_direction", d, false, dir)) {
      const double n = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
      if (!(n > 0))
        r.error("/observe/crack_direction", "a non-zero direction", show((*ob)["crack_direction"]));
      else
        for (auto& x : dir) x /= n;
    }
    in.crack_direction = dir;
    in.crack_damage_threshold =
        r.number(*ob, "/observe", "crack_damage_threshold", false, Dimension::dimensionless, 0.0, true, 1.0)
            .value_or(0.35);
  }
  if (const json* out = r.object(doc, "", "output", false)) {
    r.only(*out, "/output", {"fields"});
    in.write_fields = r.flag(*out, "/output", "fields", true);
  }
}

/// The input as it ran, with the defaults filled in.
json PdInputReader::resolved() const {
  json res = doc;
  res["grid"]["horizon_factor"] = in.grid.horizon_factor;
  res["grid"]["partial_volume"] = name_of(in.grid.partial_volume);
  res["grid"]["surface_correction"] = in.surface_correction;
  res["material"]["youngs_modulus"] = in.youngs_modulus;
  res["material"]["poisson_ratio"] = in.poisson_ratio;
  if (in.integrator == "verlet") {
    res["run"]["safety_factor"] = in.safety_factor;
    res["run"]["output_every"] = in.verlet.output_every;
    res["run"]["fracture"] = in.verlet.fracture;
  } else {
    res["run"]["max_iterations"] = in.adr.max_iterations;
    res["run"]["tolerance"] = in.adr.tolerance;
    res["run"]["settle_iterations"] = in.adr.settle_iterations;
    res["run"]["density_scale"] = in.adr.density_scale;
    res["run"]["fracture"] = in.adr.fracture;
  }
  return res;
}

}  // namespace

PdInput parse_pd_input(const json& doc, const std::string& file) { return PdInputReader(doc, file).read(); }

PdInput load_pd_input(const std::string& path) {
  return parse_pd_input(parse_json_text(read_input_file(path), path), path);
}

}  // namespace toughness::studies
