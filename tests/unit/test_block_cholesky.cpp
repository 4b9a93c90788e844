// The trailing-block factorisation (core/block_cholesky.hpp) against dense linear algebra: the trailing
// factor is the Cholesky factor of the Schur complement K_tt - K_te K_ee^-1 K_et, and forward/backward
// substitution solve K x = b; on both backends.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

#include "core/block_cholesky.hpp"
#include "core/sparse_cholesky.hpp"

using namespace toughness;

namespace {

/// A 2D grid Laplacian with a small diagonal shift and some longer-range couplings: sparse, positive
/// definite, with a nontrivial fill.
Eigen::SparseMatrix<double> grid_matrix(int nx, int ny) {
  const int n = nx * ny;
  std::vector<Eigen::Triplet<double>> t;
  auto id = [&](int i, int j) { return j * nx + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = id(i, j);
      double d = 0.05 + 0.01 * ((i * 7 + j * 3) % 5);
      auto couple = [&](int b, double k) {
        t.emplace_back(a, b, -k);
        t.emplace_back(b, a, -k);
        d += k;
        t.emplace_back(b, b, k);
      };
      if (i + 1 < nx) couple(id(i + 1, j), 1.0 + 0.1 * (j % 3));
      if (j + 1 < ny) couple(id(i, j + 1), 0.7);
      if (i + 1 < nx && j + 1 < ny) couple(id(i + 1, j + 1), 0.2);
      t.emplace_back(a, a, d);
    }
  Eigen::SparseMatrix<double> K(n, n);
  K.setFromTriplets(t.begin(), t.end());
  return K;
}

void check_backend(core::CholeskyBackend backend) {
  const Eigen::SparseMatrix<double> K = grid_matrix(17, 13);
  const Eigen::Index n = K.rows();
  // a compact block of unknowns in the middle, given in no particular order
  std::vector<int> last;
  for (int j = 8; j >= 4; --j)
    for (int i = 6; i < 11; ++i) last.push_back(j * 17 + i);
  core::BlockCholesky chol(backend);
  ASSERT_TRUE(chol.factorize(K, last));
  const auto& T = chol.trailing();
  ASSERT_EQ(T.size(), last.size());
  std::vector<int> sorted_t = T, sorted_last = last;
  std::sort(sorted_t.begin(), sorted_t.end());
  std::sort(sorted_last.begin(), sorted_last.end());
  EXPECT_EQ(sorted_t, sorted_last);
  // dense Schur complement in the factor's trailing order
  const Eigen::MatrixXd Kd = Eigen::MatrixXd(K);
  std::vector<int> first;
  std::vector<std::uint8_t> in_t(static_cast<std::size_t>(n), 0);
  for (int i : T) in_t[static_cast<std::size_t>(i)] = 1;
  for (Eigen::Index i = 0; i < n; ++i)
    if (!in_t[static_cast<std::size_t>(i)]) first.push_back(static_cast<int>(i));
  const auto nt = static_cast<Eigen::Index>(T.size()), ne = static_cast<Eigen::Index>(first.size());
  Eigen::MatrixXd Kee(ne, ne), Ket(ne, nt), Ktt(nt, nt);
  for (Eigen::Index a = 0; a < ne; ++a) {
    for (Eigen::Index b = 0; b < ne; ++b)
      Kee(a, b) = Kd(first[static_cast<std::size_t>(a)], first[static_cast<std::size_t>(b)]);
    for (Eigen::Index b = 0; b < nt; ++b)
      Ket(a, b) = Kd(first[static_cast<std::size_t>(a)], T[static_cast<std::size_t>(b)]);
  }
  for (Eigen::Index a = 0; a < nt; ++a)
    for (Eigen::Index b = 0; b < nt; ++b)
      Ktt(a, b) = Kd(T[static_cast<std::size_t>(a)], T[static_cast<std::size_t>(b)]);
  const Eigen::MatrixXd S = Ktt - Ket.transpose() * Kee.ldlt().solve(Ket);
  const Eigen::MatrixXd& Ltt = chol.trailing_factor();
  const Eigen::MatrixXd LLt = Ltt * Ltt.transpose();
  EXPECT_LT((LLt - S).norm(), 1e-10 * S.norm());
  // strictly lower triangular part only: the factor is triangular
  EXPECT_EQ(Ltt.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().norm(), 0.0);
  // solve
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) b[i] = std::sin(0.37 * static_cast<double>(i) + 1.0);
  const Eigen::VectorXd x = chol.solve(b);
  EXPECT_LT((Kd * x - b).norm(), 1e-10 * b.norm());
  // the trailing part of the forward substitution: L_tt y_t = b_t - K_te K_ee^-1 b_e (condensed load)
  const Eigen::VectorXd y = chol.forward(b);
  Eigen::VectorXd be(ne), bt(nt);
  for (Eigen::Index a = 0; a < ne; ++a) be[a] = b[first[static_cast<std::size_t>(a)]];
  for (Eigen::Index a = 0; a < nt; ++a) bt[a] = b[T[static_cast<std::size_t>(a)]];
  const Eigen::VectorXd condensed = bt - Ket.transpose() * Kee.ldlt().solve(be);
  EXPECT_LT((Ltt * y.tail(nt) - condensed).norm(), 1e-10 * condensed.norm());
}

/// forward_columns against full forward substitutions of unit vectors, and W^T W against the dense
/// inverse, for a set that mixes trailing unknowns with a compact block elsewhere.
void check_columns(core::CholeskyBackend backend) {
  const Eigen::SparseMatrix<double> K = grid_matrix(30, 20);
  const Eigen::Index n = K.rows();
  std::vector<int> last, U;
  for (int j = 10; j < 13; ++j)
    for (int i = 14; i < 17; ++i) last.push_back(j * 30 + i);
  for (int j = 2; j < 5; ++j)
    for (int i = 3; i < 6; ++i) U.push_back(j * 30 + i);
  U.push_back(last[4]);
  U.push_back(last[0]);
  core::BlockCholesky chol(backend);
  ASSERT_TRUE(chol.factorize(K, last));
  const core::BlockCholesky::Columns W = chol.forward_columns(U);
  ASSERT_EQ(W.values.cols(), static_cast<Eigen::Index>(U.size()));
  ASSERT_EQ(W.values.rows(), static_cast<Eigen::Index>(W.rows.size()));
  EXPECT_EQ(chol.reach(U), W.rows.size());
  EXPECT_TRUE(std::is_sorted(W.rows.begin(), W.rows.end()));
  // a compact set reaches only part of the factor (the separators above it)
  EXPECT_LT(W.rows.size(), static_cast<std::size_t>(n) / 2);
  std::vector<int> local(static_cast<std::size_t>(n), -1);
  for (std::size_t k = 0; k < W.rows.size(); ++k) local[static_cast<std::size_t>(W.rows[k])] = static_cast<int>(k);
  for (std::size_t j = 0; j < U.size(); ++j) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    e[U[j]] = 1.0;
    const Eigen::VectorXd y = chol.forward(e);
    double outside = 0.0, diff = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) {
      const int l = local[static_cast<std::size_t>(k)];
      if (l < 0)
        outside = std::max(outside, std::fabs(y[k]));
      else
        diff = std::max(diff, std::fabs(y[k] - W.values(l, static_cast<Eigen::Index>(j))));
    }
    EXPECT_EQ(outside, 0.0) << "column " << j << " is nonzero outside its reach";
    EXPECT_LT(diff, 1e-12 * y.lpNorm<Eigen::Infinity>()) << "column " << j;
  }
  const Eigen::MatrixXd Kinv = Eigen::MatrixXd(K).ldlt().solve(Eigen::MatrixXd::Identity(n, n));
  const auto r = static_cast<Eigen::Index>(U.size());
  Eigen::MatrixXd G(r, r);
  for (Eigen::Index a = 0; a < r; ++a)
    for (Eigen::Index b = 0; b < r; ++b) G(a, b) = Kinv(U[static_cast<std::size_t>(a)], U[static_cast<std::size_t>(b)]);
  EXPECT_LT((W.values.transpose() * W.values - G).norm(), 1e-10 * G.norm());
}

}  // namespace

TEST(BlockCholesky, SparseForwardColumnsGiveTheInverseOnASetEigen) { check_columns(core::CholeskyBackend::eigen); }

TEST(BlockCholesky, SparseForwardColumnsGiveTheInverseOnASetCholmod) {
  if (!core::cholmod_available()) GTEST_SKIP() << "this build has no CHOLMOD";
  check_columns(core::CholeskyBackend::cholmod);
}

TEST(BlockCholesky, TrailingFactorIsTheSchurComplementEigen) { check_backend(core::CholeskyBackend::eigen); }

TEST(BlockCholesky, TrailingFactorIsTheSchurComplementCholmod) {
  if (!core::cholmod_available()) GTEST_SKIP() << "this build has no CHOLMOD";
  check_backend(core::CholeskyBackend::cholmod);
}

TEST(BlockCholesky, ReportsAMatrixThatIsNotPositiveDefinite) {
  Eigen::SparseMatrix<double> K = grid_matrix(6, 5);
  K.coeffRef(7, 7) = -1.0;
  for (auto backend : {core::CholeskyBackend::eigen, core::CholeskyBackend::cholmod}) {
    if (backend == core::CholeskyBackend::cholmod && !core::cholmod_available()) continue;
    core::BlockCholesky chol(backend);
    EXPECT_FALSE(chol.factorize(K, {1, 2, 3}));
  }
}

// METIS draws its random numbers from the process's one rand() stream: orderings computed at once on
// several threads (the concurrent cases of a campaign) must still each be the one a lone ordering gives,
// for the factor, and every result after it, to be bitwise that of a serial run.
TEST(BlockCholesky, ConcurrentOrderingsAreThoseOfASerialRun) {
  if (!core::cholmod_available()) GTEST_SKIP() << "this build has no CHOLMOD";
  const Eigen::SparseMatrix<double> K = grid_matrix(90, 80);
  const Eigen::Index n = K.rows();
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) b[i] = std::sin(0.37 * static_cast<double>(i) + 1.0);
  const std::vector<int> last = {40 * 90 + 45, 40 * 90 + 46, 41 * 90 + 45};
  // y = L^-1 P b in factor order: a different ordering gives other values
  auto forward_of_a_fresh_factor = [&] {
    core::BlockCholesky chol(core::CholeskyBackend::cholmod);
    if (!chol.factorize(K, last)) return Eigen::VectorXd();
    return chol.forward(b);
  };
  const Eigen::VectorXd reference = forward_of_a_fresh_factor();
  ASSERT_EQ(reference.size(), n);
  constexpr int kThreads = 3, kRepeats = 8;
  std::vector<int> differing(kThreads, 0);
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t)
    pool.emplace_back([&, t] {
      for (int r = 0; r < kRepeats; ++r) {
        const Eigen::VectorXd y = forward_of_a_fresh_factor();
        if (y.size() != n || std::memcmp(y.data(), reference.data(), sizeof(double) * static_cast<std::size_t>(n)) != 0)
          ++differing[static_cast<std::size_t>(t)];
      }
    });
  for (auto& th : pool) th.join();
  for (int t = 0; t < kThreads; ++t)
    EXPECT_EQ(differing[static_cast<std::size_t>(t)], 0) << "thread " << t << ": factorisations unlike the serial one";
}
