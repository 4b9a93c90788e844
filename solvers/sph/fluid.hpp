#pragma once
// The lecture's weakly compressible SPH fluid (3D): density by summation with the poly6 kernel,
// rho_i = sum_j m_j W(r_ij); the equation of state p = kappa (rho - rho_0), held at p >= 0; the symmetric
// pressure force f_i = -rho_i sum_j (p_i/rho_i^2 + p_j/rho_j^2) m_j grad W(r_ij) (spiky gradient); the
// viscous force mu sum_j (m_j/rho_j) (v_j - v_i) lap W_mu(r_ij); gravity. Neighbours are searched again
// every step (cells of size h). Walls are fixed particles that take part in the density summation and so
// push back through their own pressure (dynamic boundary particles).
// The lecture's equation of state gives the particles of a free surface, short of neighbours, a negative
// pressure that pulls them together and keeps a column from coming to rest (the tensile instability);
// the pressure is therefore held at zero from below. Masses are set so that a particle with a full
// family sums to rho_0 on the starting lattice (fluid_block), else the lattice itself would be under
// pressure.
#include <array>
#include <cstdint>
#include <vector>

#include "core/exec.hpp"

namespace toughness::sph {

struct FluidParameters {
  double h = 0.0;      ///< support of the kernels [m]
  double rho0 = 1000;  ///< rest density [kg/m^3]
  double kappa = 0.0;  ///< p = kappa (rho - rho0): the sound speed is sqrt(kappa) [m/s]
  double mu = 0.0;     ///< dynamic viscosity [Pa s]
  std::array<double, 3> gravity{0.0, 0.0, -9.81};
  /// Per axis: the length L of a periodic domain [0, L) (positions wrap, distances take the nearest
  /// image), or 0 for none. L must hold at least three supports.
  std::array<double, 3> period{0.0, 0.0, 0.0};
};

struct Fluid {
  std::vector<double> x, y, z, vx, vy, vz, mass, density, pressure;
  std::vector<std::uint8_t> wall;  ///< 1: a fixed wall particle
  std::size_t size() const { return mass.size(); }
};

/// Particles at the centres of cells of spacing dx: fluid in the box [lo, hi], walls in [wall_lo,
/// wall_hi] outside it (open above the fluid unless `lid`), each mass such that a full family sums to
/// rho0 under p.h.
Fluid fluid_block(double dx, const FluidParameters& p, std::array<double, 3> lo, std::array<double, 3> hi,
                  std::array<double, 3> wall_lo, std::array<double, 3> wall_hi, bool lid = false);

/// Density by summation and the pressure of every particle.
void update_density(const core::Exec& exec, Fluid& f, const FluidParameters& p);

/// Accelerations of the fluid particles (zero on walls) after update_density.
void accelerations(const core::Exec& exec, const Fluid& f, const FluidParameters& p, std::vector<double>& ax,
                   std::vector<double>& ay, std::vector<double>& az);

/// Symplectic Euler steps (velocity first) of size dt.
void run(const core::Exec& exec, Fluid& f, const FluidParameters& p, double dt, std::size_t steps);

}  // namespace toughness::sph
