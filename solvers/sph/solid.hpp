#pragma once
// Total-Lagrangian SPH elastodynamics on a Body (body.hpp). The deformation gradient of particle i is
// F_i = I + sum_j V_j (u_j - u_i) (L_i w_ij)^T, exact for affine motions. The internal forces are the exact
// gradient of the discrete strain energy sum_i V_i psi(F_i):
//   f_i = sum_j V_i V_j (P_i L_i + P_j L_j) w_ij,   P = d psi / dF,
// pairwise antisymmetric (momentum is conserved) and conservative (velocity Verlet conserves the energy
// to O(dt^2)). Laws: linear elastic (psi of the small strain; in plane stress with the reduced
// lambda* = 2 lambda mu / (lambda + 2 mu)) and Saint Venant-Kirchhoff (psi of the Green strain).
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/exec.hpp"
#include "sph/body.hpp"

namespace toughness::sph {

enum class Plane { strain, stress };  ///< 2D only

struct SolidLaw {
  enum class Kind { linear, saint_venant_kirchhoff };
  Kind kind = Kind::linear;
  double lambda = 0.0, mu = 0.0;  ///< Lame moduli [Pa]
  double hourglass = 0.1;         ///< gamma of the zero-energy mode control (hourglass.hpp); 0: none
  static SolidLaw from_moduli(double E, double nu, Kind kind = Kind::linear, int dim = 3, Plane plane = Plane::strain);
};

using Tensor = std::array<double, 9>;  ///< row-major 3 x 3

/// F_i of every particle at displacement (ux, uy, uz).
std::vector<Tensor> deformation_gradients(const core::Exec& exec, const Body& b, const std::vector<double>& ux,
                                          const std::vector<double>& uy, const std::vector<double>& uz);

/// psi(F) [J/m^3] and P = d psi / dF [Pa].
double energy_density(const SolidLaw& law, const Tensor& F);
Tensor first_piola(const SolidLaw& law, const Tensor& F);

/// Internal forces [N] at displacement u, and the stored energy [J]: the strain energy sum_i V_i psi(F_i)
/// plus the hourglass control's Pi_s (hourglass_energy, reported also on its own).
struct Forces {
  std::vector<double> fx, fy, fz;
  double strain_energy = 0.0;
  double hourglass_energy = 0.0;
};
Forces internal_forces(const core::Exec& exec, const Body& b, const SolidLaw& law, const std::vector<double>& ux,
                       const std::vector<double>& uy, const std::vector<double>& uz);

/// Velocity Verlet of the body from (u, v) at density rho; fixed[3 i + c] holds a component at its
/// value. Returns the kinetic and strain energy every output_every steps (and at step 0 and the last).
struct SolidState {
  std::vector<double> ux, uy, uz, vx, vy, vz;
  explicit SolidState(std::size_t n) : ux(n, 0.0), uy(n, 0.0), uz(n, 0.0), vx(n, 0.0), vy(n, 0.0), vz(n, 0.0) {}
};
struct EnergyHistory {
  std::vector<double> time, kinetic, strain;
};
/// observe, where given, sees the state at each recorded step.
EnergyHistory run_verlet(const core::Exec& exec, const Body& b, const SolidLaw& law, double rho, SolidState& s,
                         double dt, std::size_t steps, std::size_t output_every,
                         const std::vector<std::uint8_t>& fixed = {},
                         const std::function<void(double, const SolidState&)>& observe = {});

/// Static equilibrium under external forces (fext, N per particle) by dynamic relaxation with kinetic
/// damping: velocity Verlet at the stable step, every velocity zeroed whenever the kinetic energy passes a
/// peak (Cundall's scheme: no damping parameter to choose). Converged when the largest free-component
/// residual |f + fext| is within tolerance of the largest |fext|.
struct RelaxResult {
  std::size_t steps = 0;
  double residual = 0.0;  ///< max |f + fext| / max |fext| on free components
  bool converged = false;
};
RelaxResult relax(const core::Exec& exec, const Body& b, const SolidLaw& law, SolidState& s,
                  const std::vector<std::uint8_t>& fixed, const std::vector<double>& fext_x,
                  const std::vector<double>& fext_y, const std::vector<double>& fext_z, double tolerance = 1e-6,
                  std::size_t max_steps = 1000000);

/// A stable time step estimate: CFL factor times h over the P-wave speed sqrt((lambda + 2 mu) / rho).
double stable_time_step(const Body& b, const SolidLaw& law, double rho, double cfl = 0.3);

}  // namespace toughness::sph
