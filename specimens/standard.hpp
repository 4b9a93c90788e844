#pragma once
// The standard fracture specimens as brick lattices of any orientation: SENT (clamped grips), SE(B)
// three-point bend, SEN(4PB) four-point bend, C(T) compact tension, the centre-cracked panel and the K-field boundary
// layer (docs/physics.md section 3). Each generator reads parameters -> outline -> lattice -> pre-crack -> boundary
// sets -> load pattern, like the SENT exemplar (sent.hpp).
//
// One frame for all: the crack lies along +x on the line y = crack_y, opening in y. The brick rows make
// the angle `orientation` with the crack plane (0: the crack runs along a bed joint; 90 degrees: it
// crosses the rows), so the lattice is build_oriented_running_bond(..., orientation). The pre-crack is
// cut_line_crack: it follows the mortar around the bricks whatever the orientation.
//
// Outlines (W = width, a = crack_length as the parameter means it):
//   sent          [0, W] x [0, H], crack from x = 0 to a at mid-height; bands of particles along the bottom
//                 and top edges are clamped (u = theta = 0) and pulled apart, v = -+Delta/2.
//   senb          [0, W] x [0, L] with the beam along y: the crack runs from the tension face x = 0 to a
//                 at mid-length; rollers (u = 0) on the particles nearest (0, L/2 -+ S/2), the one at the
//                 lower roller also v = 0; the particle nearest (W, L/2) is pushed, u = -Delta (rotations
//                 free: point loads). L defaults to S + W/2, S to 4 W.
//   sen4pb        the senb beam, rollers and crack with two load points, the particles nearest
//                 (W, L/2 -+ S_i/2), each pushed u = -Delta; S_i defaults to S/2. Between them the beam is in
//                 pure bending, M = P (S - S_i) / 4 for the total load P.
//   ct            ASTM proportions: [0, 1.25 W] x [0, 1.2 W], load line x = W/4, crack from x = 0 to
//                 W/4 + a at y = 0.6 W; the pins are the particles nearest (W/4, 0.6 W -+ 0.275 W), pulled
//                 v = -+Delta/2 and held on the load line (u = 0), rotation free.
//   centre_crack  [0, W] x [0, H], crack of total length a centred on the panel; clamped grips as sent.
//   kfield        [0, W] x [0, W], crack from x = 0 to the centre; the particles along the outline get the
//                 anisotropic crack-tip displacements of K_I = K cos(psi), K_II = K sin(psi) about the tip
//                 (kfield.hpp), rotations free.
// Load pattern: the prescribed values at the given opening (the K-field: at the given K) and the reaction
// read as the work conjugate of the load-point displacement, P = sum_i R_i u_i / Delta, so that
// P Delta = 2 U exactly for a linear solve, whatever the loading.
#include <string>
#include <vector>

#include "brick_mortar/lattice.hpp"
#include "core/load_pattern.hpp"
#include "specimens/kfield.hpp"
#include "specimens/sent.hpp"

namespace toughness::specimens {

enum class StandardType { sent, senb, ct, centre_crack, kfield, sen4pb };

/// What a type is, written once for the builders, the manifest schema, the reader and the error
/// pointers: its name, which manifest key gives the outline's height (empty: the outline follows from the
/// width), whether that key is required, and whether it is a bend beam (the keys span and length, rollers
/// and load points from bend_contacts), with an inner span (two load points).
struct StandardTypeInfo {
  StandardType type;
  const char* name;
  const char* height_key;
  bool height_required;
  bool bend_beam;
  bool inner_span;
};
/// Every standard type, in the order the manifest lists them.
const std::vector<StandardTypeInfo>& standard_types();
const StandardTypeInfo& standard_type_info(StandardType t);

const char* standard_type_name(StandardType t);
/// False when `name` is not one of standard_types().
bool parse_standard_type(const std::string& name, StandardType& t);

struct StandardParameters {
  StandardType type = StandardType::sent;
  double width = 0.0;       ///< W (C(T): load line to back edge; K-field: side of the square)
  double height = 0.0;      ///< SENT, centre crack: panel height; SE(B): beam length (0: S + W/2)
  double span = 0.0;        ///< SE(B), SEN(4PB) support span S (0: 4 W)
  double inner_span = 0.0;  ///< SEN(4PB) load-point span S_i (0: S / 2)
  double thickness = 1.0;   ///< B
  double crack_length =
      0.0;  ///< a: from the mouth (SENT, SE(B), K-field), from the load line (C(T)), total (centre crack)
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

/// The outline of a specimen, written once for every discretisation (the table above): the rectangle
/// [0, width] x [0, height] and the crack on the line y = crack_y from x = cut_from (-1e300: from the
/// left edge) to cut_to. Bend beams: the support span, the beam length along y and (SEN(4PB)) the span
/// of the load points.
struct Outline {
  double width = 0.0, height = 0.0, crack_y = 0.0, cut_from = 0.0, cut_to = 0.0, span = 0.0, length = 0.0;
  double inner_span = 0.0;
  double area() const { return width * height; }
};
Outline standard_outline(const StandardParameters& p);

/// A point contact of a bend beam, at (x, y) on the face x = 0 (a roller) or x = W (a load point): u is
/// prescribed, -Delta where `pushed` (a load point) and 0 otherwise, and v = 0 too where `hold_v` (the
/// lower roller, against the rigid slide along the beam).
struct BendContact {
  const char* name;
  double x, y;
  double from_mid;  ///< y - L/2 as the half span gives it: -+S/2, -+S_i/2 or 0
  bool hold_v;
  bool pushed;
};
/// The rollers, then the load points, of a bend beam's outline: one load point at mid-length when the
/// inner span is 0 (SE(B)), two at L/2 -+ S_i/2 otherwise (SEN(4PB)).
std::vector<BendContact> bend_contacts(const Outline& o);

struct NamedSet {
  std::string name;
  std::vector<int> particles;
};

struct StandardSpecimen {
  StandardType type = StandardType::sent;
  BrickSpecimen base;  ///< lattice, thickness, crack_length as cut (measured like the parameter)
  double outline_width = 0.0, outline_height = 0.0;
  double crack_y = 0.0;             ///< the crack line
  double tip_x = 0.0;               ///< the (right) crack tip as cut
  double span = 0.0, length = 0.0;  ///< bend beams
  double inner_span = 0.0;          ///< SEN(4PB)
  std::vector<NamedSet> sets;       ///< boundary sets by name (grips, rollers, load points, pins, ring)
  /// The particles of set `name`; throws std::out_of_range when there is none.
  const std::vector<int>& set(const std::string& name) const;
};

/// Problems with the parameters (field: width, height, span, inner_span, thickness, crack_length,
/// orientation or architecture); empty when the specimen can be built. Cheap: builds nothing.
std::vector<SpecimenProblem> check_standard(const brick_mortar::Architecture& arch, const StandardParameters& p);

/// The SEN(4PB)'s inner span against its outline: positive, less than the support span, and at least
/// `gap` (`what` in words: a brick, a horizon) between the two load points and between a load point and
/// a roller. Field inner_span.
std::vector<SpecimenProblem> check_inner_span(const StandardParameters& p, const Outline& o, double gap,
                                              const char* what);

/// Throws std::invalid_argument with the problems of check_standard, or when a boundary set is empty.
StandardSpecimen build_standard(const brick_mortar::Architecture& arch, const StandardParameters& p);

/// What loads the specimen: the opening Delta, or for the K-field the stress intensity K and the
/// solid's compliance in the specimen axes (the field's shape).
struct StandardLoad {
  double opening = 0.0;
  double stress_intensity = 0.0;
  PlaneCompliance compliance{};
};

core::LoadPattern standard_load_pattern(const StandardSpecimen& s, const StandardParameters& p,
                                        const StandardLoad& load);

/// The handbook mode-I stress intensity per unit load, K / P [1/m^1.5], of the specimen with crack length
/// a (as the parameter measures it): SE(B) with S = 4 W, SEN(4PB) with its load points at least W from the
/// crack plane (pure bending), C(T) with a/W >= 0.2 and the centre crack under a remote stress P / (W B).
/// NaN where the handbook has no solution for this loading (SENT with clamped grips, SE(B) with another
/// span, SEN(4PB) with S_i < 2 W, the K-field, a/W out of range).
double handbook_k_per_load(const StandardSpecimen& s, const StandardParameters& p, double a);

}  // namespace toughness::specimens
