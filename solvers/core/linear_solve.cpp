#include "core/linear_solve.hpp"

#include <Eigen/SparseCholesky>
#include <stdexcept>
#include <string>

#include "core/sparse_cholesky.hpp"

namespace toughness::core {

LinearSolution solve_linear(const Eigen::SparseMatrix<double>& K, const Constraints& bc) {
  const int n = static_cast<int>(K.rows());
  if (bc.dofs.size() != bc.values.size()) throw std::runtime_error("constraints: dofs and values differ in length");
  std::vector<int> map(static_cast<std::size_t>(n), 0);  // >= 0: free index; < 0: -(constraint index) - 1
  for (std::size_t c = 0; c < bc.dofs.size(); ++c) {
    const int d = bc.dofs[c];
    if (d < 0 || d >= n) throw std::runtime_error("constraints: DOF " + std::to_string(d) + " out of range");
    if (map[static_cast<std::size_t>(d)] < 0)
      throw std::runtime_error("constraints: DOF " + std::to_string(d) + " twice");
    map[static_cast<std::size_t>(d)] = -static_cast<int>(c) - 1;
  }
  int nf = 0;
  for (int& m : map)
    if (m >= 0) m = nf++;

  std::vector<Eigen::Triplet<double, int>> trip;
  trip.reserve(static_cast<std::size_t>(K.nonZeros()) / 2 + static_cast<std::size_t>(n));
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nf);
  for (int col = 0; col < K.outerSize(); ++col) {
    const int mc = map[static_cast<std::size_t>(col)];
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, col); it; ++it) {
      const int mr = map[static_cast<std::size_t>(it.row())];
      if (mr < 0) continue;
      if (mc >= 0) {
        if (mr >= mc) trip.emplace_back(mr, mc, it.value());  // lower triangle is all LLT reads
      } else {
        rhs[mr] -= it.value() * bc.values[static_cast<std::size_t>(-mc - 1)];
      }
    }
  }
  Eigen::SparseMatrix<double> Kff(nf, nf);
  Kff.setFromTriplets(trip.begin(), trip.end());

  // Eigen's simplicial LLT below 30,000 free DOFs, CHOLMOD's supernodal one above (core/sparse_cholesky)
  core::SparseCholesky llt(core::CholeskyBackend::automatic);
  if (!llt.factorize(Kff))
    throw std::runtime_error(
        "stiffness matrix is not positive definite: part of the lattice is not held by the "
        "boundary conditions (a mechanism)");
  const Eigen::VectorXd qf = llt.solve(rhs);

  LinearSolution sol;
  sol.free_dofs = nf;
  sol.q.assign(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    const int m = map[static_cast<std::size_t>(i)];
    sol.q[static_cast<std::size_t>(i)] = m >= 0 ? qf[m] : bc.values[static_cast<std::size_t>(-m - 1)];
  }
  const Eigen::Map<const Eigen::VectorXd> q(sol.q.data(), n);
  const Eigen::VectorXd Kq = K * q;
  sol.energy = 0.5 * q.dot(Kq);
  sol.reactions.resize(bc.dofs.size());
  for (std::size_t c = 0; c < bc.dofs.size(); ++c) sol.reactions[c] = Kq[bc.dofs[c]];
  return sol;
}

}  // namespace toughness::core
