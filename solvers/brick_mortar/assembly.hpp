#pragma once
// Loops over the interfaces of a brick lattice: total energy, gradient (gathered per particle, so the
// result does not depend on thread timing), the sparse Hessian on a pattern fixed at construction, and
// the history of every Gauss point. The per-interface physics is in interface_kernel.hpp; the mortar law
// is a template parameter chosen once per case. Links between the segments of elastic bricks use the
// brick's own linear-elastic section law.
#include <Eigen/SparseCore>
#include <array>
#include <cstddef>
#include <vector>

#include "brick_mortar/brick_view.hpp"
#include "brick_mortar/interface_kernel.hpp"
#include "brick_mortar/lattice.hpp"
#include "brick_mortar/laws/law_state.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"
#include "core/exec.hpp"
#include "core/gauss.hpp"

namespace toughness::brick_mortar {

/// Elastic section of a brick for links between its segments (docs/physics.md section 1, elastic bricks):
/// axial modulus E' (E for plane stress, E / (1 - nu^2) for plane strain) and the shear modulus times the
/// Timoshenko shear factor, kappa G = (5/6) E / (2 (1 + nu)). A link of span l (the brick length it stands
/// for, lattice.hpp link_span) is a zero-thickness section with k_n = E' / l, k_t = kappa G / l over the brick
/// thickness t, so its axial, bending and shear stiffnesses are E' t / l, E' t^3 / (12 l), kappa G t / l: a
/// rigid-body-spring discretisation of a Timoshenko beam.
struct BrickElasticity {
  double axial_modulus = 0.0;
  double shear_modulus = 0.0;
  static BrickElasticity from_moduli(double E, double nu, bool plane_strain) {
    return {plane_strain ? E / (1.0 - nu * nu) : E, (5.0 / 6.0) * E / (2.0 * (1.0 + nu))};
  }
};

/// Energy split of the current state: stored elastic energy and energy dissipated so far.
struct EnergySplit {
  double stored = 0.0;
  double dissipated = 0.0;
};

template <class Law>
class BrickSystem {
 public:
  /// Only intact interfaces of `lattice` take part. `thickness` is the out-of-plane thickness B. A
  /// lattice with links (n_s > 1) needs `brick` (else std::invalid_argument).
  BrickSystem(const BrickLattice& lattice, MortarLaws<Law> laws, int gauss_points, double thickness,
              core::Exec exec = {}, BrickElasticity brick = {});

  std::size_t num_bricks() const { return num_bricks_; }
  std::size_t num_dofs() const { return 3 * num_bricks_; }
  std::size_t size() const { return num_dofs(); }  ///< the minimisers' Problem interface (core/minimize.hpp)
  std::size_t num_interfaces() const { return a_.size(); }
  int gauss_points() const { return rule_.n; }
  /// Index in the lattice's interface arrays of active interface k.
  int lattice_interface(std::size_t k) const { return lattice_index_[k]; }
  JointKind kind(std::size_t k) const { return kind_[k]; }
  int brick_a(std::size_t k) const { return a_[k]; }
  int brick_b(std::size_t k) const { return b_[k]; }
  const core::Exec& exec() const { return exec_; }
  const MortarLaws<Law>& laws() const { return laws_; }
  /// The arrays as kernels see them (brick_view.hpp), over this system's own storage.
  BrickView<Law> view() const {
    return view_with([](const auto& v) { return v.data(); });
  }
  /// The same view with every array replaced by where(array): a device copy, for instance. where is
  /// called once per array, in a fixed order, and returns a pointer to the array's elements.
  template <class Where>
  BrickView<Law> view_with(Where&& where) const {
    BrickView<Law> v;
    v.num_bricks = static_cast<int>(num_bricks_);
    v.num_interfaces = static_cast<int>(a_.size());
    v.a = where(a_);
    v.b = where(b_);
    v.kind = where(kind_);
    v.law = where(law_);
    v.geometry = where(geometry_);
    v.state = where(state_);
    v.incident_offset = where(incident_offset_);
    v.incident_interface = where(incident_interface_);
    v.incident_side = where(incident_side_);
    v.laws = laws_;
    v.link_law = link_law_;
    v.rule = rule_;
    v.link_rule = link_rule_;
    return v;
  }

  const InterfaceGeometry& geometry(std::size_t k) const { return geometry_[k]; }

  /// Energy of the interfaces incident to particle i, with particle i's DOFs replaced by qi[3]: the local
  /// energy a Monte Carlo move changes.
  double local_energy(std::size_t i, const double* q, const double* qi) const;

  double energy(const double* q) const;
  /// Writes dE/dq into grad (size num_dofs()) and returns E.
  double gradient(const double* q, double* grad) const;
  /// Sparse Hessian d^2E/dq^2 (full symmetric storage, same pattern on every call).
  Eigen::SparseMatrix<double> hessian(const double* q) const;
  /// Fills the values of K (which must come from hessian()) in place: no allocation, no sorting. With
  /// `secant`, softening Gauss points contribute their secant stiffness instead of the tangent.
  void hessian_values(const double* q, Eigen::SparseMatrix<double>& K, bool secant = false) const;
  // ---- elements (one per active interface or link), for tangents that work element by element ----
  static constexpr int element_size = 6;       ///< DOFs per element: (u, v, theta) of brick a, then of brick b
  static constexpr int dofs_per_particle = 3;  ///< DOFs 3 i .. 3 i + 2 belong to brick i
  std::size_t num_elements() const { return a_.size(); }
  void element_dofs(std::size_t k, int* dofs) const {
    for (int i = 0; i < 3; ++i) {
      dofs[i] = 3 * a_[k] + i;
      dofs[3 + i] = 3 * b_[k] + i;
    }
  }
  /// The 6 x 6 Hessian of every element at q, row-major, 36 values per element, into h.
  void element_hessians(const double* q, double* h, bool secant = false) const;
  /// Energy of element k at q, its gradient (6 values, the DOFs of element_dofs) into g.
  double element_gradient(std::size_t k, const double* q, double* g) const;
  /// Tangent Hessian of element k at q (36 values, row-major) into h.
  void element_hessian(std::size_t k, const double* q, double* h) const;
  /// The pattern of hessian() (zero values).
  const Eigen::SparseMatrix<double>& hessian_pattern() const { return pattern_; }
  /// The stiffness of the undamaged structure at rest (q = 0, every Gauss point with a fresh history):
  /// a reference that stays positive definite whatever has failed since. K must come from hessian().
  void initial_hessian_values(Eigen::SparseMatrix<double>& K) const;
  /// Element k's block of initial_hessian_values (36 values, row-major) into h.
  void initial_element_hessian(std::size_t k, double* h) const;
  /// Per element: the largest change of its law's tangent (c_nn, c_nt, c_tt) at q from the undamaged
  /// tangent at rest, over its Gauss points, relative to that tangent's normal and shear stiffness
  /// (0 for links and for a linear law): how far the element has left its linear elastic behaviour.
  std::vector<double> element_softening(const double* q) const;
  /// Per element: the smallest failure progress over its Gauss points (1 when it fails; 0 for links and
  /// for elements failed already).
  std::vector<double> element_failure_progress(const double* q) const;
  /// The same for element k alone.
  double element_progress(std::size_t k, const double* q) const;
  /// Energy of each active interface.
  std::vector<double> interface_energies(const double* q) const;
  /// Energy of each active interface in the linearised problem, q_e^T H_e(0) q_e / 2: the split of a
  /// linear solve's energy q^T K q / 2 over the interfaces.
  std::vector<double> linearized_interface_energies(const double* q) const;

  // ---- history ----
  const std::vector<LawState>& state() const { return state_; }
  void set_state(const std::vector<LawState>& s) { state_ = s; }  // (copy-assigned: no new memory)
  void set_state(std::vector<LawState>&& s) { state_ = std::move(s); }
  /// Advances every Gauss point's history to the converged configuration q. Returns the active
  /// interfaces that failed completely (every Gauss point damage 1) in this update and not before.
  std::vector<int> commit(const double* q);
  /// Mean damage over the Gauss points of each active interface (0 for links).
  std::vector<double> damage() const;
  /// Largest failure_progress over the interfaces not failed yet, each taken as the smallest over its
  /// Gauss points (an interface fails when all of them have): reaches 1 when the next interface fails.
  double max_failure_progress(const double* q) const;
  /// The smallest onset_progress of the mortar laws in use: below it no mortar softens.
  double onset_progress() const;
  /// 1 where every Gauss point of the interface has failed.
  bool failed(std::size_t k) const;
  /// Energy dissipated per active interface so far.
  std::vector<double> interface_dissipation() const;
  EnergySplit energy_split(const double* q) const;

 private:
  bool is_link(std::size_t k) const { return kind_[k] == JointKind::link; }
  /// Calls f(law, rule, history) with interface k's law (brick_view.hpp: with_joint_law).
  template <class F>
  decltype(auto) with_law(std::size_t k, F&& f) const {
    return with_joint_law(is_link(k), laws_.of(law_[k]), rule_, state_of(k), link_law_, link_rule_, f);
  }
  const LawState* state_of(std::size_t k) const { return state_.data() + static_cast<std::size_t>(rule_.n) * k; }
  /// Normal and tangential gaps of mortar interface k at its Gauss points, at q.
  void gaps_of(std::size_t k, const double* q, double* dn, double* dt) const {
    interface_gaps(geometry(k), rule_, q + 3 * a_[k], q + 3 * b_[k], dn, dt);
  }
  /// f(k, law, dn, dt) for every mortar interface k (links skipped), in parallel, with its gaps at q.
  template <class F>
  void for_each_mortar_gaps(const double* q, F&& f) const {
    core::forall(exec_, a_.size(), [&](std::size_t k) {
      if (is_link(k)) return;
      double dn[core::kMaxGaussPoints], dt[core::kMaxGaussPoints];
      gaps_of(k, q, dn, dt);
      f(k, laws_.of(law_[k]), dn, dt);
    });
  }
  void build_pattern();
  /// Adds the element blocks ph (36 per element) into the values of K (pattern of hessian()).
  void scatter_hessian(const double* ph, Eigen::SparseMatrix<double>& K) const;
  /// f(k, law, history) for every mortar interface (0 for links).
  template <class F>
  std::vector<double> per_mortar_interface(F&& f) const;

  std::size_t num_bricks_ = 0;
  MortarLaws<Law> laws_;
  LinearElasticMortar link_law_{};
  core::GaussRule rule_, link_rule_;
  core::Exec exec_;
  std::vector<int> a_, b_, lattice_index_;
  std::vector<JointKind> kind_;
  std::vector<std::uint8_t> law_;
  std::vector<InterfaceGeometry> geometry_;
  std::vector<LawState> state_;
  // particle -> incident interfaces (CSR); side 0: the particle is `a`, side 1: it is `b`
  std::vector<int> incident_offset_, incident_interface_;
  std::vector<std::uint8_t> incident_side_;
  // Hessian pattern: CSR of the particle adjacency (3x3 blocks); for each interface the position of its
  // four blocks (aa, ab, ba, bb) within the block rows of a and b.
  Eigen::SparseMatrix<double> pattern_;
  std::vector<int> block_pos_;         // 4 per interface
  std::vector<int> row_block_offset_;  // per particle: offset of its block row within each of its 3 rows
};

}  // namespace toughness::brick_mortar
