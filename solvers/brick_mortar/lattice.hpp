#pragma once
// The running-bond brick lattice: bricks (rigid particles) and the mortar interfaces between them, both
// stored as structures of arrays. Geometry only; no material law and no loading live here.
#include <cstdint>
#include <string>
#include <vector>

namespace toughness::brick_mortar {

/// `Architecture::segments` for elastic bricks whose segments are graded from the shear-lag decay length.
inline constexpr int kAutoSegments = 0;
/// The most segments a brick may have (refinement studies; a manifest allows up to 64).
inline constexpr int kMaxSegments = 256;

/// Geometry of the brick-and-mortar architecture (docs/physics.md section 1). SI units.
struct Architecture {
  double brick_length = 0.0;     ///< L
  double brick_thickness = 0.0;  ///< t
  double bed_thickness = 0.0;    ///< h, mortar between rows
  double head_thickness = 0.0;   ///< t1, mortar between bricks of one row
  double overlap = 0.5;          ///< s in (0, 1): row j is shifted by s (L + t1) (j mod 2)
  /// Rigid segments per brick: 1 is the rigid brick; 3..kMaxSegments elastic bricks of that many segments, uniform
  /// between the overlap points (segment_edges); kAutoSegments elastic bricks graded from decay_length.
  int segments = 1;
  double decay_length = 0.0;  ///< shear-lag decay length L / k2 = sqrt(E_b t h / G_m) [m], for kAutoSegments

  bool elastic() const { return segments != 1; }
  double period() const { return brick_length + head_thickness; }
  double row_pitch() const { return brick_thickness + bed_thickness; }
  /// Empty when valid, else a sentence saying what is wrong.
  std::string check() const;
};

/// The particles of the lattice, reference configuration: rigid bricks, or the n_s rigid segments of
/// each elastic brick. Degrees of freedom (u, v, theta) per particle are numbered 3 i + {0, 1, 2}.
struct Particles {
  std::vector<double> cx, cy;  ///< reference centre
  std::vector<double>
      length;  ///< along the row (partial bricks are shorter than L; a segment its share, segment_edges)
  std::vector<double> thickness;  ///< along y
  std::vector<int> row;           ///< row index, 0 at the bottom
  std::vector<int> parent;        ///< index of the brick this particle belongs to (itself when n_s = 1)
  std::size_t size() const { return cx.size(); }
};

/// Geometric growth ratio of graded segments and the first segment's size as a fraction of the decay
/// length (chosen by the measurements of docs/verification.md, "Elastic bricks").
inline constexpr double kSegmentGrowth = 2.0, kEndSegmentFraction = 0.1;
/// Graded segments resolve at least k2 = kMinGradedK2: nearly rigid bricks still get end segments of L / 60.
inline constexpr double kMinGradedK2 = 6.0;

/// The segment edges of a whole brick, from its left end (0) to L, in a row with (odd_row) or without
/// the shift s (L + t1). A brick of an elastic lattice is split where the head joints of the rows above
/// and below meet it, so that the stretch of bed mortar each segment faces is bounded by segment edges of
/// both rows (bed interfaces then join segments of equal extent); the head gap itself, where the brick
/// faces no bed mortar, is one segment. A shifted row's brick is the mirror image of an unshifted one's. Between these
/// points the segments are uniform (n_s given) or grow geometrically (ratio kSegmentGrowth) from kEndSegmentFraction
/// min(L / k2, L / kMinGradedK2) at both ends of each stretch, where the shear transfer concentrates. {0, L} for rigid
/// bricks.
std::vector<double> segment_edges(const Architecture& arch, bool odd_row);

/// The brick length a link between two segments stands for: the distance between their centres, plus
/// the outer half of a segment that ends its brick. The links then carry the compliance of the whole
/// brick, and a head joint, which acts on the end face of a rigid end segment, sees the brick end's
/// displacement rather than that of a point half a segment inside (a first-order error otherwise).
inline double link_span(double centre_distance, bool a_ends_brick, double length_a, bool b_ends_brick,
                        double length_b) {
  return centre_distance + (a_ends_brick ? 0.5 * length_a : 0.0) + (b_ends_brick ? 0.5 * length_b : 0.0);
}

/// Bed and head joints are mortar; a link is the elastic section joining two segments of one brick.
enum class JointKind : std::uint8_t { bed = 0, head = 1, link = 2 };

/// Law slots of an interface: 0 bed mortar, 1 head mortar, higher slots for user-placed weak interfaces.
inline constexpr int kBedLaw = 0, kHeadLaw = 1, kMaxLaws = 8;

/// Mortar interfaces. Interface k joins brick a[k] to brick b[k]; its material points on each brick are
/// linear in the Gauss coordinate xi in [-1, 1] between the arms r?0 (xi = -1) and r?1 (xi = +1),
/// measured from the brick centre. n is the reference unit normal pointing from a to b.
struct Interfaces {
  std::vector<int> a, b;
  std::vector<JointKind> kind;
  std::vector<double> length;                  ///< l, interface length in the plane
  std::vector<double> ra0x, ra0y, ra1x, ra1y;  ///< arms on brick a
  std::vector<double> rb0x, rb0y, rb1x, rb1y;  ///< arms on brick b
  std::vector<double> nx, ny;                  ///< reference normal, a -> b
  std::vector<double> x0, y0, x1, y1;          ///< mid-plane segment of the joint (for crack placement and maps)
  std::vector<double> span;                    ///< links: link_span (k = modulus / span); 0 for mortar
  std::vector<std::uint8_t> intact;            ///< 1 intact, 0 removed (pre-crack)
  std::vector<std::uint8_t> law;               ///< law slot (kBedLaw, kHeadLaw, or a defect's slot)
  std::size_t size() const { return a.size(); }
  std::size_t count_intact() const;
};

struct BrickLattice {
  Architecture arch;
  double width = 0.0;   ///< specimen extent in x
  double height = 0.0;  ///< actual extent in y: rows t + (rows - 1) h
  int rows = 0;
  int num_bricks = 0;  ///< whole or partial bricks (particles / n_s)
  Particles particles;
  Interfaces interfaces;
};

/// Bricks shorter than this fraction of L, left where the outline cuts a brick, are dropped.
inline constexpr double kMinPartialBrickFraction = 0.05;

/// A rectangle [0, width] x [0, ~height] filled with the running bond, rows parallel to x. Bricks cut by
/// the outline become partial bricks. The number of rows is the largest that fits in `height`.
/// Throws std::invalid_argument when the architecture is invalid or fewer than 2 rows or 2 bricks fit.
BrickLattice build_running_bond(const Architecture& arch, double width, double height);

/// The rectangle [0, width] x [0, height] filled with the running bond whose rows make the angle
/// `angle` [rad] with the x axis (the lattice is rotated about the rectangle's centre). Every brick
/// segment is clipped by the outline: a particle sits at the centroid of its clipped polygon, segments
/// with less than kMinPartialBrickFraction of their area inside are dropped, and each joint keeps the
/// part of its mid-plane inside the outline. `row` is the lattice row counted from the lowest one that
/// holds a particle. With angle 0 rows are not rounded to whole rows (build_running_bond does that).
/// Throws std::invalid_argument when the architecture is invalid or fewer than 2 particles remain.
BrickLattice build_oriented_running_bond(const Architecture& arch, double width, double height, double angle);

/// Removes the bed-joint interfaces on the bed line above row `line_row` whose centre lies at x < tip_x.
/// Returns the crack length actually cut: the largest x of a removed interface (0 if none).
double cut_bed_joint_crack(BrickLattice& lattice, int line_row, double tip_x);

/// A straight pre-crack along the line y = line_y for x in [x_from, x_to] that follows the mortar: removes
/// every intact interface (mortar or link) whose two particle centres lie on opposite sides of the line
/// and whose mid-plane midpoint has x in [x_from, x_to]. The particles above the crack are then joined to
/// those below only beyond its ends, whatever the lattice orientation (along a bed joint, across the
/// rows, or a staircase of bed and head joints in between). Returns the x-extent of what was cut: the
/// smallest and largest x of the removed mid-planes ({0, 0} when nothing was cut).
struct CutExtent {
  double x_min = 0.0, x_max = 0.0;
  int interfaces = 0;
};
CutExtent cut_line_crack(BrickLattice& lattice, double line_y, double x_from, double x_to);

/// Defects: removes the given bricks (all their segments and interfaces) and renumbers the rest.
/// Throws std::invalid_argument on an index out of range.
void remove_bricks(BrickLattice& lattice, const std::vector<int>& bricks);

/// Keeps the largest connected part of the lattice (particles joined by intact interfaces) and removes
/// the bricks of every other part: slivers at the corners of an oriented outline, or bits a pre-crack cut
/// loose, that no boundary condition would hold. Returns the number of bricks removed.
int keep_largest_connected_part(BrickLattice& lattice);

/// Defects: puts the intact mortar interfaces whose mid-point lies in the axis-aligned box into law slot
/// `slot` (2 .. kMaxLaws - 1), e.g. a weaker mortar. Returns how many interfaces changed.
int assign_law_in_box(BrickLattice& lattice, double x0, double y0, double x1, double y1, int slot);

}  // namespace toughness::brick_mortar
