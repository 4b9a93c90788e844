#pragma once
// The SPH solid (solvers/sph) as the force field of a run on a peridynamic grid, its body built by
// specimens/sph_grid.hpp. The same grid builder, regions, pre-crack rule, boundary conditions, integrators
// and records then serve peridynamics and SPH alike (`toughness pd` / `toughness sph` with "model":
// "sph"). Fracture, where asked, is by cohesive pairs along given lines (docs/physics.md section 6.3):
// the lines cut the families, and the nearest neighbours across them are held by the bilinear pair law;
// elsewhere no pair breaks.
#include <array>
#include <optional>
#include <vector>

#include "core/cohesive_pairs.hpp"
#include "peridynamics/forces.hpp"
#include "peridynamics/model.hpp"
#include "sph/body.hpp"
#include "sph/solid.hpp"

namespace toughness::studies {

/// Cohesive lines: 2D segments (x0, y0, x1, y1) along x or y, the pairs' work of separation G0 [J/m^2]
/// and strength sigma_c [Pa].
struct SphCohesive {
  std::vector<std::array<double, 4>> lines;
  double G0 = 0.0, strength = 0.0;
};

class SphPointForces : public peridynamics::PointForces {
 public:
  /// Builds the body (with the cohesive lines cut out of its families) and the Gershgorin bound of its
  /// small-displacement stiffness with the undamaged pairs (the linear law's moduli: Saint
  /// Venant-Kirchhoff's tangent at the reference state is the same). Throws std::invalid_argument for
  /// lines that hold no pair or a pair law that cannot soften.
  SphPointForces(peridynamics::PdModel& grid, const sph::SolidLaw& law, double h,
                 const std::optional<SphCohesive>& cohesive = std::nullopt);

  /// The force density f_i / V_i, the cohesive pairs' included. With `fracture`, each pair's largest
  /// opening is updated first (not for a pair with a particle in a no_fail region), and a pair that
  /// separates fully breaks the grid's bonds across its stretch of the line (so the damage field and the
  /// crack observer see it); returns the pairs that separated in this call.
  std::size_t forces(const core::Exec& exec, const peridynamics::Field3& u, peridynamics::Field3& f,
                     bool fracture) override;
  /// The strain energy plus the hourglass control's and the cohesive pairs' (secant) energy.
  double strain_energy(const core::Exec& exec, const peridynamics::Field3& u) override;
  /// The cohesive pairs' dissipated work (NaN without cohesive lines).
  double dissipated_energy() const override;
  std::size_t cohesive_pairs() const { return pairs_.size(); }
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
  std::vector<core::CohesivePair> pairs_;
  core::CohesiveLaw pair_law_;
  std::vector<double> kappa_;  ///< each pair's largest normal opening
  /// the grid's bond slots across the lines, each with the pair nearest it (CSR by pair): a pair that
  /// separates breaks them, so the grid's damage shows a separated line as a crack
  std::vector<std::size_t> slot_row_;
  std::vector<std::int64_t> slots_;
  double shear_dissipated_ = 0.0;  ///< the shear springs' energy released by damage
  /// Adds the pairs' forces (density) at u to f; updates the damage when `fracture`.
  std::size_t add_pair_forces(const peridynamics::Field3& u, peridynamics::Field3& f, bool fracture);
};

}  // namespace toughness::studies
