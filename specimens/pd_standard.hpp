#pragma once
// The standard specimens of geometry.hpp as peridynamic grids: any type's outline, crack and boundary
// regions on a square grid of spacing dx with the points at cell centres (the outline's shape keeps the
// points inside it), the pre-crack as the bonds that cross the crack line behind the tip (cut_segment's
// rule in grid coordinates, peridynamics/model.hpp: the bonds through a tip are cut, and lengths that agree
// to 2^-30 cell cut the same bonds), and boundary sets of points:
//   bands     grips: the points within one horizon of the bottom and top edges, clamped (u = 0) and
//             pulled apart; the K-field ring: the points within one horizon of the outline, given the
//             isotropic (or any anisotropic) crack-tip displacements of K about the requested tip;
//   contacts  a line of points one cell wide along the prescribed displacement, within one horizon of
//             the ideal point: rows (rollers, load points; a row at an offset from the crack line mirrors
//             its partner's, so that symmetric supports stay symmetric on the grid) and columns (pins),
//             the other component held at the line's point nearest the ideal point (a hinge, no moment).
// Outline sides are rounded to whole cells; the crack line is put on the nearest cell boundary so that no
// point sits on it; an interior crack is centred on the rounded outline. The load pattern numbers DOFs
// 2 i + {0, 1} and reads P as the work conjugate of Delta.
#include <vector>

#include "core/load_pattern.hpp"
#include "peridynamics/model.hpp"
#include "specimens/standard.hpp"

namespace toughness::specimens {

struct PdGridOptions {
  peridynamics::Dimension dim = peridynamics::Dimension::plane_strain;
  double dx = 0.0;
  double horizon_factor = peridynamics::GridSpec{}.horizon_factor;
  peridynamics::PartialVolume partial_volume = peridynamics::GridSpec{}.partial_volume;
};

struct PointSet {
  std::string name;
  std::vector<int> points;
};

struct PdStandardSpecimen {
  StandardType type = StandardType::sent;
  peridynamics::PdModel model;
  Outline outline;  ///< the geometry's outline on the grid (sides whole cells, the crack line a cell boundary)
  double crack_length = 0.0;   ///< as the parameter measures it
  std::vector<PointSet> sets;  ///< the geometry's bands, then its contacts
  std::vector<int> hinges;     ///< per contact: the point its line turns about
  const std::vector<int>& set(const std::string& name) const;
  /// The crack tip(s): (crack_to, crack_y), and (crack_from, crack_y) for the centre crack.
  std::vector<std::array<double, 2>> tips() const;
};

/// Problems of the parameters on this grid (fewer than 8 cells across a side, a ligament shorter than two
/// horizons, the standard checks of the outline); empty when the specimen can be built.
std::vector<SpecimenProblem> check_pd_standard(const StandardParameters& p, const PdGridOptions& g);

/// Throws std::invalid_argument with the problems of check_pd_standard.
PdStandardSpecimen build_pd_standard(const StandardParameters& p, const PdGridOptions& g);

/// The grid points build_pd_standard makes for p on spacing dx (the outline rounded to whole cells),
/// without building anything.
double pd_standard_points(const StandardParameters& p, double dx);

/// The prescribed DOFs at opening Delta (the K-field: at K with compliance S, centred on p's crack tip).
core::LoadPattern pd_standard_load_pattern(const PdStandardSpecimen& s, const StandardParameters& p,
                                           const StandardLoad& load);

}  // namespace toughness::specimens
