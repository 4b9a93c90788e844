#pragma once
// The load pattern of a standard specimen's geometry on any discretisation (geometry.hpp): grips clamp
// their points and pull them apart, the K-field ring takes the crack-tip displacements of the applied K,
// contacts prescribe one component and hold the other at their hinge. The reaction is read as the work
// conjugate of the load-point displacement, P = sum_i R_i u_i / Delta, so that P Delta = 2 U exactly for
// a linear solve, whatever the loading.
#include <string>
#include <vector>

#include "core/load_pattern.hpp"
#include "specimens/geometry.hpp"
#include "specimens/kfield.hpp"

namespace toughness::specimens {

/// What loads the specimen: the opening Delta, or for the K-field the stress intensity K and the
/// solid's compliance in the specimen axes (the field's shape).
struct StandardLoad {
  double opening = 0.0;
  double stress_intensity = 0.0;
  PlaneCompliance compliance{};
};

/// A geometry on a discretisation: the points' reference positions, the points of each band and each
/// contact in the geometry's order, each contact's hinge (the point that holds the other component), the
/// crack line as discretised, and the DOFs per point (2: u, v; 3: u, v and a rotation, which grips hold
/// at 0), numbered dofs_per_point i + component.
struct DiscreteBoundary {
  const std::vector<double>* x = nullptr;
  const std::vector<double>* y = nullptr;
  std::vector<const std::vector<int>*> bands, contacts;
  std::vector<int> hinges;
  double crack_y = 0.0;
  int dofs_per_point = 2;
};

/// The prescribed DOFs at opening Delta (the K-field: at K, centred on the requested tip of p, which
/// stays put when the crack is extended for the energy route). Throws std::invalid_argument (prefixed
/// `what`) when the applied K moves no point.
core::LoadPattern geometry_load_pattern(const SpecimenGeometry& g, const StandardParameters& p,
                                        const StandardLoad& load, const DiscreteBoundary& d, const std::string& what);

}  // namespace toughness::specimens
