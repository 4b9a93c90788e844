#pragma once
// The stiffness of the linear-elastic SPH solid (solid.hpp) with its hourglass control (hourglass.hpp):
// both energies are quadratic in the displacement for the linear law, so internal_forces(u) = -K u
// exactly and the stored energy is u^T K u / 2. Per particle i, with a_j = V_j L_i grad W_ij,
//   H_i = F_i - I = sum_j (u_j - u_i) a_j^T,   V_i psi(sym H_i) = V_i eps_i^T D eps_i / 2,
//   e_ij = (u_j - u_i) - H_i X_ij = sum_l (u_l - u_i) (delta_lj - a_l . X_ij),   Pi_s = 1/2 sum_j c_ij |e_ij|^2,
// so each particle adds a dense block over itself and its family. Quasi-static problems (the energy
// release rate routes of a specimen, docs/physics.md section 4) are then one sparse Cholesky solve.
#include <Eigen/SparseCore>

#include "sph/body.hpp"
#include "sph/solid.hpp"

namespace toughness::sph {

/// Sparse symmetric stiffness, DOFs particle-major with b.dim components per particle (2D: x, y).
/// Throws std::invalid_argument for a law other than the linear one.
Eigen::SparseMatrix<double> solid_stiffness(const Body& b, const SolidLaw& law);

}  // namespace toughness::sph
