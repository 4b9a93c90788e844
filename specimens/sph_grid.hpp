#pragma once
// The SPH solid on a peridynamic grid: the grid's points are the particles (volume dx^d, times the
// thickness in 2D), its bonds that no pre-crack or removed region cut are the fixed families, and its
// horizon is the kernel's support 2h. Used by the campaign cases (studies/analysis/pd_case.hpp) and by
// `toughness sph` (studies/pd/sph_point_forces.hpp).
#include <array>
#include <vector>

#include "core/cohesive_pairs.hpp"
#include "peridynamics/model.hpp"
#include "specimens/pd_standard.hpp"
#include "sph/body.hpp"
#include "sph/solid.hpp"

namespace toughness::specimens {

/// The SPH body on the grid's points, the intact bonds as its families, smoothing length h.
sph::Body sph_body_on_grid(const peridynamics::PdModel& m, double h);

/// The SPH solid's options with their admissible ranges, the one home of both input formats' defaults.
struct SphOptions {
  static constexpr double kMinSmoothing = 0.75;  ///< h / dx: below, a 2D particle has 8 neighbours or fewer
  static constexpr double kMaxSmoothing = 5.0;
  static constexpr double kMaxHourglass = 10.0;
  double poisson_ratio = 0.25;
  double smoothing_factor = sph::kSmoothingFactor;
  double hourglass = sph::SolidLaw{}.hourglass;
  sph::SolidLaw::Kind kind = sph::SolidLaw::Kind::linear;
  /// The law of Young's modulus E on a grid of dimension dim (plane stress reduces lambda).
  sph::SolidLaw law(double E, peridynamics::Dimension dim) const;
};

/// The SPH specimen with a cohesive ligament (docs/physics.md section 6.3): the grid with every bond
/// across the crack line cut, so that the body is two halves, joined by the cohesive pairs, one per
/// column whose bond straight across the line the pre-crack left intact: the points at crack_y -+ dx/2,
/// normal +y, each standing for a tributary area dx B.
struct CohesiveLigament {
  peridynamics::PdModel model;
  std::vector<core::CohesivePair> pairs;
  std::vector<double> pair_x, pair_y;  ///< each pair's first particle
};
CohesiveLigament cohesive_ligament(const PdStandardSpecimen& s);

/// The same for any 2D segments (x0, y0, x1, y1) along x or y: every bond the segments cross is cut
/// (cut_segment's rule), and each intact bond among them between nearest neighbours (length dx) becomes
/// a pair, its normal +x or +y. Throws std::invalid_argument for a 3D grid or a segment along neither
/// axis.
CohesiveLigament cohesive_lines(const peridynamics::PdModel& grid, const std::vector<std::array<double, 4>>& segments);

/// The pairs' law for strength sigma_c and work of separation G0: the springs of the layer of one cell
/// between the paired points, k_n = M dx B / dx (M = lambda + 2 mu, the constrained modulus in the plane)
/// and k_t = mu B, so that the undamaged ligament is as stiff as the solid it replaces.
core::CohesiveLaw cohesive_pair_law(const sph::SolidLaw& law, double dx, double thickness, double sigma_c, double G0);

}  // namespace toughness::specimens
