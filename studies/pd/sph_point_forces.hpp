#pragma once
// The SPH solid (solvers/sph) as the force field of a run on a peridynamic grid, its body built by
// specimens/sph_grid.hpp. The same grid builder, regions, pre-crack rule, boundary conditions, integrators
// and records then serve peridynamics and SPH alike (`toughness pd` / `toughness sph` with "model":
// "sph"). There is no failure model: no pair breaks.
#include <vector>

#include "peridynamics/forces.hpp"
#include "peridynamics/model.hpp"
#include "sph/body.hpp"
#include "sph/solid.hpp"

namespace toughness::studies {

class SphPointForces : public peridynamics::PointForces {
 public:
  /// Builds the body and the Gershgorin bound of its small-displacement stiffness (the linear law's
  /// moduli: Saint Venant-Kirchhoff's tangent at the reference state is the same).
  SphPointForces(peridynamics::PdModel& grid, const sph::SolidLaw& law, double h);

  /// The force density f_i / V_i; `fracture` is ignored (no failure model) and nothing breaks.
  std::size_t forces(const core::Exec& exec, const peridynamics::Field3& u, peridynamics::Field3& f,
                     bool fracture) override;
  /// The strain energy plus the hourglass control's.
  double strain_energy(const core::Exec& exec, const peridynamics::Field3& u) override;
  /// psi(F_i) per particle (the control's energy is not apportioned).
  std::vector<double> energy_density(const core::Exec& exec, const peridynamics::Field3& u) override;
  const std::vector<double>& stiffness_bound() const override { return bound_; }
  peridynamics::PdModel& model() override { return grid_; }
  const peridynamics::PdModel& model() const override { return grid_; }
  const sph::Body& body() const { return body_; }

 private:
  peridynamics::PdModel& grid_;
  sph::SolidLaw law_;
  sph::Body body_;
  std::vector<double> bound_;
};

}  // namespace toughness::studies
