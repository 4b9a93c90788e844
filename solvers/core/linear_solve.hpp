#pragma once
// Linear elastic solve with prescribed degrees of freedom: K_ff q_f = f_f - K_fc q_c by one sparse
// Cholesky factorisation, reactions r_c = (K q)_c, strain energy U = q^T K q / 2. A ConstrainedSystem
// keeps the factorisation, so many right-hand sides (prescribed values, or forces on the free DOFs) cost
// one substitution each.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "core/sparse_cholesky.hpp"

namespace toughness::core {

struct Constraints {
  std::vector<int> dofs;       ///< prescribed degrees of freedom (each at most once)
  std::vector<double> values;  ///< their values
};

struct LinearSolution {
  std::vector<double> q;          ///< all degrees of freedom
  std::vector<double> reactions;  ///< generalised reaction at each constrained DOF, in Constraints order
  double energy = 0.0;            ///< q^T K q / 2
  int free_dofs = 0;
};

class ConstrainedSystem {
 public:
  /// Factorises K_ff; K is read, not copied, and must outlive the system. Throws std::runtime_error when K_ff is not
  /// positive definite (a mechanism: part of the body is not held by the constraints) or the constrained DOFs name one
  /// twice or out of range.
  ConstrainedSystem(const Eigen::SparseMatrix<double>& K, std::vector<int> constrained);
  ConstrainedSystem(Eigen::SparseMatrix<double>&& K, std::vector<int> constrained) = delete;  // K must outlive it
  /// The solution with the constrained DOFs at `values` and no force on the free ones.
  LinearSolution solve(const std::vector<double>& values) const;
  /// The displacements (all DOFs, one column per right-hand side) under forces F (all DOFs; the rows of
  /// constrained DOFs are ignored) with the constrained DOFs at zero.
  Eigen::MatrixXd solve_forces(const Eigen::MatrixXd& F) const;
  const Eigen::SparseMatrix<double>& matrix() const { return *K_; }
  const std::vector<int>& constrained() const { return dofs_; }
  int free_dofs() const { return nf_; }

 private:
  const Eigen::SparseMatrix<double>* K_;
  std::vector<int> dofs_;
  std::vector<int> map_;  ///< >= 0: free index; < 0: -(constraint index) - 1
  int nf_ = 0;
  SparseCholesky llt_;
};

/// One solve of a ConstrainedSystem.
LinearSolution solve_linear(const Eigen::SparseMatrix<double>& K, const Constraints& constraints);

}  // namespace toughness::core
