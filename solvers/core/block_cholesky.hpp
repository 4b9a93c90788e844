#pragma once
// Sparse Cholesky factorisation with a chosen set of unknowns T eliminated last (a "bordered" or
// trailing-block factorisation). With the other unknowns E ordered first (fill-reducing within each
// group), the factor of P K P^T is
//     L = [ L_ee   0   ]      L_tt L_tt^T = K_tt - K_te K_ee^-1 K_et = S,
//         [ L_te  L_tt ]
// so the trailing block of the factor is the Cholesky factor of the Schur complement of E onto T: the
// stiffness of the whole structure condensed onto T, computed inside one factorisation instead of one
// solve per unknown of T. For a set U that was not ordered last, forward_columns() gives the sparse
// columns L^-1 P e_u, from which the Schur complement onto U follows without a new factorisation. A
// solver that changes the matrix only on U x U (a softening region) can then work on the dense |U| x |U|
// system S + dK and reach the rest through one forward and one backward substitution
// (core/condensed_region.hpp).
// Backends: CHOLMOD supernodal with METIS's nested-dissection order of the whole pattern (computed once
// per pattern) with T moved to the end, or Eigen's SimplicialLLT on the matrix permuted by AMD of K_ee
// followed by AMD of K_tt (without CHOLMOD).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <string>
#include <vector>

#include "core/sparse_cholesky.hpp"

namespace toughness::core {

class BlockCholesky {
 public:
  explicit BlockCholesky(CholeskyBackend backend = CholeskyBackend::automatic);
  ~BlockCholesky();
  BlockCholesky(BlockCholesky&&) noexcept;
  BlockCholesky& operator=(BlockCholesky&&) noexcept;

  /// Orders and factorises K (n x n, symmetric, the lower triangle is read) with the unknowns `last`
  /// eliminated after all others. Returns false when K is not positive definite. `block`: K couples its
  /// unknowns in blocks of this many (the DOFs of one particle), so that the ordering works on the
  /// graph of the blocks.
  bool factorize(const Eigen::SparseMatrix<double>& K, const std::vector<int>& last, int block = 1);
  Eigen::Index size() const;
  /// Unknowns of the trailing block in factor order (a permutation of `last`): entry j is the unknown of
  /// row/column j of trailing_factor().
  std::vector<int> trailing() const;
  /// The dense lower-triangular L_tt (|T| x |T|), read from the factor.
  Eigen::MatrixXd trailing_factor() const;
  /// y = L^-1 P b, in factor order: its last |T| entries belong to trailing().
  Eigen::VectorXd forward(const Eigen::VectorXd& b) const;
  /// x = P^T L^-T y (y in factor order).
  Eigen::VectorXd backward(const Eigen::VectorXd& y) const;
  /// K^-1 b.
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const { return backward(forward(b)); }

  /// The columns L^-1 P e_u for the unknowns u of a set U. Each is nonzero only on the factor rows that
  /// u's position reaches in the elimination tree (its ancestors: for a nested-dissection order, the
  /// separators above it), so they are computed on the union of those rows alone, by blocked dense
  /// substitutions with the supernodes on the way: for a compact U, a small fraction of a full solve per
  /// column. With W these columns, W^T W = (K^-1)_UU, whose inverse is the stiffness condensed onto U
  /// for any U, from the one factorisation (core/condensed_region.hpp).
  struct Columns {
    std::vector<int> rows;   ///< factor positions, ascending
    Eigen::MatrixXd values;  ///< |rows| x |U|: column j belongs to U[j]
  };
  Columns forward_columns(const std::vector<int>& unknowns) const;
  /// The number of rows forward_columns(unknowns) would have (its cost, before computing it).
  std::size_t reach(const std::vector<int>& unknowns) const;
  /// Nonzeros of L (the memory and the cost of a substitution).
  double factor_nonzeros() const;
  /// Seconds of the last numeric factorisation (without the ordering and the symbolic analysis): what a
  /// factorisation of a matrix of this pattern costs.
  double numeric_seconds() const;
  /// Floating-point operations of the numeric factorisation (CHOLMOD's count; sum of squared column
  /// counts for Eigen's): a machine-independent measure of its cost.
  double factor_flops() const;
  std::string name() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace toughness::core
