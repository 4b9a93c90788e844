#pragma once
// Time integration and quasi-static relaxation of a peridynamic model, with boundary conditions and the
// observables recorded while it runs:
//   velocity Verlet (explicit dynamics) at a step below the stable one, and
//   adaptive dynamic relaxation (Kilic & Madenci 2010) for displacement-controlled load ramps.
// Both call the same ForceModel, so the same kernels serve dynamics and statics.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "peridynamics/forces.hpp"

namespace toughness::peridynamics {

/// Prescribed motion of a set of points. Components with active[c] false stay free.
struct PrescribedMotion {
  enum class Kind { displacement, velocity };
  std::string name;
  std::vector<std::int32_t> points;
  Kind kind = Kind::displacement;
  std::array<bool, 3> active{false, false, false};
  std::array<double, 3> value{};  ///< displacement [m] or velocity [m/s]
  /// Optional: one value per point (same order as `points`), replacing `value` (e.g. a K field).
  std::vector<std::array<double, 3>> point_values;
  double ramp_time = 0.0;  ///< dynamics: linear ramp of the displacement / velocity over this time

  /// Dynamics: displacement and velocity at time t are value * u_factor(t) and value * v_factor(t).
  double u_factor(double t) const;
  double v_factor(double t) const;
  const std::array<double, 3>& value_of(std::size_t k) const { return point_values.empty() ? value : point_values[k]; }
};

/// Body force density b [N/m^3] on a set of points (all when `points` is empty).
struct BodyForce {
  std::vector<std::int32_t> points;
  std::array<double, 3> value{};
};

/// A named set of points whose reaction force and mean displacement are recorded.
struct ObservedRegion {
  std::string name;
  std::vector<std::int32_t> points;
};

struct Observers {
  std::vector<ObservedRegion> regions;
  std::array<double, 3> crack_direction{1.0, 0.0, 0.0};  ///< crack tip = max of direction . x over damaged points
  double crack_damage_threshold = 0.35;                  ///< a point counts as cracked from this damage
};

/// Columns recorded during a run, in insertion order.
class History {
 public:
  void add(const std::string& name, double value);
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<double>& column(const std::string& name) const { return columns_.at(name); }
  bool has(const std::string& name) const { return columns_.count(name) > 0; }
  std::size_t rows() const { return names_.empty() ? 0 : columns_.at(names_.front()).size(); }
  std::string unit(const std::string& name) const;

 private:
  std::vector<std::string> names_;
  std::map<std::string, std::vector<double>> columns_;
};

struct VerletOptions {
  double dt = 0.0;  ///< time step [s]
  std::size_t steps = 0;
  std::size_t output_every = 100;  ///< record observables every this many steps (and at the last)
  bool fracture = true;
};

struct AdrOptions {
  std::size_t load_steps = 10;         ///< the prescribed displacements reach their values at the last step
  std::size_t max_iterations = 20000;  ///< per load step
  double tolerance = 1e-6;  ///< |residual| <= tolerance * the largest |internal forces incl. reactions| so far
  std::size_t settle_iterations = 20;  ///< and no bond broke in this many iterations
  double density_scale = 0.35;         ///< fictitious density Lambda_i = density_scale * stiffness bound_i
  bool fracture = true;
};

/// Progress callback: (done, total, message).
using Progress = std::function<void(std::size_t, std::size_t, const std::string&)>;

class Simulation {
 public:
  Simulation(PointForces& model, double density, std::vector<PrescribedMotion> prescribed,
             std::vector<BodyForce> body_forces, Observers observers);

  /// Explicit dynamics from the current u, v. Records at step 0, every output_every steps and at the end.
  History run_verlet(const core::Exec& exec, const VerletOptions& opt, const Progress& progress = {});
  /// Quasi-static displacement-controlled ramp: prescribed displacements (and body forces) scale with
  /// the load factor n / load_steps; each step is relaxed by ADR. Records every load step.
  History run_adr(const core::Exec& exec, const AdrOptions& opt, const Progress& progress = {});

  Field3 u, v, f;  ///< displacement [m], velocity [m/s], internal force density [N/m^3]
  double time = 0.0;

  double kinetic_energy(const core::Exec& exec) const;

  // What a device-resident loop (solvers/cuda) shares with the host's: the same motions, body forces,
  // constraints, force model and records.
  const std::vector<PrescribedMotion>& prescribed() const { return prescribed_; }
  const std::vector<std::uint8_t>& constrained() const { return constrained_; }  ///< 3 per point
  double density() const { return rho_; }
  PointForces& forces() { return model_; }
  /// The peridynamic force model (the device loops); throws std::logic_error for another method.
  ForceModel& force_model();
  /// b per point, assembled from the body forces [N/m^3].
  Field3 body_force_density() const;
  /// Appends one row of observables of the current u, v, f and bonds to h.
  void record(const core::Exec& exec, History& h, double t, double load_factor);
  /// The prescribed displacements at load factor lf, their velocities 0 (an ADR load step).
  void apply_prescribed_static(double load_factor);
  /// F += factor b over the body forces.
  void add_body_force(Field3& F, double factor) const;

 private:
  void apply_prescribed_dynamic(double t);

  PointForces& model_;
  double rho_;
  std::vector<PrescribedMotion> prescribed_;
  std::vector<BodyForce> body_;
  Observers obs_;
  std::vector<std::uint8_t> constrained_;  // 3 per point: 1 where a component is prescribed
};

}  // namespace toughness::peridynamics
