#pragma once
// Loops over the interfaces of a rigid-brick lattice: total energy, gradient (gathered per brick, so the
// result does not depend on thread timing) and the sparse Hessian. The per-interface physics is in
// interface_kernel.hpp; the law is a template parameter chosen once per case.
#include <Eigen/SparseCore>
#include <cstddef>
#include <vector>

#include "brick_mortar/interface_kernel.hpp"
#include "brick_mortar/lattice.hpp"
#include "core/exec.hpp"
#include "core/gauss.hpp"

namespace toughness::brick_mortar {

/// Mortar laws by joint kind (bed joints and head joints generally differ in thickness).
template <class Law>
struct MortarLaws {
  Law bed;
  Law head;
  TOUGH_HD const Law& of(JointKind k) const { return k == JointKind::bed ? bed : head; }
};

template <class Law>
class RigidBrickSystem {
 public:
  /// Only intact interfaces of `lattice` take part. `thickness` is the out-of-plane thickness B.
  RigidBrickSystem(const BrickLattice& lattice, MortarLaws<Law> laws, int gauss_points, double thickness,
                   core::Exec exec = {});

  std::size_t num_bricks() const { return num_bricks_; }
  std::size_t num_dofs() const { return 3 * num_bricks_; }
  std::size_t num_interfaces() const { return a_.size(); }
  /// Index in the lattice's interface arrays of active interface k.
  int lattice_interface(std::size_t k) const { return lattice_index_[k]; }
  const core::Exec& exec() const { return exec_; }

  InterfaceGeometry geometry(std::size_t k) const {
    return {{d0x_[k], d0y_[k]}, {ra0x_[k], ra0y_[k]}, {ra1x_[k], ra1y_[k]}, {rb0x_[k], rb0y_[k]},
            {rb1x_[k], rb1y_[k]}, {nx_[k], ny_[k]}, scale_[k]};
  }

  double energy(const double* q) const;
  /// Writes dE/dq into grad (size num_dofs()) and returns E.
  double gradient(const double* q, double* grad) const;
  /// Sparse Hessian d^2E/dq^2 (full symmetric storage).
  Eigen::SparseMatrix<double> hessian(const double* q) const;
  /// Energy of each active interface.
  std::vector<double> interface_energies(const double* q) const;
  /// Energy of each active interface in the linearised problem, q_e^T H_e(0) q_e / 2: the split of a
  /// linear solve's energy q^T K q / 2 over the interfaces.
  std::vector<double> linearized_interface_energies(const double* q) const;

 private:
  std::size_t num_bricks_ = 0;
  MortarLaws<Law> laws_;
  core::GaussRule rule_;
  core::Exec exec_;
  std::vector<int> a_, b_, lattice_index_;
  std::vector<JointKind> kind_;
  std::vector<double> d0x_, d0y_, ra0x_, ra0y_, ra1x_, ra1y_, rb0x_, rb0y_, rb1x_, rb1y_, nx_, ny_, scale_;
  // brick -> incident interfaces (CSR); side 0: the brick is `a`, side 1: it is `b`
  std::vector<int> incident_offset_, incident_interface_;
  std::vector<std::uint8_t> incident_side_;
};

}  // namespace toughness::brick_mortar
