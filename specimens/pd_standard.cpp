#include "specimens/pd_standard.hpp"

#include <cmath>
#include <stdexcept>

#include "specimens/format.hpp"

namespace toughness::specimens {

namespace pd = toughness::peridynamics;

namespace {

struct PdOutline {
  double width = 0.0, height = 0.0, crack_y = 0.0, from = 0.0, to = 0.0, span = 0.0, length = 0.0;
  double inner_span = 0.0;
};

double cells(double len, double dx) { return std::max(1.0, std::round(len / dx)); }

/// The outline of standard_outline on the grid: width and height rounded to whole cells, the crack line
/// to a cell boundary, a centre crack centred on the rounded width; a crack from the left edge starts at 0.
PdOutline pd_outline(const StandardParameters& p, double dx) {
  const Outline s = standard_outline(p);
  PdOutline o;
  o.span = s.span;
  o.length = s.length;
  o.inner_span = s.inner_span;
  o.width = cells(s.width, dx) * dx;
  o.height = cells(s.height, dx) * dx;
  o.crack_y = std::round(0.5 * o.height / dx) * dx;
  o.from = p.type == StandardType::centre_crack ? 0.5 * (o.width - p.crack_length) : 0.0;
  o.to = p.type == StandardType::centre_crack ? o.from + p.crack_length : s.cut_to;
  return o;
}

}  // namespace

double pd_standard_points(const StandardParameters& p, double dx) {
  const PdOutline o = pd_outline(p, dx);
  return std::round(o.width / dx) * std::round(o.height / dx);
}

const std::vector<int>& PdStandardSpecimen::set(const std::string& name) const {
  for (const auto& s : sets)
    if (s.name == name) return s.points;
  throw std::out_of_range("specimen has no point set '" + name + "'");
}

std::vector<std::array<double, 2>> PdStandardSpecimen::tips() const {
  if (type == StandardType::centre_crack) return {{crack_from, crack_y}, {crack_to, crack_y}};
  return {{crack_to, crack_y}};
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
  const PdOutline o = pd_outline(p, g.dx);
  const double delta = g.horizon_factor * g.dx;
  if (o.width < 8.0 * g.dx * (1 - 1e-9) || o.width < 4.0 * delta)
    out.push_back({"width", std::string(name) + " width " + fmt(o.width) +
                                " m is less than 8 grid cells or 4 horizons (dx = " + fmt(g.dx) +
                                " m, delta = " + fmt(delta) + " m)"});
  if (o.height < 8.0 * g.dx * (1 - 1e-9) || o.height < 4.0 * delta)
    out.push_back({*info.height_key ? "height" : "width", std::string(name) + " outline height " + fmt(o.height) +
                                                              " m is less than 8 grid cells or 4 horizons"});
  const double a = p.crack_length;
  if (p.type != StandardType::kfield && !(a > 0.0))
    out.push_back({"crack_length", "crack length must be positive, got " + fmt(a)});
  else {
    const double ligament = p.type == StandardType::centre_crack ? 0.5 * (o.width - a) : o.width - o.to;
    if (ligament < 2.0 * delta)
      out.push_back({"crack_length", "crack length " + fmt(a) + " m leaves " + fmt(std::max(ligament, 0.0)) +
                                         " m of ligament, less than two horizons (" + fmt(2.0 * delta) + " m)"});
    if (a > 0.0 && a < delta && p.type != StandardType::kfield)
      out.push_back({"crack_length", "crack length " + fmt(a) + " m is shorter than the horizon " + fmt(delta) + " m"});
  }
  if (info.bend_beam && o.span > o.length - 2.0 * delta)
    out.push_back({"span", "support span " + fmt(o.span) + " m does not fit in the beam of length " + fmt(o.length) +
                               " m (the rollers need one horizon of beam outside them)"});
  if (info.inner_span)
    for (const auto& e : check_inner_span(p, standard_outline(p), delta, "a horizon")) out.push_back(e);
  return out;
}

PdStandardSpecimen build_pd_standard(const StandardParameters& p, const PdGridOptions& g) {
  const std::string what = std::string(standard_type_name(p.type)) + " peridynamic specimen";
  throw_if_problems(what, check_pd_standard(p, g));
  const PdOutline o = pd_outline(p, g.dx);
  PdStandardSpecimen s;
  s.type = p.type;
  s.outline_width = o.width;
  s.outline_height = o.height;
  s.crack_y = o.crack_y;
  s.crack_from = o.from;
  s.crack_to = o.to;
  s.span = o.span;
  s.length = o.length;
  s.inner_span = o.inner_span;
  s.crack_length = p.type == StandardType::ct ? o.to - 0.25 * p.width : o.to - o.from;
  pd::GridSpec spec;
  spec.dim = g.dim;
  spec.dx = g.dx;
  spec.horizon_factor = g.horizon_factor;
  spec.thickness = p.thickness;
  spec.partial_volume = g.partial_volume;
  spec.lo = {0.0, 0.0, 0.0};
  spec.hi = {o.width, o.height, g.dx};
  s.model = pd::build_grid(spec);
  // the cut starts outside the outline for an edge crack, so that the mouth bonds break too
  const double from = p.type == StandardType::centre_crack ? o.from : -g.dx;
  pd::cut_segment(s.model, {from, o.crack_y}, {o.to, o.crack_y});
  const auto& m = s.model;
  const double delta = m.delta;
  auto collect = [&](const char* name, auto inside) {
    PointSet set{name, {}};
    for (std::size_t i = 0; i < m.size(); ++i)
      if (inside(m.x[i], m.y[i])) set.points.push_back(static_cast<int>(i));
    if (set.points.empty()) throw std::invalid_argument(what + ": point set '" + set.name + "' is empty");
    s.sets.push_back(std::move(set));
  };
  // Supports, load points and pins are short lines of points through the ideal point, perpendicular to
  // the prescribed displacement: the line may turn about the point (a hinge), so it carries a force and no
  // moment. Rollers and the SE(B) load point: a row of points reaching one horizon into the face; pins: a
  // column of points one horizon above and below the pin centre.
  auto centre_of_cell = [&](double v) { return (std::floor(v / g.dx) + 0.5) * g.dx; };
  auto row_line = [&](const char* name, double y, double x_lo, double x_hi) {
    const double yr = centre_of_cell(y);
    collect(name, [&](double x, double yy) { return std::fabs(yy - yr) < 0.5 * g.dx && x >= x_lo && x <= x_hi; });
  };
  auto column_line = [&](const char* name, double x, double y) {
    const double xc = centre_of_cell(x);
    collect(name, [&](double xx, double yy) { return std::fabs(xx - xc) < 0.5 * g.dx && std::fabs(yy - y) <= delta; });
  };
  switch (p.type) {
    case StandardType::sent:
      if (p.pinned) {
        column_line("bottom_pin", 0.5 * o.width, delta);
        column_line("top_pin", 0.5 * o.width, o.height - delta);
        break;
      }
      [[fallthrough]];
    case StandardType::centre_crack:
      collect("bottom_grip", [&](double, double y) { return y < delta; });
      collect("top_grip", [&](double, double y) { return y > o.height - delta; });
      break;
    case StandardType::senb:
    case StandardType::sen4pb:
      // SE(B): the row through each ideal point. SEN(4PB): rows that mirror each other about the crack
      // line (an ideal point on a cell boundary would otherwise take the cell above it on both sides), so
      // that the grid, the supports and the load points are symmetric and the equal load-point
      // displacements share the load equally.
      for (const auto& c : bend_contacts(standard_outline(p))) {
        const double y =
            p.type == StandardType::senb
                ? c.y
                : o.crack_y + std::copysign((std::floor(std::fabs(c.from_mid) / g.dx) + 0.5) * g.dx, c.from_mid);
        if (c.x == 0.0)
          row_line(c.name, y, 0.0, delta);
        else
          row_line(c.name, y, o.width - delta, o.width);
      }
      break;
    case StandardType::ct:
      column_line("lower_pin", 0.25 * p.width, o.crack_y - 0.275 * p.width);
      column_line("upper_pin", 0.25 * p.width, o.crack_y + 0.275 * p.width);
      break;
    case StandardType::kfield:
      collect("ring", [&](double x, double y) { return std::min({x, y, o.width - x, o.height - y}) < delta; });
      break;
  }
  return s;
}

core::LoadPattern pd_standard_load_pattern(const PdStandardSpecimen& s, const StandardParameters& p,
                                           const StandardLoad& load) {
  core::LoadPattern L;
  auto prescribe = [&](int point, int component, double value) {
    L.dofs.push_back(2 * point + component);
    L.unit_values.push_back(value);
  };
  const double d = load.opening;
  const auto& m = s.model;
  // a pin: v on its column of points, u = 0 on the point nearest its centre (a hinge; both pins on one
  // vertical line also hold the rigid rotation)
  auto pin = [&](const char* name, double yc, double v) {
    const auto& pts = s.set(name);
    int mid = pts.front();
    for (int i : pts)
      if (std::fabs(m.y[static_cast<std::size_t>(i)] - yc) < std::fabs(m.y[static_cast<std::size_t>(mid)] - yc))
        mid = i;
    for (int i : pts) {
      if (i == mid) prescribe(i, 0, 0.0);
      prescribe(i, 1, v);
    }
  };
  switch (s.type) {
    case StandardType::sent:
      if (p.pinned) {
        const double delta = m.delta;
        pin("bottom_pin", delta, -0.5 * d);
        pin("top_pin", s.outline_height - delta, 0.5 * d);
        L.unit_displacement = d;
        break;
      }
      [[fallthrough]];
    case StandardType::centre_crack:
      for (const auto& [name, sign] : {std::pair{"bottom_grip", -0.5}, std::pair{"top_grip", 0.5}})
        for (int i : s.set(name)) {
          prescribe(i, 0, 0.0);
          prescribe(i, 1, sign * d);
        }
      L.unit_displacement = d;
      break;
    case StandardType::senb:
    case StandardType::sen4pb:
      for (const auto& c : bend_contacts(standard_outline(p))) {
        // v = 0 at the lower roller's point on the face, against the rigid slide along y
        const auto& pts = s.set(c.name);
        int leftmost = pts.front();
        for (int i : pts)
          if (m.x[static_cast<std::size_t>(i)] < m.x[static_cast<std::size_t>(leftmost)]) leftmost = i;
        for (int i : pts) {
          prescribe(i, 0, c.pushed ? -d : 0.0);
          if (c.hold_v && i == leftmost) prescribe(i, 1, 0.0);
        }
      }
      L.unit_displacement = d;
      break;
    case StandardType::ct:
      // each pin's middle point also has u = 0 (the load line), which removes the rigid rotation
      pin("lower_pin", s.crack_y - 0.275 * p.width, -0.5 * d);
      pin("upper_pin", s.crack_y + 0.275 * p.width, 0.5 * d);
      L.unit_displacement = d;
      break;
    case StandardType::kfield: {
      const double tip_x = kfield_crack_length(p);
      const double KI = load.stress_intensity * std::cos(p.phase_angle),
                   KII = load.stress_intensity * std::sin(p.phase_angle);
      double largest = 0.0;
      for (int i : s.set("ring")) {
        const double dx = m.x[static_cast<std::size_t>(i)] - tip_x, dy = m.y[static_cast<std::size_t>(i)] - s.crack_y;
        double u = 0.0, v = 0.0;
        crack_tip_displacement(load.compliance, KI, KII, std::hypot(dx, dy), std::atan2(dy, dx), u, v);
        prescribe(i, 0, u);
        prescribe(i, 1, v);
        largest = std::max({largest, std::fabs(u), std::fabs(v)});
      }
      if (!(largest > 0.0)) throw std::invalid_argument("kfield peridynamic specimen: the imposed K moves no point");
      L.unit_displacement = largest;
      break;
    }
  }
  L.reaction_weights.resize(L.dofs.size());
  for (std::size_t i = 0; i < L.dofs.size(); ++i) L.reaction_weights[i] = L.unit_values[i] / L.unit_displacement;
  return L;
}

}  // namespace toughness::specimens
