#include "analysis/fracture.hpp"

#include <Eigen/Dense>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <variant>

#include "analysis/brick_case.hpp"
#include "analysis/linear_fracture.hpp"
#include "analysis/pd_case.hpp"
#include "brick_mortar/assembly.hpp"
#include "brick_mortar/homogenize.hpp"
#include "brick_mortar/laws/bilinear_cohesive.hpp"
#include "brick_mortar/laws/epp_shear.hpp"
#include "brick_mortar/laws/exponential_cohesive.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"
#include "brick_mortar/load_ramp.hpp"
#include "core/linear_solve.hpp"
#include "specimens/handbook.hpp"
#include "specimens/kfield.hpp"
#include "specimens/sent.hpp"

namespace toughness::studies {

using nlohmann::json;
namespace bm = toughness::brick_mortar;

namespace {

struct Solve {
  CaseSpecimen specimen;
  core::LinearSolution solution;
  std::vector<double> interface_energy;  ///< per lattice interface (0 where cut)
  std::vector<double> onset_ratio;       ///< per lattice interface: largest d_eff / d_0 over its Gauss points
  double onset = 0.0;                    ///< largest onset ratio of the mortar near the tip(s)
  int onset_interface = -1;              ///< lattice index of that interface
  double onset_radius = 0.0;             ///< the candidates' distance from a tip
  double reaction = 0.0;
  double seconds = 0.0;
};

/// Elastic-brittle onset (docs/physics.md section 4, initiation): with the strength sigma_c a mortar Gauss point
/// starts to fail when its onset ratio reaches 1 (LinearElasticMortar::onset_ratio, the bilinear law's onset). In a
/// linear solve every separation scales with the load, so the onset load factor is 1 / (largest d_eff / d_0).
/// Candidates are the mortar interfaces within half the distance from a crack tip to the nearest loaded particle:
/// rollers, pins and grips concentrate stress that a real test spreads over a contact, and initiation is asked for
/// ahead of the pre-crack.
void brittle_onset(const BrickCase& c, const bm::BrickSystem<bm::LinearElasticMortar>& sys, Solve& s) {
  const auto& lattice = s.specimen.base.lattice;
  const auto& B = lattice.particles;
  const auto& F = lattice.interfaces;
  double near = 1e300;
  for (int dof : s.specimen.load.dofs) {
    const auto i = static_cast<std::size_t>(dof / 3);
    for (const auto& t : s.specimen.tips) near = std::min(near, std::hypot(B.cx[i] - t[0], B.cy[i] - t[1]));
  }
  s.onset_radius = 0.5 * near;
  s.onset_ratio.assign(F.size(), 0.0);
  const core::GaussRule rule = core::gauss_legendre(sys.gauss_points());
  const double* q = s.solution.q.data();
  for (std::size_t k = 0; k < sys.num_interfaces(); ++k) {
    if (sys.kind(k) == bm::JointKind::link) continue;
    const auto li = static_cast<std::size_t>(sys.lattice_interface(k));
    const auto& law = sys.laws().of(F.law[li]);
    double dn[core::kMaxGaussPoints], dt[core::kMaxGaussPoints];
    bm::interface_gaps(sys.geometry(k), rule, q + 3 * sys.brick_a(k), q + 3 * sys.brick_b(k), dn, dt);
    double r = 0.0;
    for (int g = 0; g < rule.n; ++g) r = std::max(r, law.onset_ratio(dn[g], dt[g], c.law.strength));
    s.onset_ratio[li] = r;
    const double xm = 0.5 * (F.x0[li] + F.x1[li]), ym = 0.5 * (F.y0[li] + F.y1[li]);
    bool candidate = false;
    for (const auto& t : s.specimen.tips) candidate = candidate || std::hypot(xm - t[0], ym - t[1]) <= s.onset_radius;
    if (candidate && r > s.onset) {
      s.onset = r;
      s.onset_interface = static_cast<int>(li);
    }
  }
}

Solve solve(const BrickCase& c, double crack_length, const core::Exec& exec, bool keep_fields) {
  const auto t0 = std::chrono::steady_clock::now();
  Solve s;
  s.specimen = build_case_specimen(c, crack_length);
  const auto& lattice = s.specimen.base.lattice;
  const bm::MortarLaws<bm::LinearElasticMortar> laws{c.bed_elastic(), c.head_elastic()};
  const bm::BrickSystem<bm::LinearElasticMortar> system(lattice, laws, c.solver.gauss_points, s.specimen.thickness,
                                                        exec, c.brick_elasticity());
  const std::vector<double> reference(system.num_dofs(), 0.0);
  s.solution = core::solve_linear(system.hessian(reference.data()), s.specimen.constraints());
  s.reaction = s.specimen.reaction(s.solution.reactions);
  if (keep_fields) {
    const auto e = system.linearized_interface_energies(s.solution.q.data());
    s.interface_energy.assign(lattice.interfaces.size(), 0.0);
    for (std::size_t k = 0; k < e.size(); ++k)
      s.interface_energy[static_cast<std::size_t>(system.lattice_interface(k))] = e[k];
  }
  if (c.law.brittle()) brittle_onset(c, system, s);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

std::string pointer_of(const BrickCase& c, const std::string& field) {
  if (field == "architecture") return "/material";
  if (const DcbSpec* d = c.dcb())
    return field == "crack_length" && d->crack_from_ratio ? "/specimen/a_over_h" : "/specimen/" + field;
  const StandardSpec& st = *c.standard();
  if (field == "crack_length") return st.crack_from_ratio ? "/specimen/a_over_w" : "/specimen/crack_length";
  if (field == "height") {
    const char* key = specimens::standard_type_info(st.parameters.type).height_key;
    return std::string("/specimen/") + (*key ? key : "width");
  }
  return "/specimen/" + field;
}

/// The specimen checks of the case's type with its crack at `crack_length`; builds nothing.
std::vector<specimens::SpecimenProblem> check_specimen(const BrickCase& c, double crack_length) {
  if (const DcbSpec* d = c.dcb()) {
    auto p = d->parameters;
    p.crack_length = crack_length;
    return specimens::check_dcb(c.arch, p);
  }
  auto p = c.standard()->parameters;
  p.crack_length = crack_length;
  return specimens::check_standard(c.arch, p);
}

/// The solves behind the compliance fit, in increasing crack length: a1 - da, a1, a2 = a1 + da and
/// a2 + da (da one brick period); only a1 and a2 where a crack one period shorter or longer does not fit
/// the specimen (`why` says which).
struct ComplianceFit {
  std::vector<double> a, P, C, U, seconds;
  std::string why;
};

ComplianceFit compliance_fit(const BrickCase& c, const core::Exec& exec, const Solve& s1, const Solve& s2) {
  const double p = c.arch.period(), a1 = s1.specimen.base.crack_length, a2 = s2.specimen.base.crack_length;
  ComplianceFit f;
  auto extra = [&](double a, const char* which) -> std::optional<Solve> {
    if (a > 0.0 && check_specimen(c, a).empty()) {
      try {
        Solve s = solve(c, a, exec, false);
        const double cut = s.specimen.base.crack_length;
        if (cut < a1 || cut > a2) return s;
      } catch (const std::invalid_argument&) {  // the shorter crack cuts no interface
      }
    }
    f.why = std::string("no room for a crack one brick period ") + which + ": no G_compliance_fit";
    return std::nullopt;
  };
  const auto s0 = extra(a1 - p, "shorter");
  const auto s3 = s0 ? extra(a2 + p, "longer") : std::nullopt;
  std::vector<const Solve*> all{&s1, &s2};
  if (s0 && s3) all = {&*s0, &s1, &s2, &*s3};
  const double delta = s1.specimen.load.unit_displacement;
  for (const Solve* s : all) {
    f.a.push_back(s->specimen.base.crack_length);
    f.P.push_back(s->reaction);
    f.C.push_back(delta / s->reaction);
    f.U.push_back(s->solution.energy);
    f.seconds.push_back(s->seconds);
  }
  return f;
}

/// dC/da at x of the least-squares quadratic through the points (a_i, C_i), in the variable
/// t = (a - x) / scale so that the normal equations stay well conditioned.
double fitted_slope(const std::vector<double>& a, const std::vector<double>& C, double x, double scale) {
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double t = (a[i] - x) / scale;
    const Eigen::Vector3d phi(1.0, t, t * t);
    N += phi * phi.transpose();
    r += phi * C[i];
  }
  return N.ldlt().solve(r)(1) / scale;
}

}  // namespace

std::vector<CaseProblem> check_case(const json& parameters, CaseSize* size) {
  if (is_pd_case(parameters)) return check_pd_case(parameters, size);
  std::vector<CaseProblem> out;
  const BrickCase c = read_brick_case(parameters);
  if (const auto msg = c.arch.check(); !msg.empty()) out.push_back({"/material", "a valid architecture", msg});
  for (const auto& p : check_material_and_solver(c)) out.push_back({p.pointer, p.expected, p.found});
  if (!out.empty()) return out;
  const double a = requested_crack_length(c);
  for (const auto& p : check_specimen(c, a))
    out.push_back({pointer_of(c, p.field), "a specimen that fits the architecture", p.message});
  if (!out.empty()) return out;
  const CaseSize sz = brick_case_size(c);
  if (size) *size = sz;
  if (const auto why = size_problem(sz); !why.empty())
    out.push_back({c.dcb() ? "/specimen/length" : "/specimen/width",
                   "a specimen whose lattice fits in this machine's memory (check the unit)", why});
  if (!out.empty() || c.solver.type != SolverType::linear) return out;
  // the crack-extension route cuts one more brick period beyond the crack as cut, which the lattice may
  // put up to half a brick beyond the requested tip
  for (const auto& p : check_specimen(c, a + c.arch.period() + 0.5 * c.arch.brick_length))
    if (p.field == "crack_length")
      out.push_back(
          {pointer_of(c, p.field), "room to extend the crack by one brick period for the energy route", p.message});
  return out;
}

double expected_cost(const json& parameters, const CaseSize& size) {
  SolverType type = SolverSpec{}.type;
  if (parameters.contains("solver")) parse_enum(parameters["solver"].value("type", name_of(type)), type);
  return std::pow(size.particles, 1.25) * (type == SolverType::linear ? 1.0 : 30.0);
}

std::vector<IgnoredOption> ignored_options(const json& parameters,
                                           const std::function<bool(const std::string&)>& given) {
  std::vector<IgnoredOption> out;
  const json& solver = parameters.at("solver");
  const SolverSpec d;
  SolverType type = d.type;
  Initiation initiation = d.initiation;
  parse_enum(solver.value("type", name_of(d.type)), type);
  parse_enum(solver.value("initiation", name_of(d.initiation)), initiation);
  const bool pd = is_pd_case(parameters);
  if (pd && given("/specimen/orientation") && parameters.at("specimen").value("orientation", 0.0) != 0.0)
    out.push_back({"/specimen/orientation", "a peridynamic or SPH solid is isotropic: it has no brick orientation"});
  if (type == SolverType::linear) {
    for (const char* k : {"stop", "tangent", "initiation", "crack_advance", "force_tolerance", "initial_increment",
                          "max_increment", "max_iterations"})
      if (given(std::string("/solver/") + k))
        out.push_back({std::string("/solver/") + k,
                       "applies to a load ramp (solver type newton, fire or "
                       "monte_carlo), not to the linear solver"});
    return out;
  }
  if (type != SolverType::newton && given("/solver/tangent"))
    out.push_back({"/solver/tangent", "applies to the newton solver only, not to " + name_of(type)});
  if (initiation != Initiation::crack_advance && given("/solver/crack_advance"))
    out.push_back({"/solver/crack_advance", "applies only with \"initiation\": \"crack_advance\""});
  return out;
}

std::vector<Column> lattice_fields(const bm::BrickLattice& lattice, const std::vector<double>& q,
                                   std::vector<Column> extra) {
  const auto& b = lattice.particles;
  const auto& f = lattice.interfaces;
  Column u{"brick_u", "m", {}}, v{"brick_v", "m", {}}, th{"brick_theta", "rad", {}};
  for (std::size_t i = 0; i < b.size(); ++i) {
    u.values.push_back(q[3 * i]);
    v.values.push_back(q[3 * i + 1]);
    th.values.push_back(q[3 * i + 2]);
  }
  std::vector<double> kind(f.size()), intact(f.size());
  for (std::size_t k = 0; k < f.size(); ++k) {
    kind[k] = static_cast<double>(static_cast<int>(f.kind[k]));
    intact[k] = f.intact[k];
  }
  std::vector<Column> out{{"brick_x", "m", b.cx},
                          {"brick_y", "m", b.cy},
                          {"brick_length", "m", b.length},
                          {"brick_thickness", "m", b.thickness},
                          u,
                          v,
                          th,
                          {"interface_x0", "m", f.x0},
                          {"interface_y0", "m", f.y0},
                          {"interface_x1", "m", f.x1},
                          {"interface_y1", "m", f.y1},
                          {"interface_kind", "", kind},
                          {"interface_intact", "", intact}};
  for (auto& c : extra) out.push_back(std::move(c));
  return out;
}

void window_fields(CaseResult& r, double radius) {
  if (r.fields.empty() || !r.summary.contains("crack_tip_x")) return;
  std::vector<std::array<double, 2>> tips{
      {r.summary["crack_tip_x"].get<double>(), r.summary["crack_tip_y"].get<double>()}};
  if (r.summary.contains("crack_tip_left_x"))
    tips.push_back({r.summary["crack_tip_left_x"].get<double>(), r.summary["crack_tip_left_y"].get<double>()});
  auto column = [&](const char* name) -> const std::vector<double>* {
    for (const auto& c : r.fields)
      if (c.name == name) return &c.values;
    return nullptr;
  };
  auto near = [&](double x, double y) {
    for (const auto& t : tips)
      if (std::hypot(x - t[0], y - t[1]) <= radius) return true;
    return false;
  };
  if (const auto* px = column("point_x"), *py = column("point_y"); px && py) {  // a peridynamic grid
    std::vector<std::size_t> keep;
    for (std::size_t i = 0; i < px->size(); ++i)
      if (near((*px)[i], (*py)[i])) keep.push_back(i);
    const std::size_t n = px->size();
    Column pi{"point_index", "", {}};
    for (auto i : keep) pi.values.push_back(static_cast<double>(i));
    for (auto& c : r.fields) {
      if (c.values.size() != n || c.name.rfind("point_", 0) != 0) continue;
      std::vector<double> v;
      for (auto i : keep) v.push_back(c.values[i]);
      c.values = std::move(v);
    }
    r.fields.push_back(std::move(pi));
    r.set("field_window", radius, "m");
    return;
  }
  const auto *bx = column("brick_x"), *by = column("brick_y"), *x0 = column("interface_x0"),
             *y0 = column("interface_y0"), *x1 = column("interface_x1"), *y1 = column("interface_y1");
  if (!bx || !by || !x0 || !y0 || !x1 || !y1) return;
  std::vector<std::size_t> keep_b, keep_i;
  for (std::size_t i = 0; i < bx->size(); ++i)
    if (near((*bx)[i], (*by)[i])) keep_b.push_back(i);
  for (std::size_t k = 0; k < x0->size(); ++k)
    if (near(0.5 * ((*x0)[k] + (*x1)[k]), 0.5 * ((*y0)[k] + (*y1)[k]))) keep_i.push_back(k);
  const std::size_t nb = bx->size(), ni = x0->size();
  Column bi{"brick_index", "", {}}, ii{"interface_index", "", {}};
  for (auto i : keep_b) bi.values.push_back(static_cast<double>(i));
  for (auto k : keep_i) ii.values.push_back(static_cast<double>(k));
  for (auto& c : r.fields) {
    const std::vector<std::size_t>* keep = c.values.size() == nb && c.name.rfind("brick_", 0) == 0       ? &keep_b
                                           : c.values.size() == ni && c.name.rfind("interface_", 0) == 0 ? &keep_i
                                                                                                         : nullptr;
    if (!keep) continue;
    std::vector<double> v;
    v.reserve(keep->size());
    for (auto i : *keep) v.push_back(c.values[i]);
    c.values = std::move(v);
  }
  r.fields.push_back(std::move(bi));
  r.fields.push_back(std::move(ii));
  r.set("field_window", radius, "m");
}

double CaseSpecimen::reaction(const std::vector<double>& reactions) const {
  double P = 0.0;
  for (std::size_t i = 0; i < load.reaction_weights.size(); ++i)
    if (load.reaction_weights[i] != 0.0) P += load.reaction_weights[i] * reactions[i];
  return P;
}

double requested_crack_length(const BrickCase& c) {
  return std::visit([](const auto& s) { return s.parameters.crack_length; }, c.specimen);
}

namespace {

/// The ends of the cut: the removed interfaces' mid-plane end points with the largest x (and, for a crack
/// that does not start at an edge, the smallest).
std::vector<std::array<double, 2>> crack_tips(const bm::BrickLattice& lattice, bool two) {
  const auto& F = lattice.interfaces;
  std::array<double, 2> hi{-1e300, 0.0}, lo{1e300, 0.0};
  for (std::size_t k = 0; k < F.size(); ++k) {
    if (F.intact[k] || F.kind[k] == bm::JointKind::link) continue;
    for (const auto& [x, y] : {std::pair{F.x0[k], F.y0[k]}, std::pair{F.x1[k], F.y1[k]}}) {
      if (x > hi[0]) hi = {x, y};
      if (x < lo[0]) lo = {x, y};
    }
  }
  if (hi[0] < -1e299) return {};
  if (two) return {lo, hi};
  return {hi};
}

/// A DCB (specimens::build_dcb).
CaseSpecimen dcb_case_specimen(const BrickCase& c, const DcbSpec& spec, double crack_length) {
  CaseSpecimen s;
  auto p = spec.parameters;
  p.crack_length = crack_length;
  const auto d = specimens::build_dcb(c.arch, p);
  s.base = d.base;
  s.load = specimens::dcb_load_pattern(d, c.opening);
  s.thickness = p.thickness;
  s.arm_height = d.arm_height;
  s.load_line = d.load_line;
  s.geometry = {{"a_over_h", d.base.crack_length / d.arm_height}, {"length", p.length}, {"arm_height", d.arm_height}};
  return s;
}

/// A standard specimen on the oriented lattice (specimens::build_standard).
CaseSpecimen standard_case_specimen(const BrickCase& c, const StandardSpec& spec, double crack_length) {
  CaseSpecimen s;
  auto p = spec.parameters;
  p.crack_length = crack_length;
  const auto st = specimens::build_standard(c.arch, p);
  s.base = st.base;
  specimens::StandardLoad load;
  load.opening = c.opening;
  if (p.type == specimens::StandardType::kfield) {
    load.stress_intensity = spec.stress_intensity;
    load.compliance = specimen_compliance(c);
    s.applied_k = spec.stress_intensity;
  }
  // the K field stays centred on the requested tip when the crack is extended for the energy route
  s.load = specimens::standard_load_pattern(st, spec.parameters, load);
  s.thickness = p.thickness;
  s.handbook_k_per_load = specimens::handbook_k_per_load(p, s.base.crack_length);
  s.geometry = {{"a_over_w", s.base.crack_length / p.width}, {"width", p.width}, {"height", st.outline.height}};
  if (specimens::standard_type_info(p.type).bend_beam) s.geometry.push_back({"span", st.outline.span});
  if (specimens::standard_type_info(p.type).inner_span) s.geometry.push_back({"inner_span", st.outline.inner_span});
  return s;
}

}  // namespace

CaseSpecimen build_case_specimen(const BrickCase& c, double crack_length) {
  CaseSpecimen s =
      c.dcb() ? dcb_case_specimen(c, *c.dcb(), crack_length) : standard_case_specimen(c, *c.standard(), crack_length);
  s.tips = crack_tips(s.base.lattice,
                      c.standard() && specimens::standard_outline(c.standard()->parameters).interior_crack());
  return s;
}

void set_tips(CaseResult& r, const CaseSpecimen& s) { record_tips(r, s.tips); }

ElasticComplianceSlope elastic_compliance_slope(const BrickCase& c, const core::Exec& exec, double a) {
  const Solve s1 = solve(c, a >= 0.0 ? a : requested_crack_length(c), exec, false);
  const Solve s2 = solve(c, s1.specimen.base.crack_length + c.arch.period(), exec, false);
  const double delta = s1.specimen.load.unit_displacement;
  const ElasticComplianceSlope e{s1.specimen.base.crack_length, s2.specimen.base.crack_length, delta / s1.reaction,
                                 delta / s2.reaction};
  if (!(e.a2 > e.a1)) throw std::runtime_error("crack extension cut no further interface");
  return e;
}

specimens::PlaneCompliance specimen_compliance(const BrickCase& c) {
  const bm::Homogenized h = bm::homogenize(c.arch, c.bed_elastic(), c.head_elastic(), c.brick_elasticity(), 2);
  specimens::PlaneCompliance S;
  S.a11 = h.a11;
  S.a22 = h.a22;
  S.a12 = h.a12;
  S.a66 = h.a66;
  S.a16 = h.a16;
  S.a26 = h.a26;
  // the lattice axes are the specimen axes turned by +orientation: the specimen axes are the lattice
  // axes turned by -orientation
  const double angle = c.orientation();
  return angle == 0.0 ? S : S.rotated(-angle);
}

double anisotropic_g_per_k2(const BrickCase& c) {
  return specimens::energy_release_rate_anisotropic(specimen_compliance(c), 1.0, 0.0);
}

namespace {

/// Beam theory for the DCB with the architecture's homogenised moduli: the arms are cantilevers from the
/// pins' load line, built in at the crack tip plus the root-rotation length chi h of an orthotropic DCB
/// (specimens/handbook.hpp).
void record_dcb_beam(CaseResult& r, const BrickCase& c, const CaseSpecimen& s, const LinearRoutes& g) {
  const bm::Homogenized hom = bm::homogenize(c.arch, c.bed_elastic(), c.head_elastic(), c.brick_elasticity(), 2);
  const double h = s.arm_height, chi = specimens::dcb_root_rotation_chi(hom.E1, hom.E2, hom.G12);
  const double G_beam = specimens::dcb_beam_G(g.P_mid, g.a_mid - s.load_line + chi * h, hom.E1, g.B, h);
  r.set("G_beam", G_beam, "J/m^2");
  r.set("E1_effective", hom.E1, "Pa");
  r.set("root_rotation_chi", chi, "1");
  r.set("load_line_x", s.load_line, "m");
  r.err.push_back({"G_beam", "J/m^2", {G_beam}});
}

/// The routes of the specimen's own theory: the DCB's beam theory; for a standard specimen the
/// macroscopic anisotropic solid's K route with the homogenised compliance S in the specimen axes, at the
/// handbook K of the specimen at (a_mid, P_mid) or the imposed K of the K-field.
void record_specimen_routes(CaseResult& r, const BrickCase& c, const Solve& s1, const LinearRoutes& g,
                            const specimens::PlaneCompliance& S) {
  if (c.dcb()) return record_dcb_beam(r, c, s1.specimen, g);
  const specimens::StandardParameters& p = c.standard()->parameters;
  const double psi = p.phase_angle, K = s1.specimen.applied_k;
  if (p.type == specimens::StandardType::kfield)
    record_k_route(r, S, K * std::cos(psi), K * std::sin(psi));
  else
    record_k_route(r, S, handbook_ki(p, g.a_mid, g.P_mid), 0.0);
}

/// The lattice's elastic-brittle onset: the most loaded mortar Gauss point near the tip (Solve::onset).
LinearOnset brick_onset(const Solve& s1) {
  if (!(s1.onset > 0.0))
    throw std::runtime_error("no mortar interface near the crack tip is loaded (elastic-brittle onset)");
  const auto li = static_cast<std::size_t>(s1.onset_interface);
  const auto& F = s1.specimen.base.lattice.interfaces;
  double elsewhere = 0.0;  // the most loaded mortar anywhere
  for (double v : s1.onset_ratio) elsewhere = std::max(elsewhere, v);
  return {1.0 / s1.onset, 0.5 * (F.x0[li] + F.x1[li]), 0.5 * (F.y0[li] + F.y1[li]), s1.onset_radius,
          elsewhere / s1.onset};
}

/// The lattice fields with each interface's energy; with a brittle mortar also its energy at initiation
/// (the seed's energy distribution) and its onset ratio.
std::vector<Column> brick_linear_fields(const BrickCase& c, const Solve& s1) {
  std::vector<Column> extra{{"interface_energy", "J", s1.interface_energy}};
  if (c.law.brittle()) {
    const double l2 = 1.0 / (s1.onset * s1.onset);
    std::vector<double> e = s1.interface_energy;
    for (double& v : e) v *= l2;
    extra.push_back({"interface_energy_init", "J", e});
    extra.push_back({"interface_onset_ratio", "1", s1.onset_ratio});
  }
  return lattice_fields(s1.specimen.base.lattice, s1.solution.q, extra);
}

}  // namespace

CaseResult run_case(const json& parameters, const core::Exec& exec, bool store_fields) {
  if (is_pd_case(parameters)) return run_pd_case(parameters, exec, store_fields);
  const BrickCase c = read_brick_case(parameters);
  if (c.solver.type != SolverType::linear) return run_ramp_case(c, exec, store_fields);
  const Solve s1 = solve(c, requested_crack_length(c), exec, store_fields);
  const Solve s2 = solve(c, s1.specimen.base.crack_length + c.arch.period(), exec, false);
  // the load-point displacement at lambda = 1 (the opening; for the K-field the largest ring displacement)
  const LinearRoutes g = linear_routes(s1.specimen.thickness, s1.specimen.load.unit_displacement,
                                       {s1.specimen.base.crack_length, s1.reaction, s1.solution.energy},
                                       {s2.specimen.base.crack_length, s2.reaction, s2.solution.energy});
  const ComplianceFit fit = compliance_fit(c, exec, s1, s2);
  const bool fitted = fit.a.size() == 4;
  const double G_fit = fitted ? g.P_mid * g.P_mid / (2.0 * g.B) * fitted_slope(fit.a, fit.C, g.a_mid, g.da) : 0.0;
  const auto& lattice = s1.specimen.base.lattice;

  CaseResult r;
  record_routes(r, g);
  for (const auto& [name, value] : s1.specimen.geometry) r.set(name, value, name.rfind("a_over_", 0) == 0 ? "1" : "m");
  set_tips(r, s1.specimen);
  r.set("overlap", c.arch.overlap, "1");
  r.set("n_bricks", static_cast<double>(lattice.particles.size()), "1");
  r.set("n_interfaces", static_cast<double>(lattice.interfaces.count_intact()), "1");
  r.set("orientation", c.orientation() * 180.0 / M_PI, "deg");
  if (fitted) {
    r.set("G_compliance_fit", G_fit, "J/m^2");
    r.err.push_back({"G_compliance_fit", "J/m^2", {G_fit}});
  }
  const specimens::PlaneCompliance S = specimen_compliance(c);
  record_specimen_routes(r, c, s1, g, S);
  if (c.law.brittle())
    record_onset(
        r, g, brick_onset(s1), S,
        c.is(specimens::StandardType::kfield) ? s1.specimen.applied_k : std::numeric_limits<double>::quiet_NaN());
  r.solver_stats = linear_stats(g);
  r.solver_stats["free_dofs"] = s1.solution.free_dofs;
  r.solver_stats["solve_seconds"] = fit.seconds;
  if (c.law.brittle())
    r.solver_stats["G_init_route"] =
        "elastic-brittle onset: G_energy scaled by the squared load factor at which the most loaded mortar "
        "Gauss point near the tip reaches the strength";
  r.solves = {{"crack_length", "m", fit.a},
              {"reaction", "N", fit.P},
              {"compliance", "m/N", fit.C},
              {"strain_energy", "J", fit.U}};
  if (!fitted) r.solver_stats["compliance_fit"] = fit.why;
  if (store_fields) r.fields = brick_linear_fields(c, s1);
  return r;
}

}  // namespace toughness::studies
