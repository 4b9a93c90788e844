#pragma once
// Host loops over the point kernels: internal force density, strain energy and the stiffness bound of a
// model under one law. The law and the dimension are chosen once per call, outside the loops.
#include <cmath>
#include <cstddef>
#include <variant>
#include <vector>

#include "core/exec.hpp"
#include "peridynamics/kernels.hpp"

namespace toughness::peridynamics {

using PdLaw = std::variant<PmbLaw, LpsLaw>;

/// A vector field in structure-of-arrays form (z stays zero in 2D).
struct Field3 {
  std::vector<double> x, y, z;
  Field3() = default;
  explicit Field3(std::size_t n) : x(n, 0.0), y(n, 0.0), z(n, 0.0) {}
  std::size_t size() const { return x.size(); }
  void fill(double v) {
    std::fill(x.begin(), x.end(), v);
    std::fill(y.begin(), y.end(), v);
    std::fill(z.begin(), z.end(), v);
  }
  std::vector<double>& operator[](int c) { return c == 0 ? x : (c == 1 ? y : z); }
  const std::vector<double>& operator[](int c) const { return c == 0 ? x : (c == 1 ? y : z); }
};

inline DisplacementView view_of(const Field3& u) { return {u.x.data(), u.y.data(), u.z.data()}; }

/// Most points per chunk of work; chunks of regular points take the structured fast path (forces.cpp).
inline constexpr int kPdTile = 32;

/// One slot of a fast-path tile (forces.cpp): stencil entry k at index offset d, in the tile's lanes set
/// in mask.
struct TileSlot {
  std::int64_t d;
  std::uint32_t mask;
  std::uint32_t k;
  bool operator==(const TileSlot& o) const { return d == o.d && mask == o.mask && k == o.k; }
};

/// What the time integrators (simulation.hpp) need of a force field on the points of a grid: the
/// peridynamic ForceModel, or another particle method on the same grid (the SPH solid, studies/pd).
class PointForces {
 public:
  virtual ~PointForces() = default;
  /// f = internal force density at displacement u [N/m^3]; breaks over-stretched bonds when `fracture`
  /// (where the method has a failure model). Returns the number of bonds broken by this call.
  virtual std::size_t forces(const core::Exec& exec, const Field3& u, Field3& f, bool fracture) = 0;
  /// Total stored energy [J] (breaks nothing).
  virtual double strain_energy(const core::Exec& exec, const Field3& u) = 0;
  /// Energy density per point [J/m^3].
  virtual std::vector<double> energy_density(const core::Exec& exec, const Field3& u) = 0;
  /// Per-point Gershgorin bound of the stiffness per unit volume (reference state) [N/m^5].
  virtual const std::vector<double>& stiffness_bound() const = 0;
  /// Energy the failure model has dissipated so far [J]; NaN where the method does not track it.
  virtual double dissipated_energy() const { return std::nan(""); }
  /// Largest stable velocity-Verlet step for density rho: min_i 2 / sqrt(bound_i / rho).
  double stable_time_step(double rho) const;
  /// The grid: points, volumes and bonds (for SPH, its pairs).
  virtual PdModel& model() = 0;
  virtual const PdModel& model() const = 0;
};

class ForceModel : public PointForces {
 public:
  /// Precomputes per-point data from the model's current bonds; call refresh() after changing them
  /// (pre-cracks, no-fail zones) from outside.
  ForceModel(PdModel& model, PdLaw law);
  void refresh();

  /// f = internal force density at displacement u [N/m^3]; breaks over-stretched bonds when `fracture`.
  /// Returns the number of bonds broken by this call.
  std::size_t forces(const core::Exec& exec, const Field3& u, Field3& f, bool fracture) override;
  /// Total strain energy sum_i W_i V_i [J] (does not break bonds).
  double strain_energy(const core::Exec& exec, const Field3& u) override;
  /// Energy density W_i per point [J/m^3].
  std::vector<double> energy_density(const core::Exec& exec, const Field3& u) override;
  /// Per-point Gershgorin bound of the stiffness per unit volume (intact reference state) [N/m^5].
  const std::vector<double>& stiffness_bound() const override { return bound_; }

  const PdLaw& law() const { return law_; }
  PdModel& model() override { return model_; }
  const PdModel& model() const override { return model_; }
  const std::vector<double>& dilatation() const { return theta_; }  ///< LPS only; after forces()
  /// What a device copy of this model needs (solvers/cuda): ((1 + s0) L)^2 per stencil entry, and for LPS
  /// the weighted volume m_i and B / m_i of the reference bonds.
  const std::vector<double>& break_limits() const { return lim2_; }
  const std::vector<double>& weighted_volumes() const { return m_; }
  const std::vector<double>& bulk_factors() const { return bm_; }
  /// Points currently on the structured fast path (a diagnostic; results do not depend on it).
  std::size_t fast_tiles() const;
  /// Bonds of the fast-path points over the lane-slots their tiles evaluate (masked lanes included).
  double tile_fill() const;
  /// Off: every point takes the per-point gather (for tests comparing the two paths).
  void set_fast_path(bool on) { fast_path_ = on; }

 private:
  template <int D>
  std::size_t forces_d(const core::Exec& exec, const Field3& u, Field3& f, bool fracture);
  template <int D>
  void energy_d(const core::Exec& exec, const Field3& u, std::vector<double>& W);

  PdModel& model_;
  PdLaw law_;
  std::vector<double> lim2_;                // ((1 + s0) L)^2 per stencil entry
  std::vector<double> m_, bm_, theta_, a_;  // LPS per-point data (LpsPointView)
  std::vector<double> m_full_;              // LPS: sum of omega L beta V_j L over all bonds, in row order
  std::vector<double> unbreakable_;         // +infinity per stencil entry: the tiles' limits without fracture
  std::vector<double> c_ext_, c_force_;     // LPS per stencil entry (TileLaw)
  std::vector<double> bound_;
  std::vector<int> newly_;  // per-point count of bonds broken in the last call
  // Structured fast path: tiles of up to kPdTile consecutive points with intact families free of no-fail
  // points; a tile's slots are the union of its points' families, each with the mask of its lanes.
  struct Chunk {
    std::uint32_t begin = 0;
    std::uint16_t size = 0;
    std::uint8_t fast = 0;      ///< 1: a run of regular points on the fast path
    std::uint32_t pattern = 0;  ///< their slots: pattern_slots_ [pattern_begin_[p], pattern_begin_[p + 1])
  };
  std::vector<std::uint32_t> pattern_begin_;
  std::vector<TileSlot> pattern_slots_;
  std::vector<Chunk> chunks_;
  bool fast_path_ = true;
};

}  // namespace toughness::peridynamics
