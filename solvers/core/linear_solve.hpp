#pragma once
// Linear elastic solve with prescribed degrees of freedom: K_ff q_f = -K_fc q_c by one sparse Cholesky
// factorisation, reactions r_c = (K q)_c, strain energy U = q^T K q / 2.
#include <Eigen/SparseCore>
#include <vector>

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

/// Throws std::runtime_error when K_ff is not positive definite (a mechanism: part of the lattice is not
/// held by the constraints) or the constraints name a DOF twice or out of range.
LinearSolution solve_linear(const Eigen::SparseMatrix<double>& K, const Constraints& constraints);

}  // namespace toughness::core
