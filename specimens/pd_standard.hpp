#pragma once
// The standard specimens of standard.hpp as peridynamic grids: the same outlines, crack line and loads
// (the crack along +x at y = crack_y; SE(B) with its beam along y), a square grid of spacing dx with the
// points at cell centres, the pre-crack as the bonds that cross the crack line behind the tip (cut_segment's
// rule in grid coordinates, peridynamics/model.hpp: the bonds through a tip are cut, and lengths that agree
// to 2^-30 cell cut the same bonds), and boundary sets of points:
//   sent, centre_crack  grips: the points within one horizon of the bottom and top edges, clamped
//                       (u = 0) and pulled apart, v = -+Delta/2;
//   senb                rollers: the row of points through (0, L/2 -+ S/2) reaching one horizon into the
//                       face, u = 0 (and v = 0 at the lower roller's face point); load: the row through
//                       (W, L/2), u = -Delta; each row may turn about its point (a hinge, no moment);
//   sen4pb              the senb rollers and two load rows through (W, L/2 -+ S_i/2), each u = -Delta, all
//                       four rows mirror-symmetric about the crack line;
//   ct                  pins: the column of points within one horizon above and below (W/4, 0.6 W -+
//                       0.275 W), v = -+Delta/2, the middle point also u = 0 (the load line);
//   kfield              ring: the points within one horizon of the outline get the isotropic (or any
//                       anisotropic) crack-tip displacements of K about the requested tip.
// Outline sides are rounded to whole cells; the crack line is put on the nearest cell boundary so that no
// point sits on it; the centre crack is centred on the rounded outline. The load pattern numbers DOFs 2 i + {0, 1} and
// reads P as the work conjugate of Delta.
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
  double outline_width = 0.0, outline_height = 0.0, crack_y = 0.0;
  double crack_from = 0.0, crack_to = 0.0;  ///< the cut segment's ends in x
  double crack_length = 0.0;                ///< as the parameter measures it
  double span = 0.0, length = 0.0;          ///< bend beams
  double inner_span = 0.0;                  ///< SEN(4PB)
  std::vector<PointSet> sets;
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
