#include "standard.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "specimens/format.hpp"

namespace toughness::specimens {

namespace bm = toughness::brick_mortar;

namespace {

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
  const SpecimenGeometry geometry = standard_geometry(p);
  const Outline& o = geometry.outline;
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
  const bool crack_optional = geometry.crack_tip_field();  // the K-field: to the centre
  if (!crack_optional && !(a > 0.0))
    out.push_back({"crack_length", "crack length must be positive, got " + fmt(a)});
  else if (crack_optional && !(a >= 0.0))
    out.push_back({"crack_length", "crack length must not be negative, got " + fmt(a)});
  else if (const double left = ligament(o); left < 2.0 * period)
    out.push_back({"crack_length", "crack length " + fmt(a) + " m leaves " + fmt(std::max(left, 0.0)) +
                                       " m of ligament, less than two brick periods (" + fmt(2.0 * period) + " m)"});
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

namespace {

/// The oriented lattice on the outline's rectangle, less the bricks with a particle outside its shape.
bm::BrickLattice outline_lattice(const bm::Architecture& arch, const Outline& o, double orientation) {
  bm::BrickLattice lat = bm::build_oriented_running_bond(arch, o.width, o.height, orientation);
  if (!o.inside) return lat;
  const auto& B = lat.particles;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(lat.num_bricks), 0);
  for (std::size_t i = 0; i < B.size(); ++i)
    if (!o.inside(B.cx[i], B.cy[i] - o.crack_y)) out[static_cast<std::size_t>(B.parent[i])] = 1;
  std::vector<int> gone;
  for (int b = 0; b < lat.num_bricks; ++b)
    if (out[static_cast<std::size_t>(b)]) gone.push_back(b);
  if (!gone.empty()) bm::remove_bricks(lat, gone);
  return lat;
}

/// The named boundary sets: each band's particles (grips one grip_band deep, the ring one brick), then
/// each contact's nearest particle.
void collect_sets(StandardSpecimen& s, const SpecimenGeometry& g, const bm::Architecture& arch, const Extent& band,
                  const std::string& what) {
  const auto& lat = s.base.lattice;
  const auto& B = lat.particles;
  for (const Band& b : g.bands) {
    const double depth = b.crack_tip_field ? std::max(band.x, band.y) : grip_band(arch, band);
    NamedSet set{b.name, {}};
    for (std::size_t i = 0; i < B.size(); ++i)
      if (in_band(b, g.outline, depth, B.cx[i], B.cy[i])) set.particles.push_back(static_cast<int>(i));
    if (set.particles.empty())
      throw std::invalid_argument(what + ": boundary set '" + set.name + "' holds no particle");
    s.sets.push_back(std::move(set));
  }
  for (const Contact& c : g.contacts) {
    const Point2 at = contact_point(c, g.outline);
    s.sets.push_back({c.name, {nearest(lat, at.x, at.y)}});
  }
}

}  // namespace

StandardSpecimen build_standard(const bm::Architecture& arch, const StandardParameters& p) {
  const std::string what = std::string(standard_type_name(p.type)) + " specimen";
  throw_if_problems(what, check_standard(arch, p));
  const SpecimenGeometry g = standard_geometry(p);
  const Outline& o = g.outline;
  StandardSpecimen s;
  s.type = p.type;
  s.outline = o;
  s.base.thickness = p.thickness;
  s.base.lattice = outline_lattice(arch, o, p.orientation);
  // pre-crack (then the loose bits go: corner slivers of an oriented outline, particles the cut isolated)
  const bm::CutExtent cut = bm::cut_line_crack(s.base.lattice, o.crack_y, o.cut_from, o.cut_to);
  if (cut.interfaces == 0) throw std::invalid_argument(what + ": the crack cuts no interface");
  bm::keep_largest_connected_part(s.base.lattice);
  s.tip_x = cut.x_max;
  s.base.crack_length = o.measured_length(cut.x_min, cut.x_max);
  collect_sets(s, g, arch, edge_band(arch, p.orientation), what);
  for (const NamedSet& set : s.sets) {
    if (set.name == "bottom_grip") s.base.bottom_grip = set.particles;
    if (set.name == "top_grip") s.base.top_grip = set.particles;
  }
  return s;
}

core::LoadPattern standard_load_pattern(const StandardSpecimen& s, const StandardParameters& p,
                                        const StandardLoad& load) {
  const SpecimenGeometry g = standard_geometry(p);
  DiscreteBoundary d;
  d.x = &s.base.lattice.particles.cx;
  d.y = &s.base.lattice.particles.cy;
  d.crack_y = s.outline.crack_y;
  d.dofs_per_point = 3;
  for (const Band& b : g.bands) d.bands.push_back(&s.set(b.name));
  for (const Contact& c : g.contacts) {
    d.contacts.push_back(&s.set(c.name));
    d.hinges.push_back(s.set(c.name)[0]);
  }
  return geometry_load_pattern(g, p, load, d, std::string(standard_type_name(p.type)) + " specimen");
}

}  // namespace toughness::specimens
