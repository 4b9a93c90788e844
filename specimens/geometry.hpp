#pragma once
// The standard fracture specimens free of any discretisation. A type is one geometry function
// (standard_types.cpp) that gives the outline, the crack and the named boundary regions with what each
// prescribes, plus its row in standard_types(); the brick builder (standard.hpp) and the peridynamic
// builder (pd_standard.hpp) discretise any geometry, and the manifest schema follows from the row.
//
// One frame for all: the crack lies along +x on the line y = crack_y, opening in y (docs/physics.md
// section 3 has each type's outline and loads).
#include <functional>
#include <string>
#include <vector>

namespace toughness::specimens {

enum class StandardType { sent, senb, ct, centre_crack, kfield, sen4pb, dct };

struct StandardParameters {
  StandardType type = StandardType::sent;
  double width = 0.0;       ///< W (C(T), DC(T): load line to back edge; K-field: side of the square)
  double height = 0.0;      ///< SENT, centre crack: panel height; SE(B): beam length (0: S + W/2)
  double span = 0.0;        ///< SE(B), SEN(4PB) support span S (0: 4 W)
  double inner_span = 0.0;  ///< SEN(4PB) load-point span S_i (0: S / 2)
  double thickness = 1.0;   ///< B
  /// a: from the mouth (SENT, SE(B), K-field), from the load line (C(T), DC(T)), total (centre crack)
  double crack_length = 0.0;
  double orientation = 0.0;  ///< angle between the crack plane and the brick rows [rad]
  double phase_angle = 0.0;  ///< K-field mode mix psi [rad]
  /// SENT: loaded through a pin at the middle of each end (free rotation: far from the pins the strip is
  /// in uniform tension, Tada's handbook case) instead of clamped grips. Peridynamic specimens only.
  bool pinned = false;
};

/// The crack length of a K-field: as given, or to the centre of the square when none is given (0).
inline double kfield_crack_length(const StandardParameters& p) {
  return p.crack_length > 0.0 ? p.crack_length : 0.5 * p.width;
}

/// The outline: the rectangle [0, width] x [0, height], cut to `inside` where one is given (the disk of a
/// DC(T)), and the crack on the line y = crack_y from x = cut_from (-1e300: from the left edge, the mouth)
/// to the tip at cut_to. Its length is measured from x = crack_origin (the mouth, or the load line of a
/// compact specimen) to the tip, or between the two tips of an interior crack (nominally crack_length).
/// Bend beams: the support span, the beam length along y and (SEN(4PB)) the span of the load points.
struct Outline {
  double width = 0.0, height = 0.0, crack_y = 0.0;
  double cut_from = -1e300, cut_to = 0.0, crack_origin = 0.0, crack_length = 0.0;
  double span = 0.0, length = 0.0, inner_span = 0.0;
  /// Whether (x, y - crack_y) lies in the solid; empty: the whole rectangle.
  std::function<bool(double x, double dy)> inside;
  double fill = 1.0;  ///< the fraction of the rectangle inside the outline
  bool interior_crack() const { return cut_from > -1e299; }
  /// The crack length of a cut from x_min to x_max, measured like the parameter: from the origin to the
  /// tip, or tip to tip for an interior crack.
  double measured_length(double x_min, double x_max) const {
    return interior_crack() ? x_max - x_min : x_max - crack_origin;
  }
  double area() const { return fill * width * height; }
};

enum class Edges { bottom, top, all };

/// A band of the solid along outline edges (bricks: the particles that touch them; peridynamics: the
/// points within one horizon). A grip is clamped: u = 0, v = v_per_opening Delta and no rotation. The
/// K-field ring instead takes the crack-tip displacements of the applied K about the crack tip.
struct Band {
  const char* name;
  Edges edges;
  double v_per_opening;
  bool crack_tip_field;
};

/// Whether (x, y) lies within `depth` of the band's edges.
bool in_band(const Band& b, const Outline& o, double depth, double x, double y);

enum class Face { none, left, right, bottom, top };

/// A support, load point or pin: displacement component `along` (0: u, 1: v) = per_opening Delta, and
/// the other component held at 0 where `hold` (a pin on the load line, the roller against the rigid
/// slide along the beam). The point is (x, crack_y + dy), with x or y on `face` where one is named.
/// Bricks: the particle nearest the point. Peridynamics: a line of points along `along`, one cell wide,
/// within one horizon of the point, held at its point nearest to it, so that the line turns about it (a
/// hinge: a force and no moment).
struct Contact {
  const char* name;
  Face face;
  double x, dy;
  int along;
  double per_opening;
  bool hold;
};

/// A contact's ideal point on outline o (the outline as discretised): (x, crack_y + dy), with the
/// coordinate of its face where it names one.
struct Point2 {
  double x, y;
};
inline Point2 contact_point(const Contact& c, const Outline& o) {
  return {c.face == Face::left    ? 0.0
          : c.face == Face::right ? o.width
                                  : c.x,
          c.face == Face::bottom ? 0.0
          : c.face == Face::top  ? o.height
                                 : o.crack_y + c.dy};
}

struct SpecimenGeometry {
  Outline outline;
  std::vector<Band> bands;
  std::vector<Contact> contacts;
  bool crack_tip_field() const {
    for (const auto& b : bands)
      if (b.crack_tip_field) return true;
    return false;
  }
};

/// A standard type, written once for the builders, the manifest schema, the reader and the error
/// pointers: its name, the manifest key of the outline's height (empty: the outline follows from the
/// width) and whether it is required, whether it is a bend beam (the keys span and length) with an inner
/// span (two load points), its geometry and its handbook K per unit load.
struct StandardTypeInfo {
  StandardType type;
  const char* name;
  const char* height_key;
  bool height_required;
  bool bend_beam;
  bool inner_span;
  SpecimenGeometry (*geometry)(const StandardParameters&);
  /// K_I / P [1/m^1.5] at crack length a (as the parameter measures it), NaN where the handbook has no
  /// solution for this loading.
  double (*handbook_k_per_load)(const Outline&, const StandardParameters&, double a);
};
/// Every standard type, in the order the manifest lists them.
const std::vector<StandardTypeInfo>& standard_types();
const StandardTypeInfo& standard_type_info(StandardType t);

const char* standard_type_name(StandardType t);
/// False when `name` is not one of standard_types().
bool parse_standard_type(const std::string& name, StandardType& t);

/// The geometry of p's type (its row's geometry function).
SpecimenGeometry standard_geometry(const StandardParameters& p);
inline Outline standard_outline(const StandardParameters& p) { return standard_geometry(p).outline; }

/// The handbook mode-I stress intensity per unit load, K / P [1/m^1.5], at crack length a: SE(B) with
/// S = 4 W, SEN(4PB) with its load points at least W from the crack plane (pure bending), C(T) and DC(T)
/// with a/W >= 0.2, the pinned SENT at H >= 3 W and the centre crack under a remote stress P / (W B).
/// NaN where the handbook has no solution for this loading (SENT with clamped grips, SE(B) with another
/// span, SEN(4PB) with S_i < 2 W, the K-field, a/W out of range).
double handbook_k_per_load(const StandardParameters& p, double a);

/// The uncracked length of the crack line between an outline edge and a tip: the shortest, for an
/// interior crack.
double ligament(const Outline& o);

}  // namespace toughness::specimens
