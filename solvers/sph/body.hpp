#pragma once
// A Lagrangian SPH body: particles at reference positions X with volumes V, each with a fixed family of
// neighbours within the kernel's support (CSR, built once: the total-Lagrangian form), the kernel
// gradient of each pair in the reference configuration, and the corrected-gradient matrix L_i that makes
// sum_j V_j (phi_j - phi_i) L_i grad W_ij exact for every linear field phi.
#include <array>
#include <cstdint>
#include <vector>

#include "sph/kernel.hpp"

namespace toughness::sph {

/// h / dx of a body on a lattice: the support 2h = 2.6 dx holds 20 neighbours in 2D, 80 in 3D.
inline constexpr double kSmoothingFactor = 1.3;

struct Body {
  int dim = 3;                    ///< 2 or 3; in 2D z stays 0 and V carries the thickness
  double h = 0.0;                 ///< smoothing length; support 2h
  std::vector<double> x, y, z;    ///< reference positions [m]
  std::vector<double> volume;     ///< V_i [m^3]
  std::vector<std::int64_t> row;  ///< CSR offsets, size n + 1
  std::vector<std::int32_t> neighbor;
  std::vector<double> wx, wy, wz;        ///< per pair: grad W at X_j - X_i (the gradient with respect to X_j)
  std::vector<double> w;                 ///< per pair: W(|X_j - X_i|)
  std::vector<std::array<double, 9>> L;  ///< per particle, row-major: the inverse of sum_j V_j w_ij (X_j - X_i)^T
  std::vector<double> kernel_sum;        ///< per particle: n_i = sum_j V_j W_ij
  std::vector<std::array<double, 3>> gradient_sum;  ///< per particle: s_i = sum_j V_j w_ij (0 inside, not at faces)
  std::vector<double> pair_weight;  ///< per pair: V_i V_j W_ij / (n_i |X_j - X_i|^2), the hourglass control's weight

  std::size_t size() const { return volume.size(); }
};

/// The particles at the centres of the cells of a box [lo, hi] of spacing dx (2D: hi[2] ignored), each
/// of volume dx^d (times thickness in 2D), with h = h_factor dx.
Body build_box(int dim, double dx, std::array<double, 3> lo, std::array<double, 3> hi,
               double h_factor = kSmoothingFactor, double thickness = 1.0);

/// The families, pair gradients and correction matrices of particles given at positions with volumes.
Body build_body(int dim, double h, std::vector<double> x, std::vector<double> y, std::vector<double> z,
                std::vector<double> volume);

/// The same with the families given (CSR, each row sorted, symmetric: j in i's family iff i in j's), for
/// bodies whose pairs across a crack are left out; pairs at or beyond the support 2h carry no weight.
/// Throws std::invalid_argument on sizes that differ, an index out of range or an asymmetric family.
Body build_body(int dim, double h, std::vector<double> x, std::vector<double> y, std::vector<double> z,
                std::vector<double> volume, std::vector<std::int64_t> row, std::vector<std::int32_t> neighbor);

}  // namespace toughness::sph
