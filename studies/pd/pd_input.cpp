#include "pd/pd_input.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>

#include "analysis/case_size.hpp"
#include "campaign/manifest.hpp"
#include "input/diagnostics.hpp"
#include "input/json_values.hpp"
#include "input/schema.hpp"
#include "input/solver_names.hpp"
#include "input/units.hpp"
#include "specimens/sph_grid.hpp"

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

using namespace fields;

// ---------------------------------------------------------------------------------------------- schema
// Each default is written once: here, taken from the struct that holds it (PdInput, pd::GridSpec,
// pd::VerletOptions, pd::AdrOptions). Sections whose keys depend on the grid's dimension come in a 2D
// and a 3D version.

/// The top level: the sections' kinds; their content is checked against the sections' own schemas.
const Schema& top_schema() {
  static const Schema s{
      "the PD input",
      {text("name", false, {}, "pd"), text("description", false), object("grid", nullptr, true),
       object("material", nullptr, true), object("regions", nullptr, false), strings("no_fail", "region names"),
       array("precracks", Kind::object, "pre-cracks"), array("cohesive_lines", Kind::object, "cohesive lines"),
       array("boundary_conditions", Kind::object, "conditions"), array("body_forces", Kind::object, "body forces"),
       array("initial_velocity", Kind::object, "initial velocities"), object("run", nullptr, true),
       object("observe", nullptr, false), object("output", nullptr, false)},
      {}};
  return s;
}

/// The 2D (d = 2) or 3D version of a section.
template <class Make>
const Schema& by_dimension(int d, Make make) {
  static const Schema two = make(2), three = make(3);
  return d == 2 ? two : three;
}

const Schema& grid_schema(int d) {
  return by_dimension(d, [](int n) {
    const pd::GridSpec g;
    const PdInput in;
    Schema m{"grid", {}, {}};
    m.fields.push_back(text("dimension", false, enum_names<pd::Dimension>(), name_of(g.dim)));
    m.fields.push_back(numbers("lo", static_cast<std::size_t>(n), true));
    m.fields.push_back(numbers("hi", static_cast<std::size_t>(n), true));
    m.fields.push_back(positive("dx", Dimension::length));
    m.fields.push_back(quantity("horizon_factor", Dimension::dimensionless, false, 1.0, false, g.horizon_factor));
    m.fields.push_back(positive("thickness", Dimension::length, n == 2));  // refused in 3D after the schema
    m.fields.push_back(text("partial_volume", false, enum_names<pd::PartialVolume>(), name_of(g.partial_volume)));
    m.fields.push_back(flag("surface_correction", in.surface_correction));
    m.fields.push_back(strings("remove", "region names"));
    return m;
  });
}

const Schema& material_schema() {
  static const Schema s = [] {
    Schema m{"material", {}, {}};
    m.fields.push_back(text("model", true, {"pmb", "lps", "sph"}));
    m.fields.push_back(positive("youngs_modulus", Dimension::pressure, false));
    m.fields.push_back(positive("bulk_modulus", Dimension::pressure, false));
    m.fields.push_back(fraction("poisson_ratio", -1.0, 0.5, true, false, false));
    m.fields.push_back(positive("density", Dimension::dimensionless));
    m.fields.push_back(positive("fracture_energy", Dimension::energy_per_area, false));
    m.fields.push_back(positive("critical_stretch", Dimension::dimensionless, false));
    m.fields.push_back(positive("cohesive_strength", Dimension::pressure, false));
    m.fields.push_back(text("influence", false, enum_names<pd::Influence>(), name_of(PdInput{}.influence)));
    using sp = specimens::SphOptions;  // the SPH solid's defaults and ranges' one home
    const sp d;
    m.fields.push_back(
        fraction("smoothing_factor", sp::kMinSmoothing, sp::kMaxSmoothing, false, false, false, d.smoothing_factor));
    m.fields.push_back(fraction("hourglass", 0.0, sp::kMaxHourglass, false, false, false, d.hourglass));
    m.fields.push_back(text("solid_law", false, {"linear", "saint_venant_kirchhoff"}, "linear"));
    return m;
  }();
  return s;
}

const Schema& region_schema(int d) {
  return by_dimension(d, [](int n) {
    const auto size = static_cast<std::size_t>(n);
    return Schema{
        "region", {numbers("lo", size, true), numbers("hi", size, true), flag("outside", PdRegion{}.outside)}, {}};
  });
}

/// A 2D segment from -> to, or a 3D parallelogram origin + edges.
const Schema& precrack_schema(int d) {
  return by_dimension(d, [](int n) {
    if (n == 2) return Schema{"2D pre-crack", {numbers("from", 2, true), numbers("to", 2, true)}, {}};
    return Schema{
        "3D pre-crack", {numbers("origin", 3, true), numbers("edge1", 3, true), numbers("edge2", 3, true)}, {}};
  });
}

Field condition_type() { return text("type", false, {"displacement", "velocity", "k_field"}, "displacement"); }
Field ramp_time() {
  return quantity("ramp_time", Dimension::dimensionless, false, 0.0, false, PdCondition{}.ramp_time);
}

/// A prescribed displacement or velocity; null leaves a component free.
const Schema& motion_schema(int d) {
  return by_dimension(d, [](int n) {
    return Schema{"boundary condition",
                  {text("region", true), condition_type(), numbers("value", static_cast<std::size_t>(n), true, true),
                   ramp_time()},
                  {}};
  });
}

/// The crack-tip (Williams) field of K_I and K_II around `tip` (2D grids only).
const Schema& kfield_schema() {
  static const Schema s = [] {
    const PdCondition c;
    Schema m{"K-field condition", {text("region", true), condition_type()}, {}};
    m.fields.push_back(quantity("KI", Dimension::dimensionless, false, -kInf, false, c.KI));
    m.fields.push_back(quantity("KII", Dimension::dimensionless, false, -kInf, false, c.KII));
    m.fields.push_back(numbers("tip", 2, true));
    m.fields.push_back(quantity("crack_angle", Dimension::angle, false, -kInf, false, c.crack_angle));
    m.fields.push_back(ramp_time());
    return m;
  }();
  return s;
}

const Schema& body_force_schema(int d) {
  return by_dimension(d, [](int n) {
    return Schema{"body force", {text("region", false), numbers("value", static_cast<std::size_t>(n), true)}, {}};
  });
}

/// v = value + gradient (x - origin).
const Schema& initial_velocity_schema(int d) {
  return by_dimension(d, [](int n) {
    const auto size = static_cast<std::size_t>(n);
    return Schema{"initial velocity",
                  {text("region", false), numbers("value", size, false),
                   array("gradient", Kind::array, "rows dv_i/dx_j [1/s]", size), numbers("origin", size, false)},
                  {}};
  });
}

Field integrator() { return text("integrator", true, {"verlet", "adr"}); }

/// The integrator alone, for a run whose integrator is missing or unknown.
const Schema& integrator_schema() {
  static const Schema s{"run", {integrator()}, {}};
  return s;
}

const Schema& verlet_schema() {
  static const Schema s = [] {
    const PdInput in;
    Schema m{"Verlet run", {integrator()}, {}};
    m.fields.push_back(integer("steps", 0.0, true, true));
    m.fields.push_back(positive("time_step", Dimension::dimensionless, false));
    m.fields.push_back(fraction("safety_factor", 0.0, 1.0, true, false, false, in.safety_factor));
    m.fields.push_back(flag("allow_unstable_time_step", in.allow_unstable_time_step));
    m.fields.push_back(integer("output_every", 0.0, true, false));  // default: steps / 100, after the schema
    m.fields.push_back(flag("fracture", in.verlet.fracture));
    m.fields.push_back(text("device", false, {"cpu", "cuda"}, in.device));
    return m;
  }();
  return s;
}

const Schema& adr_schema() {
  static const Schema s = [] {
    const pd::AdrOptions o;
    Schema m{"ADR run", {integrator()}, {}};
    m.fields.push_back(integer("load_steps", 0.0, true, true));
    m.fields.push_back(integer("max_iterations", 0.0, true, false, o.max_iterations));
    m.fields.push_back(fraction("tolerance", 0.0, 1.0, true, false, false, o.tolerance));
    m.fields.push_back(integer("settle_iterations", 0.0, false, false, o.settle_iterations));
    m.fields.push_back(quantity("density_scale", Dimension::dimensionless, false, 0.25, false, o.density_scale));
    m.fields.push_back(flag("fracture", o.fracture));
    m.fields.push_back(text("device", false, {"cpu", "cuda"}, PdInput{}.device));
    return m;
  }();
  return s;
}

const Schema& observe_schema(int d) {
  return by_dimension(d, [](int n) {
    Schema m{"observe",
             {strings("regions", "region names"), numbers("crack_direction", static_cast<std::size_t>(n), false)},
             {}};
    m.fields.push_back(
        fraction("crack_damage_threshold", 0.0, 1.0, true, false, false, PdInput{}.crack_damage_threshold));
    return m;
  });
}

const Schema& output_schema() {
  static const Schema s{
      "output", {flag("fields", PdInput{}.write_fields), integer("snapshots_every", 0.0, false, false, 0)}, {}};
  return s;
}

// ---------------------------------------------------------------------------------------------- reader

/// Copies j[key] into x when the schema pass accepted a value there (a refused value is null).
template <class T>
bool take(const json& j, const char* key, T& x) {
  if (!j.is_object() || !j.contains(key) || j[key].is_null()) return false;
  x = j[key].get<T>();
  return true;
}

/// An accepted count (a non-negative integer) into x.
bool take_count(const json& j, const char* key, std::size_t& x) {
  std::int64_t n = 0;
  if (!take(j, key, n)) return false;
  x = static_cast<std::size_t>(n);
  return true;
}

/// An accepted array of numbers into the first components of out; a null component is marked inactive.
bool take_vec(const json& j, const char* key, std::array<double, 3>& out, std::array<bool, 3>* active = nullptr) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_array()) return false;
  const json& v = j[key];
  for (std::size_t k = 0; k < v.size() && k < 3; ++k) {
    if (active) (*active)[k] = !v[k].is_null();
    if (!v[k].is_null()) out[k] = v[k].get<double>();
  }
  return true;
}

std::optional<double> optional_number(const json& j, const char* key) {
  double x = 0.0;
  return take(j, key, x) ? std::optional<double>(x) : std::nullopt;
}

/// Checks a PD input against the schemas section by section, then builds the PdInput from the checked
/// values and checks what a schema cannot say (region names, the PMB and LPS moduli, the grid's size),
/// collecting every problem with its JSON pointer.
class PdInputReader {
 public:
  PdInputReader(const json& document, const std::string& file) : val(file), doc(document) { in.file = file; }
  PdInput read();

 private:
  SchemaValidator val;
  const json& doc;
  json top = json::object();  ///< the top level as checked: each section as given, or null when refused
  PdInput in;
  int d = 3;  ///< spatial dimension of the grid

  const json* section(const char* key) const;
  std::vector<std::pair<std::string, const json*>> items(const char* key) const;
  json checked(const json& raw, const Schema& s, const std::string& ptr);
  void grid();
  void grid_box(const json& g, const json& raw);
  void material();
  void pmb_moduli(const json& m, std::optional<double> E, std::optional<double> K, std::optional<double> nu);
  void lps_moduli(const json& m, std::optional<double> E, std::optional<double> K, std::optional<double> nu);
  void sph_material(const json& raw, const json& m);
  std::string model_name() const { return in.model == "sph" ? "SPH" : "LPS"; }
  void regions();
  void check_region(const std::string& name, const std::string& ptr, bool allow_all);
  void precracks();
  void cohesive_lines();
  std::string cohesive_line_problem(const std::array<double, 3>& a, const std::array<double, 3>& b) const;
  void conditions();
  void k_field(const json& c, const json& raw, const std::string& ptr, PdCondition& bc);
  void body_forces();
  void initial_velocities();
  void run();
  void verlet(const json& r);
  void adr(const json& r);
  void device(const json& r);
  void observe_and_output();
  json resolved() const;
};

PdInput PdInputReader::read() {
  if (!doc.is_object()) throw InputError({{in.file, "", "a JSON object with keys grid, material, run", show(doc)}});
  val.object(doc, top_schema(), "", top);
  take(top, "name", in.name);
  grid();
  material();
  regions();
  precracks();
  cohesive_lines();
  conditions();
  body_forces();
  initial_velocities();
  run();
  observe_and_output();
  if (!val.diags.empty()) throw InputError(val.all());
  in.warnings = val.warnings;
  in.resolved = resolved();
  return in;
}

/// The section `key` as given, when it is there and of its kind.
const json* PdInputReader::section(const char* key) const {
  return top.contains(key) && !top[key].is_null() ? &top[key] : nullptr;
}

/// The objects of the array `key` with their pointers (the top-level pass reported any other item).
std::vector<std::pair<std::string, const json*>> PdInputReader::items(const char* key) const {
  std::vector<std::pair<std::string, const json*>> out;
  if (!doc.contains(key) || !doc[key].is_array()) return out;
  for (std::size_t k = 0; k < doc[key].size(); ++k)
    if (doc[key][k].is_object()) out.emplace_back("/" + std::string(key) + "/" + std::to_string(k), &doc[key][k]);
  return out;
}

/// `raw` checked against `s`: the SI values with the defaults filled in.
json PdInputReader::checked(const json& raw, const Schema& s, const std::string& ptr) {
  json out = json::object();
  val.object(raw, s, ptr, out);
  return out;
}

void PdInputReader::grid() {
  const json* raw = section("grid");
  if (!raw) return;
  if (raw->contains("dimension") && (*raw)["dimension"].is_string()) {
    pd::Dimension dim{};
    if (parse_enum((*raw)["dimension"].get<std::string>(), dim)) d = pd::spatial_dimension(dim);
  }
  const json g = checked(*raw, grid_schema(d), "/grid");
  std::string dim;
  if (take(g, "dimension", dim)) in.grid.dim = enum_from<pd::Dimension>(dim);
  take(g, "horizon_factor", in.grid.horizon_factor);
  if (d == 2)
    take(g, "thickness", in.grid.thickness);
  else if (raw->contains("thickness"))
    val.error("/grid/thickness", "no thickness in 3D (the grid has its own z extent)", show((*raw)["thickness"]));
  std::string pv;
  if (take(g, "partial_volume", pv)) in.grid.partial_volume = enum_from<pd::PartialVolume>(pv);
  take(g, "surface_correction", in.surface_correction);
  take(g, "remove", in.remove);
  grid_box(g, *raw);
  if (val.diags.empty()) check_grid_size(val, in.grid, d, show((*raw)["dx"]));
}

/// The box and the spacing: hi above lo, and every side a whole number of dx.
void PdInputReader::grid_box(const json& g, const json& raw) {
  const bool lo_ok = take_vec(g, "lo", in.grid.lo), hi_ok = take_vec(g, "hi", in.grid.hi);
  const bool dx_ok = take(g, "dx", in.grid.dx);
  if (d == 2) in.grid.hi[2] = 1.0;
  if (!lo_ok || !hi_ok) return;
  const auto& lo = in.grid.lo;
  const auto& hi = in.grid.hi;
  for (int k = 0; k < d; ++k)
    if (!(hi[k] > lo[k])) val.error("/grid/hi/" + std::to_string(k), "a coordinate above lo's", show(raw["hi"]));
  if (!dx_ok) return;  // a bad dx is reported once, not again as every side's misfit
  for (int k = 0; k < d; ++k) {
    const double cells = (hi[k] - lo[k]) / in.grid.dx;
    if (cells > 0 && std::abs(cells - std::round(cells)) > 1e-6 * std::max(1.0, cells))
      val.error("/grid/hi/" + std::to_string(k), "a box side that is a whole number of dx",
                json(hi[k] - lo[k]).dump() + " m = " + json(cells).dump() + " dx");
  }
}

void PdInputReader::material() {
  const json* raw = section("material");
  if (!raw) return;
  const json m = checked(*raw, material_schema(), "/material");
  take(m, "model", in.model);
  const auto E = optional_number(m, "youngs_modulus"), K = optional_number(m, "bulk_modulus");
  const auto nu = optional_number(m, "poisson_ratio");
  if (in.model == "pmb")
    pmb_moduli(*raw, E, K, nu);
  else if (in.model == "lps" || in.model == "sph")
    lps_moduli(*raw, E, K, nu);
  if (in.model == "sph")
    sph_material(*raw, m);
  else
    for (const char* key : {"smoothing_factor", "hourglass", "solid_law"})
      if (raw->contains(key))
        val.error(std::string("/material/") + key, "no " + std::string(key) + " for " + in.model + " (SPH only)",
                  show((*raw)[key]));
  if (in.model == "pmb" && raw->contains("influence"))
    val.error("/material/influence", "no influence function for PMB (LPS only)", show((*raw)["influence"]));
  std::string w;
  if (take(m, "influence", w)) in.influence = enum_from<pd::Influence>(w);
  take(m, "density", in.density);
  if (raw->contains("fracture_energy") && raw->contains("critical_stretch"))
    val.error("/material/critical_stretch", "fracture_energy or critical_stretch, not both",
              show((*raw)["critical_stretch"]));
  take(m, "fracture_energy", in.fracture_energy);
  in.critical_stretch = optional_number(m, "critical_stretch");
}

/// The SPH solid: its support 2h = 2 smoothing_factor dx is the grid's horizon (so the grid takes no
/// horizon_factor or partial_volume of its own); it fails only by cohesive lines (cohesive_lines()).
void PdInputReader::sph_material(const json& raw, const json& m) {
  take(m, "smoothing_factor", in.sph.smoothing_factor);
  take(m, "hourglass", in.sph.hourglass);
  std::string solid_law = "linear";
  take(m, "solid_law", solid_law);
  in.sph.kind = solid_law == "linear" ? sph::SolidLaw::Kind::linear : sph::SolidLaw::Kind::saint_venant_kirchhoff;
  if (raw.contains("critical_stretch"))
    val.error("/material/critical_stretch",
              "no critical_stretch for SPH (its pairs break by a cohesive law: fracture_energy and cohesive_strength)",
              show(raw["critical_stretch"]));
  take(m, "cohesive_strength", in.cohesive_strength);
  if (raw.contains("influence"))
    val.error("/material/influence", "no influence function for SPH (LPS only; SPH weighs pairs by its kernel)",
              show(raw["influence"]));
  const json* g = section("grid");
  for (const char* key : {"horizon_factor", "partial_volume"})
    if (g && g->contains(key))
      val.error(std::string("/grid/") + key,
                std::string("no ") + key + " for SPH (material.smoothing_factor sets the families: the support 2h)",
                show((*g)[key]));
  if (in.sph.kind != sph::SolidLaw::Kind::linear && in.grid.dim == pd::Dimension::plane_stress)
    val.error("/material/solid_law", "\"linear\" in plane stress", "\"saint_venant_kirchhoff\"");
  in.grid.horizon_factor = 2.0 * in.sph.smoothing_factor;
  in.grid.partial_volume = pd::PartialVolume::none;
}

/// Bond-based PMB has one Poisson's ratio per dimension; the modulus is E, or K in 3D.
void PdInputReader::pmb_moduli(const json& m, std::optional<double> E, std::optional<double> K,
                               std::optional<double> nu) {
  const double nu_pmb = pd::pmb_poisson_ratio(in.grid.dim);
  if (nu && std::abs(*nu - nu_pmb) > 1e-12)
    val.error("/material/poisson_ratio",
              "no Poisson's ratio, or " + std::string(nu_pmb > 0.3 ? "1/3" : "1/4") + ": bond-based PMB in " +
                  pd::dimension_name(in.grid.dim) + " has only that one (use \"lps\")",
              show(m["poisson_ratio"]));
  in.poisson_ratio = nu_pmb;
  if (E && K) val.error("/material/bulk_modulus", "youngs_modulus or bulk_modulus, not both", show(m["bulk_modulus"]));
  if (K && d == 2) val.error("/material/bulk_modulus", "youngs_modulus in 2D", "bulk_modulus");
  if (E)
    in.youngs_modulus = *E;
  else if (K)
    in.youngs_modulus = 3.0 * *K * (1.0 - 2.0 * nu_pmb);
  else if (!(m.contains("youngs_modulus") || m.contains("bulk_modulus")))
    val.error("/material/youngs_modulus", "youngs_modulus (or bulk_modulus in 3D)", "nothing");
}

/// State-based LPS takes any Poisson's ratio (below 1/2 outside plane stress) and E or K.
void PdInputReader::lps_moduli(const json& m, std::optional<double> E, std::optional<double> K,
                               std::optional<double> nu) {
  if (!nu) {
    if (!m.contains("poisson_ratio"))
      val.error("/material/poisson_ratio", "a Poisson's ratio (" + model_name() + " takes any)", "nothing");
  } else {
    in.poisson_ratio = *nu;
    // LPS in plane stress takes 1/2 itself; the SPH solid's Lame constants need nu < 1/2 everywhere
    if ((in.grid.dim != pd::Dimension::plane_stress || in.model == "sph") && !(*nu < 0.5))
      val.error("/material/poisson_ratio", "a Poisson's ratio below 1/2", show(m["poisson_ratio"]));
  }
  if (E && K) val.error("/material/bulk_modulus", "youngs_modulus or bulk_modulus, not both", show(m["bulk_modulus"]));
  if (E)
    in.youngs_modulus = *E;
  else if (K && nu)
    in.youngs_modulus = 3.0 * *K * (1.0 - 2.0 * *nu);
  else if (!(m.contains("youngs_modulus") || m.contains("bulk_modulus")))
    val.error("/material/youngs_modulus", "youngs_modulus or bulk_modulus", "nothing");
}

void PdInputReader::regions() {
  if (const json* regs = section("regions"))
    for (const auto& [name, raw] : regs->items()) {
      const std::string p = "/regions/" + escape_pointer_key(name);
      if (name == "all") val.error(p, "another name (\"all\" means every point)", "\"all\"");
      const json r = checked(raw, region_schema(d), p);
      if (!raw.is_object()) continue;
      PdRegion reg;
      reg.name = name;
      std::array<double, 3> lo{-INFINITY, -INFINITY, -INFINITY}, hi{INFINITY, INFINITY, INFINITY};
      take_vec(r, "lo", lo);
      take_vec(r, "hi", hi);
      reg.box = {lo, hi};
      take(r, "outside", reg.outside);
      in.regions.push_back(reg);
    }
  for (std::size_t k = 0; k < in.remove.size(); ++k)
    check_region(in.remove[k], "/grid/remove/" + std::to_string(k), false);
  take(top, "no_fail", in.no_fail);
  for (std::size_t k = 0; k < in.no_fail.size(); ++k)
    check_region(in.no_fail[k], "/no_fail/" + std::to_string(k), false);
}

void PdInputReader::check_region(const std::string& name, const std::string& ptr, bool allow_all) {
  if (allow_all && (name.empty() || name == "all")) return;
  if (in.region(name)) return;
  std::vector<std::string> names;
  for (const auto& g : in.regions) names.push_back(g.name);
  const std::string near = nearest(name, names);
  val.error(ptr, "the name of a region in /regions" + (near.empty() ? "" : " (did you mean \"" + near + "\"?)"),
            "\"" + name + "\"");
}

void PdInputReader::precracks() {
  for (const auto& [p, raw] : items("precracks")) {
    const json c = checked(*raw, precrack_schema(d), p);
    PdPrecrack pc;
    pc.plane = d == 3;
    take_vec(c, pc.plane ? "origin" : "from", pc.a);
    take_vec(c, pc.plane ? "edge1" : "to", pc.b);
    if (pc.plane) take_vec(c, "edge2", pc.c);
    in.precracks.push_back(pc);
  }
}

/// Why a cohesive line from a to b cannot hold pairs on the grid ("" when it can): it must have a length,
/// run along x or y, lie between two rows (columns) of points, where the bonds straight across it are,
/// and meet the grid's box.
std::string PdInputReader::cohesive_line_problem(const std::array<double, 3>& a, const std::array<double, 3>& b) const {
  if (a[0] != b[0] && a[1] != b[1]) return "a segment along x or along y (its ends share x or y)";
  if (a[0] == b[0] && a[1] == b[1]) return "a segment of some length (its ends differ)";
  const int across = a[1] == b[1] ? 1 : 0, along = 1 - across;  // the line's fixed coordinate, and its run
  const double dx = in.grid.dx, c = a[across];
  if (!(dx > 0.0)) return "";  // the grid's own problem
  const double cells = (c - in.grid.lo[static_cast<std::size_t>(across)]) / dx - 0.5;
  if (std::fabs(cells - std::round(cells)) < 0x1p-30)
    return std::string("a line between two ") + (across == 1 ? "rows" : "columns") +
           " of points (on a cell boundary): this one runs through the points' centres and crosses no pair "
           "straight across it";
  const auto lo = in.grid.lo, hi = in.grid.hi;
  const double from = std::min(a[along], b[along]), to = std::max(a[along], b[along]);
  if (c <= lo[static_cast<std::size_t>(across)] || c >= hi[static_cast<std::size_t>(across)] ||
      to <= lo[static_cast<std::size_t>(along)] || from >= hi[static_cast<std::size_t>(along)])
    return "a line that meets the grid's box (grid.lo to grid.hi)";
  return "";
}

/// SPH fracture: segments along x or y in 2D, with the material's fracture_energy and cohesive_strength
/// (all three, or none of them).
void PdInputReader::cohesive_lines() {
  for (const auto& [p, raw] : items("cohesive_lines")) {
    if (d != 2) {
      val.error(p, "no cohesive lines in 3D (2D grids only)", show(*raw));
      continue;
    }
    const json c = checked(*raw, precrack_schema(2), p);
    std::array<double, 3> a{}, b{};
    take_vec(c, "from", a);
    take_vec(c, "to", b);
    if (const std::string why = cohesive_line_problem(a, b); !why.empty())
      val.error(p, why, show(*raw));
    else
      in.cohesive_lines.push_back({a[0], a[1], b[0], b[1]});
  }
  const bool lines =
      doc.contains("cohesive_lines") && doc["cohesive_lines"].is_array() && !doc["cohesive_lines"].empty();
  const json* m = section("material");
  if (!m || !m->is_object()) return;
  if (lines && in.model != "sph")
    val.error("/cohesive_lines", "no cohesive lines for " + in.model + " (SPH only)", show(doc["cohesive_lines"]));
  if (in.model != "sph") {
    if (m->contains("cohesive_strength"))
      val.error("/material/cohesive_strength", "no cohesive_strength for " + in.model + " (SPH only)",
                show((*m)["cohesive_strength"]));
    return;
  }
  if (lines && in.fracture_energy > 0.0 && in.cohesive_strength > 0.0 && in.grid.dx > 0.0 && in.youngs_modulus > 0.0) {
    specimens::SphOptions o = in.sph;
    o.poisson_ratio = in.poisson_ratio;
    try {
      (void)specimens::cohesive_pair_law(o.law(in.youngs_modulus, in.grid.dim), in.grid.dx, in.grid.thickness,
                                         in.cohesive_strength, in.fracture_energy);
    } catch (const std::invalid_argument& e) {
      val.error("/material/cohesive_strength",
                "a strength at which a pair softens before it separates (2 M G0 / sigma_c^2 > dx, M = lambda + 2 mu)",
                e.what());
    }
  }
  for (const char* key : {"fracture_energy", "cohesive_strength"})
    if (lines != m->contains(key))
      val.error(lines ? "/material" : std::string("/material/") + key,
                lines ? std::string("the cohesive lines' ") + key +
                            " (fracture_energy, cohesive_strength and "
                            "cohesive_lines go together)"
                      : std::string("no ") + key + " without cohesive_lines (SPH breaks pairs only across them)",
                lines ? "nothing" : show((*m)[key]));
}

void PdInputReader::conditions() {
  for (const auto& [p, raw] : items("boundary_conditions")) {
    const bool kf = raw->value("type", json()) == json("k_field");
    const json c = checked(*raw, kf ? kfield_schema() : motion_schema(d), p);
    PdCondition bc;
    take(c, "region", bc.region);
    if (!bc.region.empty()) check_region(bc.region, p + "/region", false);
    take(c, "ramp_time", bc.ramp_time);
    if (kf) {
      k_field(c, *raw, p, bc);
    } else {
      std::string type;
      take(c, "type", type);
      bc.kind = type == "velocity" ? pd::PrescribedMotion::Kind::velocity : pd::PrescribedMotion::Kind::displacement;
      take_vec(c, "value", bc.value, &bc.active);
    }
    in.conditions.push_back(bc);
  }
}

/// A K-field condition: in-plane displacements of the crack-tip field on a 2D grid.
void PdInputReader::k_field(const json& c, const json& raw, const std::string& p, PdCondition& bc) {
  if (d != 2) val.error(p + "/type", "a 2D grid for a K field (plane stress or plane strain)", "\"k_field\" in 3D");
  bc.k_field = true;
  bc.kind = pd::PrescribedMotion::Kind::displacement;
  bc.active = {true, true, false};
  take(c, "KI", bc.KI);
  take(c, "KII", bc.KII);
  if (!raw.contains("KI") && !raw.contains("KII")) val.error(p + "/KI", "KI and/or KII [Pa sqrt(m)]", "neither");
  take_vec(c, "tip", bc.tip);
  take(c, "crack_angle", bc.crack_angle);
}

void PdInputReader::body_forces() {
  for (const auto& [p, raw] : items("body_forces")) {
    const json c = checked(*raw, body_force_schema(d), p);
    PdCondition bf;
    take(c, "region", bf.region);
    check_region(bf.region, p + "/region", true);
    take_vec(c, "value", bf.value);
    in.body_forces.push_back(bf);
  }
}

void PdInputReader::initial_velocities() {
  for (const auto& [p, raw] : items("initial_velocity")) {
    const json c = checked(*raw, initial_velocity_schema(d), p);
    PdInitialVelocity iv;
    take(c, "region", iv.region);
    check_region(iv.region, p + "/region", true);
    take_vec(c, "value", iv.value);
    if (!raw->contains("value") && !raw->contains("gradient"))
      val.error(p + "/value", "a velocity (and/or a gradient)", "nothing");
    if (raw->contains("gradient")) {
      iv.linear = true;
      const Field row = numbers("row", static_cast<std::size_t>(d), true);
      if (c.contains("gradient") && c["gradient"].is_array())
        for (std::size_t a = 0; a < c["gradient"].size(); ++a)
          take_vec(json{{"row", val.value(c["gradient"][a], row, p + "/gradient/" + std::to_string(a))}}, "row",
                   iv.gradient[a]);
      take_vec(c, "origin", iv.origin);
    }
    in.initial_velocities.push_back(iv);
  }
}

void PdInputReader::run() {
  const json* raw = section("run");
  if (!raw) return;
  const json which = raw->value("integrator", json());
  if (which != json("verlet") && which != json("adr")) {  // nothing else can be checked
    json only = json::object();
    if (raw->contains("integrator")) only["integrator"] = which;
    checked(only, integrator_schema(), "/run");
    return;
  }
  in.integrator = which.get<std::string>();
  if (in.integrator == "verlet")
    verlet(checked(*raw, verlet_schema(), "/run"));
  else
    adr(checked(*raw, adr_schema(), "/run"));
}

void PdInputReader::verlet(const json& r) {
  take_count(r, "steps", in.verlet.steps);
  in.time_step = optional_number(r, "time_step");
  take(r, "safety_factor", in.safety_factor);
  take(r, "allow_unstable_time_step", in.allow_unstable_time_step);
  if (!take_count(r, "output_every", in.verlet.output_every))
    in.verlet.output_every = std::max<std::size_t>(1, in.verlet.steps / 100);
  take(r, "fracture", in.verlet.fracture);
  device(r);
}

void PdInputReader::device(const json& r) {
  take(r, "device", in.device);
  if (in.device == "cuda" && in.model == "sph")
    val.error("/run/device", "\"cpu\" for SPH (the device loops run peridynamics)", "\"cuda\"");
  if (in.device == "cuda" && !TOUGHNESS_HAVE_CUDA)
    val.error("/run/device",
              "a build with CUDA for \"cuda\" (configure with -DTOUGHNESS_ENABLE_CUDA=ON; this build has none)",
              "\"cuda\"");
}

void PdInputReader::adr(const json& r) {
  take_count(r, "load_steps", in.adr.load_steps);
  take_count(r, "max_iterations", in.adr.max_iterations);
  take(r, "tolerance", in.adr.tolerance);
  take_count(r, "settle_iterations", in.adr.settle_iterations);
  take(r, "density_scale", in.adr.density_scale);
  take(r, "fracture", in.adr.fracture);
  device(r);
  for (std::size_t k = 0; k < in.conditions.size(); ++k)
    if (in.conditions[k].kind == pd::PrescribedMotion::Kind::velocity)
      val.error("/boundary_conditions/" + std::to_string(k) + "/type",
                "\"displacement\" (ADR ramps displacements to their values over the load steps)", "\"velocity\"");
}

void PdInputReader::observe_and_output() {
  if (const json* raw = section("observe")) {
    const json ob = checked(*raw, observe_schema(d), "/observe");
    take(ob, "regions", in.observe);
    for (std::size_t k = 0; k < in.observe.size(); ++k)
      check_region(in.observe[k], "/observe/regions/" + std::to_string(k), false);
    std::array<double, 3> dir = in.crack_direction;
    if (take_vec(ob, "crack_direction", dir)) {
      const double n = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
      if (!(n > 0))
        val.error("/observe/crack_direction", "a non-zero direction", show((*raw)["crack_direction"]));
      else
        for (auto& x : dir) x /= n;
    }
    in.crack_direction = dir;
    take(ob, "crack_damage_threshold", in.crack_damage_threshold);
  }
  if (const json* raw = section("output")) {
    const json out = checked(*raw, output_schema(), "/output");
    take(out, "fields", in.write_fields);
    take_count(out, "snapshots_every", in.snapshots_every);
  }
  // Verlet records (and so can snapshot) only every run.output_every steps
  if (in.snapshots_every > 0 && in.integrator == "verlet" && in.verlet.output_every > 0 &&
      in.snapshots_every % in.verlet.output_every != 0)
    val.error("/output/snapshots_every",
              "a multiple of run.output_every (" + std::to_string(in.verlet.output_every) + ")",
              std::to_string(in.snapshots_every));
  if (in.snapshots_every > 0 && !in.write_fields)
    val.error("/output/snapshots_every", "no snapshots without fields (output.fields is false)",
              std::to_string(in.snapshots_every));
}

/// The input as it ran, with the defaults filled in.
json PdInputReader::resolved() const {
  json res = doc;
  res["grid"]["horizon_factor"] = in.grid.horizon_factor;
  res["grid"]["partial_volume"] = name_of(in.grid.partial_volume);
  res["grid"]["surface_correction"] = in.surface_correction;
  res["material"]["youngs_modulus"] = in.youngs_modulus;
  res["material"]["poisson_ratio"] = in.poisson_ratio;
  if (in.model == "sph") {
    res["grid"].erase("partial_volume");
    res["material"]["smoothing_factor"] = in.sph.smoothing_factor;
    res["material"]["hourglass"] = in.sph.hourglass;
    res["material"]["solid_law"] = in.sph.kind == sph::SolidLaw::Kind::linear ? "linear" : "saint_venant_kirchhoff";
  }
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
  res["run"]["device"] = in.device;
  res["output"]["fields"] = in.write_fields;
  res["output"]["snapshots_every"] = in.snapshots_every;
  return res;
}

}  // namespace

PdInput parse_pd_input(const json& doc, const std::string& file) { return PdInputReader(doc, file).read(); }

PdInput load_pd_input(const std::string& path) {
  return parse_pd_input(parse_json_text(read_input_file(path), path), path);
}

}  // namespace toughness::studies
