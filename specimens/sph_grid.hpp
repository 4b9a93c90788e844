#pragma once
// The SPH solid on a peridynamic grid: the grid's points are the particles (volume dx^d, times the
// thickness in 2D), its bonds that no pre-crack or removed region cut are the fixed families, and its
// horizon is the kernel's support 2h. Used by the campaign cases (studies/analysis/pd_case.hpp) and by
// `toughness sph` (studies/pd/sph_point_forces.hpp).
#include "peridynamics/model.hpp"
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

}  // namespace toughness::specimens
