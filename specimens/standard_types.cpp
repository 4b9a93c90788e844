// The standard specimen types: one geometry function and one handbook solution each, and the table that
// names them (geometry.hpp). A new type is a function here, its row in standard_types() and its
// enumerator; the builders, the manifest schema and the fracture analysis follow from them.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "specimens/geometry.hpp"
#include "specimens/handbook.hpp"

namespace toughness::specimens {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Clamped grips along the bottom and top edges, pulled apart v = -+Delta/2.
std::vector<Band> grips() {
  return {{"bottom_grip", Edges::bottom, -0.5, false}, {"top_grip", Edges::top, 0.5, false}};
}

/// Pins of a compact specimen on its load line x: v = -+Delta/2 at 0.275 W below and above the crack
/// plane, each also held on the load line (u = 0). Under a load symmetric about the crack plane the
/// horizontal pin forces vanish, so this only removes the rigid rotation.
std::vector<Contact> compact_pins(double x, double W) {
  return {{"lower_pin", Face::none, x, -0.275 * W, 1, -0.5, true},
          {"upper_pin", Face::none, x, 0.275 * W, 1, 0.5, true}};
}

/// A bend beam along y: the rollers on the tension face x = 0 at -+S/2 from mid-length (u = 0, the lower
/// one also v = 0 against the rigid slide along the beam), and the load points on x = W pushed
/// u = -Delta: one at mid-length (inner span 0) or two at -+S_i/2.
std::vector<Contact> bend_contacts(double span, double inner_span) {
  const double s = 0.5 * span, si = 0.5 * inner_span;
  std::vector<Contact> c{{"lower_roller", Face::left, 0.0, -s, 0, 0.0, true},
                         {"upper_roller", Face::left, 0.0, s, 0, 0.0, false}};
  if (inner_span > 0.0) {
    c.push_back({"lower_load_point", Face::right, 0.0, -si, 0, -1.0, false});
    c.push_back({"upper_load_point", Face::right, 0.0, si, 0, -1.0, false});
  } else {
    c.push_back({"load_point", Face::right, 0.0, 0.0, 0, -1.0, false});
  }
  return c;
}

/// An edge crack from the mouth at x = 0 to x = tip, measured from `origin`.
Outline edge_cracked(double width, double height, double crack_y, double tip, double origin) {
  Outline o;
  o.width = width;
  o.height = height;
  o.crack_y = crack_y;
  o.cut_to = tip;
  o.crack_origin = origin;
  o.crack_length = tip - origin;
  return o;
}

/// SENT: [0, W] x [0, H], the crack from x = 0 to a at mid-height; clamped grips, or a pin at the middle
/// of each end.
SpecimenGeometry sent(const StandardParameters& p) {
  SpecimenGeometry g{edge_cracked(p.width, p.height, 0.5 * p.height, p.crack_length, 0.0), {}, {}};
  if (p.pinned)
    g.contacts = {{"bottom_pin", Face::bottom, 0.5 * p.width, 0.0, 1, -0.5, true},
                  {"top_pin", Face::top, 0.5 * p.width, 0.0, 1, 0.5, true}};
  else
    g.bands = grips();
  return g;
}

/// SE(B) and SEN(4PB): [0, W] x [0, L], the beam along y, the crack from the tension face x = 0 at
/// mid-length. S defaults to 4 W and L to S + W/2; S_i (SEN(4PB)) to S / 2, the quarter-point fixture of
/// the ASTM flexure standards (C1161, C1421), which with S = 4 W puts the load points W from the crack
/// plane, where the pure-bending handbook K applies.
SpecimenGeometry bend_beam(const StandardParameters& p, double inner_span) {
  const double W = p.width;
  const double S = p.span > 0.0 ? p.span : 4.0 * W;
  const double L = p.height > 0.0 ? p.height : S + 0.5 * W;
  SpecimenGeometry g{edge_cracked(W, L, 0.5 * L, p.crack_length, 0.0), {}, bend_contacts(S, inner_span)};
  g.outline.span = S;
  g.outline.length = L;
  g.outline.inner_span = inner_span;
  return g;
}
SpecimenGeometry senb(const StandardParameters& p) { return bend_beam(p, 0.0); }
SpecimenGeometry sen4pb(const StandardParameters& p) {
  const double S = p.span > 0.0 ? p.span : 4.0 * p.width;
  return bend_beam(p, p.inner_span > 0.0 ? p.inner_span : 0.5 * S);
}

/// C(T), ASTM proportions: [0, 1.25 W] x [0, 1.2 W], the load line x = W/4, the crack from x = 0 to
/// W/4 + a at y = 0.6 W.
SpecimenGeometry ct(const StandardParameters& p) {
  const double W = p.width;
  return {edge_cracked(1.25 * W, 1.2 * W, 0.6 * W, 0.25 * W + p.crack_length, 0.25 * W), {}, compact_pins(0.25 * W, W)};
}

/// DC(T), ASTM E399's disk-shaped compact specimen: the disk of diameter D = 1.35 W inscribed in
/// [0, D] x [0, D], the load line x = 0.35 W (W from it to the back of the disk), the crack along the
/// diameter y = D/2 from the front x = 0 to 0.35 W + a, the pins as the C(T)'s.
SpecimenGeometry dct(const StandardParameters& p) {
  const double W = p.width, R = 0.675 * W;
  SpecimenGeometry g{
      edge_cracked(2.0 * R, 2.0 * R, R, 0.35 * W + p.crack_length, 0.35 * W), {}, compact_pins(0.35 * W, W)};
  g.outline.inside = [R](double x, double dy) { return (x - R) * (x - R) + dy * dy <= R * R; };
  g.outline.fill = 0.25 * M_PI;
  return g;
}

/// Centre crack: [0, W] x [0, H], the crack of total length a centred on the panel; clamped grips.
SpecimenGeometry centre_crack(const StandardParameters& p) {
  const double W = p.width, a = p.crack_length;
  SpecimenGeometry g{{}, grips(), {}};
  g.outline.width = W;
  g.outline.height = p.height;
  g.outline.crack_y = 0.5 * p.height;
  g.outline.cut_from = 0.5 * (W - a);
  g.outline.cut_to = 0.5 * (W + a);
  g.outline.crack_length = a;
  return g;
}

/// K-field boundary layer: [0, W] x [0, W], the crack from x = 0 to the centre (or to a), the ring along
/// the outline given the crack-tip displacements of K_I = K cos(psi), K_II = K sin(psi) (kfield.hpp).
SpecimenGeometry kfield(const StandardParameters& p) {
  const double W = p.width;
  return {edge_cracked(W, W, 0.5 * W, kfield_crack_length(p), 0.0), {{"ring", Edges::all, 0.0, true}}, {}};
}

double senb_k(const Outline& o, const StandardParameters& p, double a) {
  const double W = p.width;
  if (std::fabs(o.span / W - 4.0) > 1e-9) return kNaN;
  return o.span / (p.thickness * std::pow(W, 1.5)) * senb_f(a / W);
}
/// Pure bending between the load points once they lie a beam depth from the crack plane:
/// sigma = 6 M / (B W^2) with M = P (S - S_i) / 4.
double sen4pb_k(const Outline& o, const StandardParameters& p, double a) {
  const double W = p.width;
  if (!(o.inner_span >= 2.0 * W * (1.0 - 1e-9))) return kNaN;
  return 1.5 * (o.span - o.inner_span) / (p.thickness * W * W) * std::sqrt(M_PI * a) * sen4pb_F(a / W);
}
double ct_k(const Outline&, const StandardParameters& p, double a) {
  if (a / p.width < 0.2) return kNaN;
  return ct_f(a / p.width) / (p.thickness * std::sqrt(p.width));
}
double dct_k(const Outline&, const StandardParameters& p, double a) {
  if (a / p.width < 0.2) return kNaN;
  return dct_f(a / p.width) / (p.thickness * std::sqrt(p.width));
}
double centre_crack_k(const Outline&, const StandardParameters& p, double a) {
  return std::sqrt(M_PI * 0.5 * a) * centre_crack_F(a / p.width) / (p.width * p.thickness);
}
/// Tada's uniform tension: pinned ends far enough from the crack plane (clamped grips restrain the
/// bending the one-sided crack causes: the pinned G is 1.5x to 3x the clamped one at H = 4 W).
double sent_k(const Outline&, const StandardParameters& p, double a) {
  const double W = p.width;
  if (!p.pinned || !(p.height >= 3.0 * W)) return kNaN;
  return std::sqrt(M_PI * a) * sent_F(a / W) / (W * p.thickness);
}
double no_handbook(const Outline&, const StandardParameters&, double) { return kNaN; }

}  // namespace

const std::vector<StandardTypeInfo>& standard_types() {
  // {type, name, height key, height required, bend beam, inner span, geometry, handbook K / P}
  static const std::vector<StandardTypeInfo> all{
      {StandardType::sent, "sent", "height", true, false, false, sent, sent_k},
      {StandardType::senb, "senb", "length", false, true, false, senb, senb_k},
      {StandardType::sen4pb, "sen4pb", "length", false, true, true, sen4pb, sen4pb_k},
      {StandardType::ct, "ct", "", false, false, false, ct, ct_k},
      {StandardType::dct, "dct", "", false, false, false, dct, dct_k},
      {StandardType::centre_crack, "centre_crack", "height", true, false, false, centre_crack, centre_crack_k},
      {StandardType::kfield, "kfield", "", false, false, false, kfield, no_handbook},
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

SpecimenGeometry standard_geometry(const StandardParameters& p) { return standard_type_info(p.type).geometry(p); }

double handbook_k_per_load(const StandardParameters& p, double a) {
  try {
    return standard_type_info(p.type).handbook_k_per_load(standard_outline(p), p, a);
  } catch (const std::invalid_argument&) {
    return kNaN;
  }
}

bool in_band(const Band& b, const Outline& o, double depth, double x, double y) {
  switch (b.edges) {
    case Edges::bottom:
      return y < depth;
    case Edges::top:
      return y > o.height - depth;
    case Edges::all:
      return std::min({x, y, o.width - x, o.height - y}) < depth;
  }
  return false;
}

double ligament(const Outline& o) {
  if (o.interior_crack()) return std::min(o.cut_from, o.width - o.cut_to);
  return o.width - o.cut_to;
}

}  // namespace toughness::specimens
