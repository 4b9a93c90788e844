#pragma once
// `toughness pd` input: a JSON description of one peridynamic simulation (grid, law, regions, pre-cracks,
// boundary conditions, initial velocities, integrator, observables), read and checked in full before any
// work, each problem reported with its JSON path. docs/pd-input.md documents every key.
#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "peridynamics/model.hpp"
#include "peridynamics/simulation.hpp"
#include "specimens/sph_grid.hpp"

namespace toughness::studies {

using json = nlohmann::json;

struct PdRegion {
  std::string name;
  peridynamics::Box box;
  bool outside = false;  ///< the points outside the box instead (an outer ring, a boundary layer)
  bool contains(double x, double y, double z) const { return box.contains(x, y, z) != outside; }
};

struct PdPrecrack {
  bool plane = false;                   ///< 3D parallelogram; else a 2D segment
  std::array<double, 3> a{}, b{}, c{};  ///< segment: a -> b; plane: origin a, edges b and c
};

struct PdCondition {
  std::string region;  ///< "" = all points
  peridynamics::PrescribedMotion::Kind kind = peridynamics::PrescribedMotion::Kind::displacement;
  std::array<bool, 3> active{};
  std::array<double, 3> value{};
  double ramp_time = 0.0;
  // "k_field": the isotropic crack-tip (Williams) field of the grid's material, K_I and K_II [Pa sqrt(m)],
  // tip position and the direction of the crack's prolongation (the crack lies behind the tip).
  bool k_field = false;
  double KI = 0.0, KII = 0.0, crack_angle = 0.0;
  std::array<double, 3> tip{};
};

struct PdInitialVelocity {
  std::string region;   ///< "" = all points
  bool linear = false;  ///< v = value + gradient (x - origin); uniform: v = value
  std::array<double, 3> value{};
  std::array<std::array<double, 3>, 3> gradient{};
  std::array<double, 3> origin{};
};

struct PdInput {
  std::string file;
  std::vector<std::string> warnings;  ///< "POINTER: why" for accepted but suspicious values
  std::string name;
  json resolved;  ///< the input with every default filled in, written next to the results

  peridynamics::GridSpec grid;
  bool surface_correction = false;
  std::vector<std::string> remove;  ///< regions whose points are removed (notches, holes)

  std::string model;  ///< "pmb" | "lps" | "sph"
  double youngs_modulus = 0.0, poisson_ratio = 0.25, density = 0.0;
  double fracture_energy = 0.0;            ///< G0; 0 = no failure
  std::optional<double> critical_stretch;  ///< overrides the one from G0
  peridynamics::Influence influence = peridynamics::Influence::constant;
  /// "sph": the SPH solid's smoothing factor, hourglass control and law (specimens/sph_grid.hpp); its
  /// Poisson's ratio is poisson_ratio above (sph.poisson_ratio is unused here)
  specimens::SphOptions sph;

  std::vector<PdRegion> regions;
  std::vector<std::string> no_fail;
  std::vector<PdPrecrack> precracks;
  /// SPH: 2D segments (x0, y0, x1, y1) along x or y held by cohesive pairs of strength cohesive_strength
  /// and work of separation fracture_energy (docs/physics.md section 6.3)
  std::vector<std::array<double, 4>> cohesive_lines;
  double cohesive_strength = 0.0;
  std::vector<PdCondition> conditions;
  std::vector<PdCondition> body_forces;  ///< value = force density [N/m^3]; kind unused
  std::vector<PdInitialVelocity> initial_velocities;

  std::string integrator = "verlet";  ///< "verlet" | "adr"
  peridynamics::VerletOptions verlet;
  std::string device = "cpu";  ///< Verlet: "cpu" or "cuda" (the device-resident loop, solvers/cuda)
  std::optional<double> time_step;
  double safety_factor = 0.8;
  bool allow_unstable_time_step = false;
  peridynamics::AdrOptions adr;

  std::vector<std::string> observe;  ///< regions whose reaction and displacement are recorded
  std::array<double, 3> crack_direction{1.0, 0.0, 0.0};
  double crack_damage_threshold = 0.35;
  bool write_fields = true;
  std::size_t snapshots_every = 0;  ///< fields every this many steps (Verlet) or load steps (ADR); 0: none

  const PdRegion* region(const std::string& name) const;
};

/// Reads and checks a PD input file; throws InputError with every problem found.
PdInput load_pd_input(const std::string& path);
PdInput parse_pd_input(const json& doc, const std::string& file);

}  // namespace toughness::studies
