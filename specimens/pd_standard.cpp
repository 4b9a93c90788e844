#include "specimens/pd_standard.hpp"

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "specimens/format.hpp"

namespace toughness::specimens {

namespace pd = toughness::peridynamics;

namespace {

double cells(double len, double dx) { return std::max(1.0, std::round(len / dx)); }

/// The outline of the geometry on the grid: width and height rounded to whole cells, the crack line to a
/// cell boundary, an interior crack centred on the rounded width; an edge crack starts at 0.
Outline pd_outline(const Outline& s, double dx) {
  Outline o = s;
  o.width = cells(s.width, dx) * dx;
  o.height = cells(s.height, dx) * dx;
  o.crack_y = std::round(0.5 * o.height / dx) * dx;
  if (s.interior_crack()) {
    o.cut_from = 0.5 * (o.width - s.crack_length);
    o.cut_to = o.cut_from + s.crack_length;
  }
  return o;
}

/// A contact's line of points and the point it turns about. Along x (u prescribed): the cell row that
/// mirrors its partner's about the crack line (an offset dy on a cell boundary would otherwise take the
/// row above on both sides), so that the grid, supports and load points of a symmetric specimen are
/// symmetric; along y: the cell column through the point. Either way the points within one horizon of the
/// point along the line.
struct ContactLine {
  std::vector<int> points;
  int hinge = -1;
};
ContactLine contact_line(const pd::PdModel& m, const Outline& o, const Contact& c) {
  const double dx = m.dx, delta = m.delta;
  const Point2 at = contact_point(c, o);
  const double ax = at.x, ay = at.y;
  const double row = o.crack_y + std::copysign((std::floor(std::fabs(c.dy) / dx) + 0.5) * dx, c.dy);
  const double column = (std::floor(ax / dx) + 0.5) * dx;
  ContactLine line;
  double best = 1e300;
  for (std::size_t i = 0; i < m.size(); ++i) {
    const bool on = c.along == 0 ? std::fabs(m.y[i] - row) < 0.5 * dx && std::fabs(m.x[i] - ax) <= delta
                                 : std::fabs(m.x[i] - column) < 0.5 * dx && std::fabs(m.y[i] - ay) <= delta;
    if (!on) continue;
    line.points.push_back(static_cast<int>(i));
    const double along = c.along == 0 ? std::fabs(m.x[i] - ax) : std::fabs(m.y[i] - ay);
    if (along < best) {
      best = along;
      line.hinge = static_cast<int>(i);
    }
  }
  return line;
}

}  // namespace

double pd_standard_points(const StandardParameters& p, double dx) {
  const Outline o = pd_outline(standard_outline(p), dx);
  return o.fill * std::round(o.width / dx) * std::round(o.height / dx);
}

const std::vector<int>& PdStandardSpecimen::set(const std::string& name) const {
  for (const auto& s : sets)
    if (s.name == name) return s.points;
  throw std::out_of_range("specimen has no point set '" + name + "'");
}

std::vector<std::array<double, 2>> PdStandardSpecimen::tips() const {
  if (outline.interior_crack()) return {{outline.cut_from, outline.crack_y}, {outline.cut_to, outline.crack_y}};
  return {{outline.cut_to, outline.crack_y}};
}

std::vector<SpecimenProblem> check_pd_standard(const StandardParameters& p, const PdGridOptions& g) {
  std::vector<SpecimenProblem> out;
  const StandardTypeInfo& info = standard_type_info(p.type);
  const char* name = info.name;
  if (!(g.dx > 0.0)) out.push_back({"grid_spacing", "grid spacing must be positive, got " + fmt(g.dx)});
  if (!(g.horizon_factor >= 1.0))
    out.push_back({"horizon_factor", "horizon factor must be at least 1, got " + fmt(g.horizon_factor)});
  if (!(p.width > 0.0)) out.push_back({"width", "width must be positive, got " + fmt(p.width)});
  if (!(p.thickness > 0.0)) out.push_back({"thickness", "thickness must be positive, got " + fmt(p.thickness)});
  const bool needs_height = info.height_required;
  if (needs_height && !(p.height > 0.0)) out.push_back({"height", "height must be positive, got " + fmt(p.height)});
  if (!out.empty()) return out;
  const SpecimenGeometry geometry = standard_geometry(p);
  const Outline o = pd_outline(geometry.outline, g.dx);
  const double delta = g.horizon_factor * g.dx;
  if (o.width < 8.0 * g.dx * (1 - 1e-9) || o.width < 4.0 * delta)
    out.push_back({"width", std::string(name) + " width " + fmt(o.width) +
                                " m is less than 8 grid cells or 4 horizons (dx = " + fmt(g.dx) +
                                " m, delta = " + fmt(delta) + " m)"});
  if (o.height < 8.0 * g.dx * (1 - 1e-9) || o.height < 4.0 * delta)
    out.push_back({*info.height_key ? "height" : "width", std::string(name) + " outline height " + fmt(o.height) +
                                                              " m is less than 8 grid cells or 4 horizons"});
  const double a = p.crack_length;
  const bool crack_optional = geometry.crack_tip_field();  // the K-field: to the centre
  if (!crack_optional && !(a > 0.0))
    out.push_back({"crack_length", "crack length must be positive, got " + fmt(a)});
  else {
    if (const double left = ligament(o); left < 2.0 * delta)
      out.push_back({"crack_length", "crack length " + fmt(a) + " m leaves " + fmt(std::max(left, 0.0)) +
                                         " m of ligament, less than two horizons (" + fmt(2.0 * delta) + " m)"});
    if (a > 0.0 && a < delta && !crack_optional)
      out.push_back({"crack_length", "crack length " + fmt(a) + " m is shorter than the horizon " + fmt(delta) + " m"});
  }
  if (info.bend_beam && o.span > o.length - 2.0 * delta)
    out.push_back({"span", "support span " + fmt(o.span) + " m does not fit in the beam of length " + fmt(o.length) +
                               " m (the rollers need one horizon of beam outside them)"});
  if (info.inner_span)
    for (const auto& e : check_inner_span(p, geometry.outline, delta, "a horizon")) out.push_back(e);
  return out;
}

namespace {

/// The named point sets: each band's points within one horizon of its edges, then each contact's line.
void collect_sets(PdStandardSpecimen& s, const SpecimenGeometry& g, const Outline& o, const std::string& what) {
  const auto& m = s.model;
  for (const Band& b : g.bands) {
    PointSet set{b.name, {}};
    for (std::size_t i = 0; i < m.size(); ++i)
      if (in_band(b, o, m.delta, m.x[i], m.y[i])) set.points.push_back(static_cast<int>(i));
    if (set.points.empty()) throw std::invalid_argument(what + ": point set '" + set.name + "' is empty");
    s.sets.push_back(std::move(set));
  }
  for (const Contact& c : g.contacts) {
    ContactLine line = contact_line(m, o, c);
    if (line.points.empty()) throw std::invalid_argument(what + ": point set '" + std::string(c.name) + "' is empty");
    s.sets.push_back({c.name, std::move(line.points)});
    s.hinges.push_back(line.hinge);
  }
}

}  // namespace

PdStandardSpecimen build_pd_standard(const StandardParameters& p, const PdGridOptions& g) {
  const std::string what = std::string(standard_type_name(p.type)) + " peridynamic specimen";
  throw_if_problems(what, check_pd_standard(p, g));
  const SpecimenGeometry geometry = standard_geometry(p);
  const Outline o = pd_outline(geometry.outline, g.dx);
  PdStandardSpecimen s;
  s.type = p.type;
  s.outline = o;
  s.crack_length = o.measured_length(o.cut_from, o.cut_to);
  pd::GridSpec spec;
  spec.dim = g.dim;
  spec.dx = g.dx;
  spec.horizon_factor = g.horizon_factor;
  spec.thickness = p.thickness;
  spec.partial_volume = g.partial_volume;
  spec.lo = {0.0, 0.0, 0.0};
  spec.hi = {o.width, o.height, g.dx};
  std::function<bool(double, double, double)> keep;
  if (o.inside) keep = [&o](double x, double y, double) { return o.inside(x, y - o.crack_y); };
  s.model = pd::build_grid(spec, keep);
  // the cut starts outside the outline for an edge crack, so that the mouth bonds break too
  pd::cut_segment(s.model, {o.interior_crack() ? o.cut_from : -g.dx, o.crack_y}, {o.cut_to, o.crack_y});
  collect_sets(s, geometry, o, what);
  return s;
}

core::LoadPattern pd_standard_load_pattern(const PdStandardSpecimen& s, const StandardParameters& p,
                                           const StandardLoad& load) {
  const SpecimenGeometry g = standard_geometry(p);
  DiscreteBoundary d;
  d.x = &s.model.x;
  d.y = &s.model.y;
  d.crack_y = s.outline.crack_y;
  d.dofs_per_point = 2;
  for (const Band& b : g.bands) d.bands.push_back(&s.set(b.name));
  for (const Contact& c : g.contacts) d.contacts.push_back(&s.set(c.name));
  d.hinges = s.hinges;
  return geometry_load_pattern(g, p, load, d, std::string(standard_type_name(p.type)) + " peridynamic specimen");
}

}  // namespace toughness::specimens
