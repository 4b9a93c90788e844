#pragma once
// The standard fracture specimens of geometry.hpp as brick lattices of any orientation: SENT (clamped
// grips), SE(B) three-point bend, SEN(4PB) four-point bend, C(T) and DC(T) compact tension, the
// centre-cracked panel and the K-field boundary layer (docs/physics.md section 3). build_standard
// discretises any geometry: outline -> lattice -> pre-crack -> boundary sets -> load pattern.
//
// The brick rows make the angle `orientation` with the crack plane (0: the crack runs along a bed joint;
// 90 degrees: it crosses the rows), so the lattice is build_oriented_running_bond(..., orientation),
// trimmed to the outline's shape. The pre-crack is cut_line_crack: it follows the mortar around the
// bricks whatever the orientation. Grips are the particles within a band one brick and a mortar layer
// deep (grip_band); contacts are the particles nearest their points, rotations free (point loads).
// The reaction is read as the work conjugate of the load-point displacement, P = sum_i R_i u_i / Delta,
// so that P Delta = 2 U exactly for a linear solve, whatever the loading.
#include <string>
#include <vector>

#include "brick_mortar/lattice.hpp"
#include "core/load_pattern.hpp"
#include "specimens/geometry.hpp"
#include "specimens/geometry_load.hpp"
#include "specimens/kfield.hpp"
#include "specimens/sent.hpp"

namespace toughness::specimens {

struct NamedSet {
  std::string name;
  std::vector<int> particles;
};

struct StandardSpecimen {
  StandardType type = StandardType::sent;
  BrickSpecimen base;          ///< lattice, thickness, crack_length as cut (measured like the parameter)
  Outline outline;             ///< the geometry's outline, which the lattice fills
  double tip_x = 0.0;          ///< the (right) crack tip as cut
  std::vector<NamedSet> sets;  ///< boundary sets by name (grips, rollers, load points, pins, ring)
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

core::LoadPattern standard_load_pattern(const StandardSpecimen& s, const StandardParameters& p,
                                        const StandardLoad& load);

}  // namespace toughness::specimens
