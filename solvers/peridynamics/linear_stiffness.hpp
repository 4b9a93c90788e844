#pragma once
// The small-displacement stiffness of a bond-based PMB model: K u = -f(u) + O(u^2). Each intact bond
// i-j with reference direction e = xi / |xi| stores U_b = (1/2) k (e . (u_j - u_i))^2 with
// k = c beta lambda_ij V_i V_j / |xi| (beta the partial-volume factor, lambda_ij the surface correction),
// which is the PMB micropotential (pmb.hpp) linearised in the displacement. Quasi-static elastic problems
// (the energy release rate routes of a peridynamic specimen, docs/physics.md section 4) are then one sparse
// Cholesky solve instead of a dynamic relaxation.
#include <Eigen/SparseCore>
#include <vector>

#include "peridynamics/laws/pmb.hpp"
#include "peridynamics/model.hpp"

namespace toughness::peridynamics {

/// The stiffness k = c beta lambda_ij V_i V_j / |xi| of the bond in `slot` of point i (file comment).
inline double pmb_bond_stiffness(const PdModel& m, const PmbLaw& law, std::size_t i, std::size_t slot) {
  const auto j = static_cast<std::size_t>(m.neighbor[slot]);
  const StencilBond& sb = m.stencil[m.bond[slot]];
  return law.c * sb.beta * 0.5 * (m.scale[i] + m.scale[j]) * m.volume[i] * m.volume[j] * sb.inv_length;
}

/// Each point's share of the linearised bond energies (1/2) k (s |xi|)^2 for the bond stretches `stretch`
/// (linear_bond_stretch) scaled by `factor`: half of each intact bond's energy to each end.
std::vector<double> pmb_point_energy(const PdModel& m, const PmbLaw& law, const std::vector<double>& stretch,
                                     double factor);

/// Sparse symmetric stiffness in the DOF order point-major, spatial_dim() components per point.
Eigen::SparseMatrix<double> pmb_stiffness(const PdModel& m, const PmbLaw& law);

/// The linearised stretch e . (u_j - u_i) / |xi| of every bond slot (0 for broken bonds); `u` holds
/// spatial_dim() components per point.
std::vector<double> linear_bond_stretch(const PdModel& m, const std::vector<double>& u);

}  // namespace toughness::peridynamics
