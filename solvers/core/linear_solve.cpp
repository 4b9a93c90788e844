#include "core/linear_solve.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace toughness::core {

ConstrainedSystem::ConstrainedSystem(const Eigen::SparseMatrix<double>& K, std::vector<int> constrained)
    : K_(&K), dofs_(std::move(constrained)), llt_(CholeskyBackend::automatic) {
  const int n = static_cast<int>(K.rows());
  map_.assign(static_cast<std::size_t>(n), 0);
  for (std::size_t c = 0; c < dofs_.size(); ++c) {
    const int d = dofs_[c];
    if (d < 0 || d >= n) throw std::runtime_error("constraints: DOF " + std::to_string(d) + " out of range");
    if (map_[static_cast<std::size_t>(d)] < 0)
      throw std::runtime_error("constraints: DOF " + std::to_string(d) + " twice");
    map_[static_cast<std::size_t>(d)] = -static_cast<int>(c) - 1;
  }
  for (int& m : map_)
    if (m >= 0) m = nf_++;
  std::vector<Eigen::Triplet<double, int>> trip;
  trip.reserve(static_cast<std::size_t>(K.nonZeros()) / 2 + static_cast<std::size_t>(n));
  for (int col = 0; col < K.outerSize(); ++col) {
    const int mc = map_[static_cast<std::size_t>(col)];
    if (mc < 0) continue;
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, col); it; ++it) {
      const int mr = map_[static_cast<std::size_t>(it.row())];
      if (mr >= mc) trip.emplace_back(mr, mc, it.value());  // lower triangle is all LLT reads
    }
  }
  Eigen::SparseMatrix<double> Kff(nf_, nf_);
  Kff.setFromTriplets(trip.begin(), trip.end());
  // Eigen's simplicial LLT below 30,000 free DOFs, CHOLMOD's supernodal one above (core/sparse_cholesky)
  if (!llt_.factorize(Kff))
    throw std::runtime_error(
        "stiffness matrix is not positive definite: part of the lattice is not held by the "
        "boundary conditions (a mechanism)");
}

LinearSolution ConstrainedSystem::solve(const std::vector<double>& values) const {
  const int n = static_cast<int>(K_->rows());
  if (values.size() != dofs_.size()) throw std::runtime_error("constraints: dofs and values differ in length");
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nf_);
  for (int col = 0; col < K_->outerSize(); ++col) {
    const int mc = map_[static_cast<std::size_t>(col)];
    if (mc >= 0) continue;
    const double v = values[static_cast<std::size_t>(-mc - 1)];
    for (Eigen::SparseMatrix<double>::InnerIterator it(*K_, col); it; ++it) {
      const int mr = map_[static_cast<std::size_t>(it.row())];
      if (mr >= 0) rhs[mr] -= it.value() * v;
    }
  }
  const Eigen::VectorXd qf = llt_.solve(rhs);
  LinearSolution sol;
  sol.free_dofs = nf_;
  sol.q.assign(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    const int m = map_[static_cast<std::size_t>(i)];
    sol.q[static_cast<std::size_t>(i)] = m >= 0 ? qf[m] : values[static_cast<std::size_t>(-m - 1)];
  }
  const Eigen::Map<const Eigen::VectorXd> q(sol.q.data(), n);
  const Eigen::VectorXd Kq = *K_ * q;
  sol.energy = 0.5 * q.dot(Kq);
  sol.reactions.resize(dofs_.size());
  for (std::size_t c = 0; c < dofs_.size(); ++c) sol.reactions[c] = Kq[dofs_[c]];
  return sol;
}

Eigen::MatrixXd ConstrainedSystem::solve_forces(const Eigen::MatrixXd& F) const {
  const auto n = static_cast<Eigen::Index>(K_->rows());
  if (F.rows() != n) throw std::runtime_error("forces: one row per DOF");
  Eigen::MatrixXd Ff(nf_, F.cols());
  for (Eigen::Index i = 0; i < n; ++i)
    if (const int m = map_[static_cast<std::size_t>(i)]; m >= 0) Ff.row(m) = F.row(i);
  const Eigen::MatrixXd Qf = llt_.solve_many(Ff);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n, F.cols());
  for (Eigen::Index i = 0; i < n; ++i)
    if (const int m = map_[static_cast<std::size_t>(i)]; m >= 0) Q.row(i) = Qf.row(m);
  return Q;
}

LinearSolution solve_linear(const Eigen::SparseMatrix<double>& K, const Constraints& bc) {
  if (bc.dofs.size() != bc.values.size()) throw std::runtime_error("constraints: dofs and values differ in length");
  return ConstrainedSystem(K, bc.dofs).solve(bc.values);
}

}  // namespace toughness::core
