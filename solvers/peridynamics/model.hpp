#pragma once
// The peridynamic discretisation: a regular grid (square in 2D, simple cubic in 3D) of spacing dx over a
// box, points removed where the outline has holes or notches, and each point's neighbour family within
// the horizon delta = m dx, stored CSR and built once from a cell list.
//
// On a regular grid every bond is one of a small set of integer offsets (the stencil). A bond slot stores
// only its neighbour (4 bytes), its stencil entry (2 bytes) and its state (1 byte); the reference bond
// vector, length and partial-volume factor come from the stencil table, which stays in L1 cache. Each
// bond is stored from both ends, so a point's force is a gather over its own row: no scatter, no atomics,
// and bitwise the same result for any thread count.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "peridynamics/laws/pmb.hpp"

namespace toughness::peridynamics {

/// How a neighbour cut by the horizon sphere counts.
enum class PartialVolume {
  none,    ///< whole volume for |xi| <= delta, nothing beyond
  linear,  ///< beta = clamp((delta + dx/2 - |xi|) / dx, 0, 1): neighbours up to delta + dx/2 (Hu, Ha, Bobaru)
  lammps,  ///< LAMMPS PERI: the same ramp, but only neighbours with |xi| <= delta (beta = 1/2 at delta)
};

struct StencilBond {
  std::array<double, 3> xi{};  ///< reference bond vector x_j - x_i [m]
  double length = 0.0;         ///< |xi|
  double inv_length = 0.0;
  double beta = 1.0;  ///< partial-volume factor
  std::array<int, 3> offset{};
};

struct GridSpec {
  Dimension dim = Dimension::three;
  double dx = 0.0;
  double horizon_factor = 3.0;  ///< m: delta = m dx
  double thickness = 1.0;       ///< out-of-plane thickness in 2D [m]
  std::array<double, 3> lo{};   ///< box corner; points sit at cell centres lo + (i + 1/2) dx
  std::array<double, 3> hi{};
  PartialVolume partial_volume = PartialVolume::linear;
};

struct Box {
  std::array<double, 3> lo{};
  std::array<double, 3> hi{};
  bool contains(double x, double y, double z) const {
    return x >= lo[0] && x <= hi[0] && y >= lo[1] && y <= hi[1] && z >= lo[2] && z <= hi[2];
  }
};

struct PdModel {
  Dimension dim = Dimension::three;
  double dx = 0.0;
  double delta = 0.0;
  double thickness = 1.0;
  PartialVolume partial_volume = PartialVolume::linear;
  std::array<long long, 3> cells{1, 1, 1};  ///< grid sites per axis (points are numbered x fastest)
  std::array<double, 3> origin{};           ///< the box corner lo: grid coordinates are (x - origin) / dx

  std::vector<double> x, y, z;  ///< reference positions
  std::vector<double> volume;   ///< V_i [m^3]
  std::vector<double> scale;    ///< per-point surface-correction factor lambda_i (1 without correction)
  std::vector<std::uint8_t> no_fail;

  std::vector<std::int64_t> row;       ///< CSR offsets, size n + 1
  std::vector<std::int32_t> neighbor;  ///< j of each bond slot
  std::vector<std::uint16_t> bond;     ///< stencil entry of each bond slot
  std::vector<std::uint8_t> broken;    ///< 1 once the bond has failed
  std::vector<StencilBond> stencil;

  std::size_t size() const { return x.size(); }
  std::size_t bond_slots() const { return neighbor.size(); }
  int spatial_dim() const { return spatial_dimension(dim); }
};

/// Builds the grid over spec's box, keeping the points for which keep(x, y, z) is true (all when empty),
/// and the neighbour families. Throws std::invalid_argument on a bad spec (dx <= 0, m < 1, a box side
/// that is not a whole number of dx, no points left).
PdModel build_grid(const GridSpec& spec, const std::function<bool(double, double, double)>& keep = {});

/// Slot of bond (j -> i) given slot k of (i -> j); the columns of a row are sorted.
std::int64_t reverse_slot(const PdModel& m, std::size_t i, std::int64_t k);

/// Breaks every bond that crosses the 2D segment p-q (z ignored). Returns bonds broken (slots / 2).
///
/// The rule is stated in grid coordinates X = (x - origin) / dx, in which the points sit at cell centres
/// (i + 1/2, j + 1/2). The segment's ends are rounded to the nearest 2^-30 cell; everything after that is
/// exact integer arithmetic. A bond is cut when its two points lie strictly on opposite sides of the line
/// through p and q and that line meets the bond between p and q, the ends included: a bond through an end
/// exactly (a crack tip on a cell boundary, met by the mirror pairs of bonds (a, b) and (-a, b), or at a
/// cell centre, met by the bonds along y) is cut. For a crack along +x on a cell boundary Y = c from X_p
/// to X_q, a bond is cut iff the abscissa X* of its crossing with Y = c satisfies X_p <= X* <= X_q. The cut
/// set is symmetric about the crack line, lengths that round to the same 2^-30 cell cut the same bonds,
/// and moving both ends by whole cells moves the cut set by whole cells.
std::size_t cut_segment(PdModel& m, std::array<double, 2> p, std::array<double, 2> q);
/// Breaks every bond crossing the parallelogram origin + a edge1 + b edge2, a, b in [0, 1] (3D).
std::size_t cut_parallelogram(PdModel& m, std::array<double, 3> origin, std::array<double, 3> edge1,
                              std::array<double, 3> edge2);

/// Marks points inside box as no-fail: their bonds never break.
std::size_t mark_no_fail(PdModel& m, const Box& box);

/// Points inside box.
std::vector<std::int32_t> points_in(const PdModel& m, const Box& box);

/// Sum over intact (or all) bonds of beta V_j.
double family_volume(const PdModel& m, std::size_t i, bool intact_only);

/// phi_i = 1 - (intact neighbour volume) / (all neighbour volume), per point.
std::vector<double> damage(const PdModel& m);
std::size_t broken_bonds(const PdModel& m);  ///< broken slots / 2

/// The PMB surface correction (the "energy method"): lambda_i = W_continuum / W_i under a uniform stretch,
/// applied to a bond as (lambda_i + lambda_j) / 2. It removes the softening of points near free surfaces
/// and the quadrature error of the discrete family.
void apply_pmb_surface_correction(PdModel& m);

}  // namespace toughness::peridynamics
