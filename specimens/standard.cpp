#include "standard.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "specimens/format.hpp"
#include "specimens/handbook.hpp"

namespace toughness::specimens {

namespace bm = toughness::brick_mortar;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Half extents of one brick of the rotated lattice along x and y, plus one mortar thickness: a band of
/// this width along an edge holds the particles that touch it.
struct Extent {
  double x = 0.0, y = 0.0;
};
Extent edge_band(const bm::Architecture& arch, double angle) {
  const double c = std::fabs(std::cos(angle)), s = std::fabs(std::sin(angle));
  const double L = arch.brick_length, t = arch.brick_thickness, h = arch.bed_thickness;
  return {0.5 * (L * c + t * s) + h, 0.5 * (L * s + t * c) + h};
}

/// The depth of the SENT's and the centre-cracked panel's grips: the particles whose centroid lies this
/// close to the bottom or top edge. The outermost brick's half extent and a mortar layer (edge_band), plus
/// 0.4 of a row pitch: at small orientations the bricks of a row have nearly one centroid height, and a band
/// ending at the outermost row's centroid (where it lies when the height is a whole number of rows) would
/// grip that row in part; with 0.4 pitch the outermost row is gripped whole and none of the next, and no
/// whole or half number of rows puts a centroid on the band's edge.
double grip_band(const bm::Architecture& arch, const Extent& band) { return band.y + 0.4 * arch.row_pitch(); }

int nearest(const bm::BrickLattice& lat, double x, double y) {
  int best = -1;
  double d2 = 1e300;
  for (std::size_t i = 0; i < lat.particles.size(); ++i) {
    const double dx = lat.particles.cx[i] - x, dy = lat.particles.cy[i] - y;
    if (dx * dx + dy * dy < d2) {
      d2 = dx * dx + dy * dy;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace

std::vector<SpecimenProblem> check_inner_span(const StandardParameters& p, const Outline& o, double gap,
                                              const char* what) {
  std::vector<SpecimenProblem> out;
  if (p.inner_span < 0.0)
    out.push_back({"inner_span", "inner span must be positive, got " + fmt(p.inner_span)});
  else if (!(o.inner_span < o.span))
    out.push_back({"inner_span", "inner span " + fmt(o.inner_span) + " m must be less than the support span " +
                                     fmt(o.span) + " m (the load points lie between the rollers)"});
  else if (o.inner_span < gap)
    out.push_back({"inner_span", "inner span " + fmt(o.inner_span) + " m puts the load points less than " + what +
                                     " (" + fmt(gap) + " m) apart"});
  else if (o.span - o.inner_span < 2.0 * gap)
    out.push_back({"inner_span", "inner span " + fmt(o.inner_span) + " m leaves less than " + what + " (" + fmt(gap) +
                                     " m) between a load point and a roller (support span " + fmt(o.span) + " m)"});
  return out;
}

Outline standard_outline(const StandardParameters& p) {
  const double W = p.width, a = p.crack_length;
  switch (p.type) {
    case StandardType::sent:
      return {W, p.height, 0.5 * p.height, -1e300, a, 0.0, 0.0};
    case StandardType::senb: {
      const double S = p.span > 0.0 ? p.span : 4.0 * W;
      const double L = p.height > 0.0 ? p.height : S + 0.5 * W;
      return {W, L, 0.5 * L, -1e300, a, S, L};
    }
    case StandardType::sen4pb: {
      // the quarter-point fixture of the ASTM flexure standards (C1161, C1421): S_i = S / 2, which with
      // S = 4 W puts the load points W from the crack plane, where the pure-bending handbook K applies
      const double S = p.span > 0.0 ? p.span : 4.0 * W;
      const double L = p.height > 0.0 ? p.height : S + 0.5 * W;
      return {W, L, 0.5 * L, -1e300, a, S, L, p.inner_span > 0.0 ? p.inner_span : 0.5 * S};
    }
    case StandardType::ct:
      return {1.25 * W, 1.2 * W, 0.6 * W, -1e300, 0.25 * W + a, 0.0, 0.0};
    case StandardType::centre_crack:
      return {W, p.height, 0.5 * p.height, 0.5 * (W - a), 0.5 * (W + a), 0.0, 0.0};
    case StandardType::kfield:
      return {W, W, 0.5 * W, -1e300, kfield_crack_length(p), 0.0, 0.0};
  }
  return {};
}

std::vector<BendContact> bend_contacts(const Outline& o) {
  const double mid = 0.5 * o.length;
  const double s = 0.5 * o.span, si = 0.5 * o.inner_span;
  std::vector<BendContact> c{{"lower_roller", 0.0, mid - s, -s, true, false},
                             {"upper_roller", 0.0, mid + s, s, false, false}};
  if (o.inner_span > 0.0) {
    c.push_back({"lower_load_point", o.width, mid - si, -si, false, true});
    c.push_back({"upper_load_point", o.width, mid + si, si, false, true});
  } else {
    c.push_back({"load_point", o.width, mid, 0.0, false, true});
  }
  return c;
}

const std::vector<StandardTypeInfo>& standard_types() {
  // {type, name, height key, height required, bend beam, inner span}
  static const std::vector<StandardTypeInfo> all{
      {StandardType::sent, "sent", "height", true, false, false},
      {StandardType::senb, "senb", "length", false, true, false},
      {StandardType::sen4pb, "sen4pb", "length", false, true, true},
      {StandardType::ct, "ct", "", false, false, false},
      {StandardType::centre_crack, "centre_crack", "height", true, false, false},
      {StandardType::kfield, "kfield", "", false, false, false},
  };
  return all;
}

const StandardTypeInfo& standard_type_info(StandardType t) {
  for (const auto& i : standard_types())
    if (i.type == t) return i;
  throw std::logic_error("standard type without an entry in standard_types()");
}

const char* standard_type_name(StandardType t) { return standard_type_info(t).name; }

bool parse_standard_type(const std::string& name, StandardType& t) {
  for (const auto& i : standard_types())
    if (name == i.name) {
      t = i.type;
      return true;
    }
  return false;
}

const std::vector<int>& StandardSpecimen::set(const std::string& name) const {
  for (const auto& s : sets)
    if (s.name == name) return s.particles;
  throw std::out_of_range("specimen has no boundary set '" + name + "'");
}

std::vector<SpecimenProblem> check_standard(const bm::Architecture& arch, const StandardParameters& p) {
  std::vector<SpecimenProblem> out;
  if (const auto m = arch.check(); !m.empty()) out.push_back({"architecture", m});
  if (!out.empty()) return out;
  const StandardTypeInfo& info = standard_type_info(p.type);
  const char* name = info.name;
  if (!(p.width > 0.0)) out.push_back({"width", "width must be positive, got " + fmt(p.width)});
  if (!(p.thickness > 0.0)) out.push_back({"thickness", "thickness must be positive, got " + fmt(p.thickness)});
  if (!std::isfinite(p.orientation)) out.push_back({"orientation", "orientation must be finite"});
  const bool needs_height = info.height_required;
  if (needs_height && !(p.height > 0.0)) out.push_back({"height", "height must be positive, got " + fmt(p.height)});
  if (!out.empty()) return out;
  const Outline o = standard_outline(p);
  const Extent band = edge_band(arch, p.orientation);
  // at least four particles across each side of the outline
  const double across_x = o.width / (2.0 * band.x), across_y = o.height / (2.0 * band.y);
  if (across_x < 4.0)
    out.push_back({"width", std::string(name) + " width " + fmt(p.width) +
                                " m is less than 4 bricks across (a brick at this orientation spans " +
                                fmt(2.0 * band.x) + " m in x)"});
  if (across_y < 4.0)
    out.push_back({*info.height_key ? "height" : "width",
                   std::string(name) + " outline height " + fmt(o.height) +
                       " m is less than 4 bricks across (a brick at this orientation spans " + fmt(2.0 * band.y) +
                       " m in y)"});
  const double period = arch.period();
  const double a = p.crack_length;
  if (p.type != StandardType::kfield && !(a > 0.0))
    out.push_back({"crack_length", "crack length must be positive, got " + fmt(a)});
  else if (p.type == StandardType::kfield && !(a >= 0.0))
    out.push_back({"crack_length", "crack length must not be negative, got " + fmt(a)});
  else {
    // the ligament left beyond the tip (both tips for the centre crack)
    const double ligament = p.type == StandardType::centre_crack ? 0.5 * (o.width - a) : o.width - o.cut_to;
    if (ligament < 2.0 * period)
      out.push_back({"crack_length", "crack length " + fmt(a) + " m leaves " + fmt(std::max(ligament, 0.0)) +
                                         " m of ligament, less than two brick periods (" + fmt(2.0 * period) + " m)"});
  }
  if (info.bend_beam) {
    if (p.span < 0.0)
      out.push_back({"span", "support span must be positive, got " + fmt(p.span)});
    else if (o.span > o.length - 2.0 * band.y)
      out.push_back({"span", "support span " + fmt(o.span) + " m does not fit in the beam of length " + fmt(o.length) +
                                 " m (the rollers need " + fmt(band.y) + " m of beam outside them)"});
  }
  if (info.inner_span)
    for (const auto& e : check_inner_span(p, o, 2.0 * band.y, "a brick")) out.push_back(e);
  return out;
}

StandardSpecimen build_standard(const bm::Architecture& arch, const StandardParameters& p) {
  // parameters
  const std::string what = std::string(standard_type_name(p.type)) + " specimen";
  throw_if_problems(what, check_standard(arch, p));
  const Outline o = standard_outline(p);
  // outline and lattice
  StandardSpecimen s;
  s.type = p.type;
  s.outline_width = o.width;
  s.outline_height = o.height;
  s.crack_y = o.crack_y;
  s.span = o.span;
  s.length = o.length;
  s.inner_span = o.inner_span;
  s.base.thickness = p.thickness;
  s.base.lattice = bm::build_oriented_running_bond(arch, o.width, o.height, p.orientation);
  const auto& lat = s.base.lattice;
  // pre-crack (then the loose bits go: corner slivers of an oriented outline, particles the cut isolated)
  const bm::CutExtent cut = bm::cut_line_crack(s.base.lattice, o.crack_y, o.cut_from, o.cut_to);
  if (cut.interfaces == 0) throw std::invalid_argument(what + ": the crack cuts no interface");
  bm::keep_largest_connected_part(s.base.lattice);
  s.tip_x = cut.x_max;
  switch (p.type) {
    case StandardType::ct:
      s.base.crack_length = cut.x_max - 0.25 * p.width;
      break;
    case StandardType::centre_crack:
      s.base.crack_length = cut.x_max - cut.x_min;
      break;
    default:
      s.base.crack_length = cut.x_max;
      break;
  }
  // boundary sets
  const Extent band = edge_band(arch, p.orientation);
  const auto& B = lat.particles;
  auto collect = [&](const char* name, auto inside) {
    NamedSet set{name, {}};
    for (std::size_t i = 0; i < B.size(); ++i)
      if (inside(B.cx[i], B.cy[i])) set.particles.push_back(static_cast<int>(i));
    if (set.particles.empty())
      throw std::invalid_argument(what + ": boundary set '" + set.name + "' holds no particle");
    s.sets.push_back(std::move(set));
  };
  auto point = [&](const char* name, double x, double y) { s.sets.push_back({name, {nearest(lat, x, y)}}); };
  switch (p.type) {
    case StandardType::sent:
    case StandardType::centre_crack:
      collect("bottom_grip", [&](double, double y) { return y < grip_band(arch, band); });
      collect("top_grip", [&](double, double y) { return y > o.height - grip_band(arch, band); });
      break;
    case StandardType::senb:
    case StandardType::sen4pb:
      for (const auto& c : bend_contacts(o)) point(c.name, c.x, c.y);
      break;
    case StandardType::ct:
      point("lower_pin", 0.25 * p.width, 0.6 * p.width - 0.275 * p.width);
      point("upper_pin", 0.25 * p.width, 0.6 * p.width + 0.275 * p.width);

      break;
    case StandardType::kfield: {
      const double g = std::max(band.x, band.y);
      collect("ring", [&](double x, double y) { return std::min({x, y, o.width - x, o.height - y}) < g; });
      break;
    }
  }
  if (p.type == StandardType::sent || p.type == StandardType::centre_crack) {
    s.base.bottom_grip = s.set("bottom_grip");
    s.base.top_grip = s.set("top_grip");
  }
  return s;
}

core::LoadPattern standard_load_pattern(const StandardSpecimen& s, const StandardParameters& p,
                                        const StandardLoad& load) {
  core::LoadPattern L;
  auto prescribe = [&](int particle, int component, double value) {
    L.dofs.push_back(3 * particle + component);
    L.unit_values.push_back(value);
  };
  const double d = load.opening;
  switch (s.type) {
    case StandardType::sent:
    case StandardType::centre_crack:
      for (const auto& [name, sign] : {std::pair{"bottom_grip", -0.5}, std::pair{"top_grip", 0.5}})
        for (int b : s.set(name)) {
          prescribe(b, 0, 0.0);
          prescribe(b, 1, sign * d);
          prescribe(b, 2, 0.0);
        }
      L.unit_displacement = d;
      break;
    case StandardType::senb:
    case StandardType::sen4pb:
      for (const auto& c : bend_contacts(standard_outline(p))) {
        prescribe(s.set(c.name)[0], 0, c.pushed ? -d : 0.0);
        if (c.hold_v) prescribe(s.set(c.name)[0], 1, 0.0);
      }
      L.unit_displacement = d;
      break;
    case StandardType::ct:
      // The load train holds both pins on the load line (u = 0): under a load symmetric about the crack
      // plane the horizontal pin forces vanish, so this only removes the rigid rotation.
      prescribe(s.set("lower_pin")[0], 0, 0.0);
      prescribe(s.set("lower_pin")[0], 1, -0.5 * d);
      prescribe(s.set("upper_pin")[0], 0, 0.0);
      prescribe(s.set("upper_pin")[0], 1, 0.5 * d);
      L.unit_displacement = d;
      break;
    case StandardType::kfield: {
      const double tip_x = kfield_crack_length(p);
      const double KI = load.stress_intensity * std::cos(p.phase_angle),
                   KII = load.stress_intensity * std::sin(p.phase_angle);
      const auto& B = s.base.lattice.particles;
      double largest = 0.0;
      for (int b : s.set("ring")) {
        const double dx = B.cx[static_cast<std::size_t>(b)] - tip_x, dy = B.cy[static_cast<std::size_t>(b)] - s.crack_y;
        double u = 0.0, v = 0.0;
        crack_tip_displacement(load.compliance, KI, KII, std::hypot(dx, dy), std::atan2(dy, dx), u, v);
        prescribe(b, 0, u);
        prescribe(b, 1, v);
        largest = std::max({largest, std::fabs(u), std::fabs(v)});
      }
      L.unit_displacement = largest;
      break;
    }
  }
  if (s.type == StandardType::kfield && !(L.unit_displacement > 0.0))
    throw std::invalid_argument("kfield specimen: the imposed stress intensity moves no boundary particle");
  // P = sum R_i u_i / Delta: the work conjugate of the load-point displacement
  L.reaction_weights.resize(L.dofs.size());
  for (std::size_t i = 0; i < L.dofs.size(); ++i) L.reaction_weights[i] = L.unit_values[i] / L.unit_displacement;
  return L;
}

double handbook_k_per_load(const StandardSpecimen& s, const StandardParameters& p, double a) {
  const double W = p.width, B = p.thickness;
  try {
    switch (s.type) {
      case StandardType::senb:
        if (std::fabs(s.span / W - 4.0) > 1e-9) return kNaN;
        return s.span / (B * std::pow(W, 1.5)) * senb_f(a / W);
      case StandardType::sen4pb:
        // pure bending between the load points once they lie a beam depth from the crack plane:
        // sigma = 6 M / (B W^2) with M = P (S - S_i) / 4
        if (!(s.inner_span >= 2.0 * W * (1.0 - 1e-9))) return kNaN;
        return 1.5 * (s.span - s.inner_span) / (B * W * W) * std::sqrt(M_PI * a) * sen4pb_F(a / W);
      case StandardType::ct:
        if (a / W < 0.2) return kNaN;
        return ct_f(a / W) / (B * std::sqrt(W));
      case StandardType::centre_crack:
        return std::sqrt(M_PI * 0.5 * a) * centre_crack_F(a / W) / (W * B);
      case StandardType::sent:
        // Tada's uniform tension: pinned ends far enough from the crack plane (clamped grips restrain the
        // bending the one-sided crack causes: the pinned G is 1.5x to 3x the clamped one at H = 4 W)
        if (!p.pinned || !(p.height >= 3.0 * W)) return kNaN;
        return std::sqrt(M_PI * a) * sent_F(a / W) / (W * B);
      default:
        return kNaN;
    }
  } catch (const std::invalid_argument&) {
    return kNaN;
  }
}

}  // namespace toughness::specimens
