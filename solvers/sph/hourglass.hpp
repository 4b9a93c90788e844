#pragma once
// Zero-energy (hourglass) mode control for the nodally integrated total-Lagrangian solid. A particle's
// deformation gradient averages its family, so a displacement alternating from particle to particle can
// leave every F_i near I and cost almost no energy. The stabilisation energy
//   Pi_s = 1/2 sum_i sum_j c_ij |e_ij|^2,   e_ij = (u_j - u_i) - (F_i - I)(X_j - X_i),
//   c_ij = gamma mu V_i V_j W_ij / (n_i |X_j - X_i|^2),   n_i = sum_j V_j W_ij,
// penalises each pair's departure from the motion its F_i predicts. It vanishes for every affine motion
// (e_ij = 0), so the patch test and linear completeness are untouched, and its forces are its exact
// negative gradient (F_i is linear in u), so the scheme stays conservative: an energy-consistent form of
// Ganzenmueller's (2015) pairwise correction. gamma is dimensionless (default 0.1).
#include <vector>

#include "core/exec.hpp"
#include "sph/body.hpp"

namespace toughness::sph {

using Tensor = std::array<double, 9>;

/// Adds the stabilisation forces at displacement u (F: the deformation gradients at u) to (fx, fy, fz)
/// and returns Pi_s [J]; stiffness = gamma mu [Pa].
double add_hourglass_forces(const core::Exec& exec, const Body& b, double stiffness, const std::vector<Tensor>& F,
                            const std::vector<double>& ux, const std::vector<double>& uy, const std::vector<double>& uz,
                            std::vector<double>& fx, std::vector<double>& fy, std::vector<double>& fz);

}  // namespace toughness::sph
