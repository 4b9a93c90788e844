#pragma once
// A Newton tangent for problems whose stiffness changes only in a small region: a cohesive zone that
// softens ahead of a crack while the rest of the specimen stays elastic. One reference tangent A is
// factorised; at each iteration the current tangent K = sum_e K_e (e: the problem's elements, here the
// interfaces) is taken as
//     K ~ A + sum_{e in F} (K_e - A_e) = A + P^T D P,
// where F are the elements whose Hessian changed by more than `threshold` (entries scaled by
// sqrt(A_ii A_jj)), S the DOFs they touch, P selects S and D is the dense |S| x |S| sum of their changes.
// An element is taken or left whole: the neglected part is a sum of whole-element changes, each small
// relative to the element's own stiffness, so it perturbs every Rayleigh quotient by at most about the
// threshold (dropping single entries instead would break the elements' equilibrium and can turn a
// positive definite K into an indefinite model). The columns W = A^-1 P^T are solved once per DOF (F and
// S only grow) and kept, so an iteration costs one solve with A, products with W and a dense
// eigenproblem of size |S|, instead of a factorisation.
//
// The small eigenproblem gives the inertia of the model: with G = P A^-1 P^T = L L^T and H = L^T D L,
// the eigenvalues 1 + eig(H) are those of A^-1 K on the changed subspace (the rest are 1). The model is
// positive definite iff min(1 + eig(H)) > 0, and the eigenvector w of a negative one gives the direction
// z = W L^-T w with z^T K z = 1 + eig(H) < 0. Solves use the spectral form
//     K^-1 r = A^-1 r + W L^-T V diag(1 / mu_i - 1) V^T L^-1 (A^-1 r)_S,   mu_i = 1 + eig(H),
// with mu_i floored at mu_floor, and the reference stiffness (mu_i = 1) along negative curvature: a
// descent direction where K is indefinite (the negative curvature itself is followed by Newton's
// negative-curvature step).
//
// The neglected part (changes below the threshold, e.g. the geometric stiffness of the exact rotations)
// makes this a modified Newton method: linear convergence at a rate of about the neglected relative
// change over the smallest eigenvalue ratio. The residual is always exact, so the converged state is the
// same as with the full tangent. reset() drops the reference (Newton calls it when an iteration stalls or
// a negative curvature of the model gives no descent); the reference is also refactorised when |S| would
// exceed max_rank. The reference is the secant stiffness (the tangent where nothing softens), so that it
// can be factorised at any point; where even that is singular, a growing shift of the free diagonal is
// added.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include "core/minimize.hpp"
#include "core/problem.hpp"
#include "core/sparse_cholesky.hpp"
#include "core/trace.hpp"

namespace toughness::core {

struct LowRankOptions {
  double threshold = 1e-3;  ///< an element joins F when |K_e,ij - A_e,ij| > threshold sqrt(A_ii A_jj)
  int max_rank = 0;         ///< largest |S| before the reference is refactorised (0: from max_bytes)
  double max_bytes = 2e9;   ///< memory for W when max_rank = 0 (at most 3000 columns)
  double mu_floor = 1e-3;   ///< smallest |1 + eig(H)| used in the solve
};

/// Problem (core/minimize.hpp) with elements: element_size (DOFs per element, a constant),
/// num_elements(), element_dofs(k, int*), element_hessians(x, double* h, bool secant) (row-major
/// blocks; secant: the positive semi-definite stand-in of a softening element, as in hessian_values).
class LowRankTangent {
  /// Adds the seconds of its scope to acc (the low_rank trace).
  struct ScopedTimer {
    double& acc;
    std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
    ~ScopedTimer() { acc += detail::seconds_since(t0); }
  };

 public:
  LowRankTangent(NewtonWorkspace& ws, LowRankOptions o = {}) : ws_(ws), o_(o), chol_(ws.backend) {}
  ~LowRankTangent() {
    if (tracing(TraceTopic::low_rank))
      std::fprintf(
          stderr,
          "low-rank tangent: %lld references, %lld columns (%.2f s), dense %.2f s, elements %.2f s, solves %.2f s\n",
          reference_factorizations_, columns_, t_columns_, t_dense_, t_elements_, t_solve_);
  }

  /// Drops the reference: the next prepare() factorises the tangent at its point.
  void reset() { have_reference_ = false; }
  static constexpr bool can_reset = true;
  int rank() const { return static_cast<int>(S_.size()); }
  long long reference_factorizations() const { return reference_factorizations_; }

  template <ElementProblem Problem>
  TangentReport prepare(const Problem& P, const FixedDofs& fx, const double* x, MinimizeStats& st) {
    TangentReport rep;
    constexpr int ne = Problem::element_size;
    const std::size_t n = P.size();
    if (!have_reference_ && !refactorize(P, fx, x, st, rep)) return rep;
    {
      const ScopedTimer timer{t_elements_};
      cur_h_.resize(ne * ne * P.num_elements());
      P.element_hessians(x, cur_h_.data());
    }
    if (!collect(P, fx)) {
      // too many changed DOFs: a new reference at x (its secant stiffness); cur_h_ still holds the tangent
      // blocks at x, so the softening elements (tangent != secant) enter the new correction
      if (!refactorize(P, fx, x, st, rep)) return rep;
      collect(P, fx);
    }
    const auto m = static_cast<Eigen::Index>(S_.size());
    rep.ok = true;
    rep.inertia_known = true;
    eig_.clear();
    if (m == 0) {
      rep.min_eigenvalue_ratio = 1.0;
      return rep;
    }
    const ScopedTimer timer{t_dense_};
    // D: the changes of the elements in F, on S x S
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(m, m);
    int dofs[ne];
    for (int e : F_) {
      P.element_dofs(static_cast<std::size_t>(e), dofs);
      const double* hc = cur_h_.data() + static_cast<std::size_t>(ne * ne) * static_cast<std::size_t>(e);
      const double* hr = ref_h_.data() + static_cast<std::size_t>(ne * ne) * static_cast<std::size_t>(e);
      for (int i = 0; i < ne; ++i) {
        const int a = pos_[static_cast<std::size_t>(dofs[i])];
        if (a < 0) continue;  // a fixed DOF
        for (int j = 0; j < ne; ++j) {
          const int b = pos_[static_cast<std::size_t>(dofs[j])];
          if (b >= 0) D(a, b) += hc[ne * i + j] - hr[ne * i + j];
        }
      }
    }
    D = 0.5 * (D + D.transpose());
    // Fast path, O(m^3 / 3): with A and G^-1 positive definite, the inertia of K = A + P^T D P is that of
    // the Schur form S = G^-1 + D (Haynsworth), so a Cholesky factor of S exists iff the model is
    // positive definite. G^-1 changes only when S grows (collect()). The smallest eigenvalue ratio is
    // estimated by inverse iteration on the pencil (S, G^-1): a Rayleigh quotient, an upper bound. Only an
    // indefinite or nearly singular model needs the eigendecomposition below (the direction of negative
    // curvature, the floored solve).
    {
      const Eigen::MatrixXd Sm = Ginv_ + D;
      sllt_.compute(Sm);
      if (sllt_.info() == Eigen::Success) {
        Eigen::VectorXd v(m);
        for (Eigen::Index i = 0; i < m; ++i) v[i] = 1.0 + 0.5 * std::sin(1.7 * static_cast<double>(i + 1));
        for (int it = 0; it < 30; ++it) v = sllt_.solve(Ginv_ * v.normalized());
        const double q = v.dot(Sm * v) / v.dot(Ginv_ * v);
        if (q > 10.0 * o_.mu_floor) {
          rep.min_eigenvalue_ratio = q;
          return rep;
        }
      }
    }
    // H = L^T D L, G = L L^T: the eigenvalues 1 + eig(H) are those of the pencil (S, G^-1)
    Eigen::MatrixXd H = llt_.matrixU() * D * llt_.matrixL();
    H = 0.5 * (H + H.transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H);
    if (es.info() != Eigen::Success) {
      rep.ok = false;
      rep.message = "eigenproblem of the low-rank correction failed";
      return rep;
    }
    V_ = es.eigenvectors();
    eig_.assign(static_cast<std::size_t>(m), 0.0);
    double mu_min = std::numeric_limits<double>::infinity();
    Eigen::Index i_min = 0;
    for (Eigen::Index i = 0; i < m; ++i) {
      const double mu = 1.0 + es.eigenvalues()[i];
      eig_[static_cast<std::size_t>(i)] = mu;
      if (mu < mu_min) {
        mu_min = mu;
        i_min = i;
      }
    }
    rep.min_eigenvalue_ratio = mu_min;
    rep.indefinite = mu_min <= 0.0;
    if (rep.indefinite) {
      ++st.shifted;
      // z = W L^-T w, z^T K z = mu_min |w|^2 (|w| = 1)
      const Eigen::VectorXd c = llt_.matrixU().solve(V_.col(i_min));
      rep.z = W_.leftCols(m) * c;
      for (std::size_t i = 0; i < n; ++i)
        if (fx.fixed[i]) rep.z[static_cast<Eigen::Index>(i)] = 0.0;
      const double s = rep.z.lpNorm<Eigen::Infinity>();
      if (s > 0.0) {
        rep.z /= s;
        rep.curvature = mu_min / (s * s);
      } else {
        rep.z.resize(0);
      }
    }
    return rep;
  }

  Eigen::VectorXd solve(const Eigen::VectorXd& r) const {
    const ScopedTimer timer{t_solve_};
    Eigen::VectorXd y = chol_.solve(r);
    const auto m = static_cast<Eigen::Index>(S_.size());
    if (m == 0) return y;
    Eigen::VectorXd ys(m);
    for (Eigen::Index a = 0; a < m; ++a) ys[a] = y[S_[static_cast<std::size_t>(a)]];
    if (eig_.empty()) {
      // K^-1 r = y - W (G^-1 - G^-1 S^-1 G^-1) y_S  (Woodbury with S = G^-1 + D)
      const Eigen::VectorXd t = Ginv_ * ys;
      const Eigen::VectorXd w = t - Ginv_ * sllt_.solve(t);
      y.noalias() -= W_.leftCols(m) * w;
      return y;
    }
    Eigen::VectorXd u = V_.transpose() * llt_.matrixL().solve(ys);
    for (Eigen::Index i = 0; i < m; ++i) {
      // a direction of negative curvature gets the reference stiffness (the negative-curvature step
      // handles it); a nearly singular one is floored
      const double e = eig_[static_cast<std::size_t>(i)];
      const double mu = e <= 0.0 ? 1.0 : std::max(e, o_.mu_floor);
      u[i] *= 1.0 / mu - 1.0;
    }
    const Eigen::VectorXd w = llt_.matrixU().solve(V_ * u);
    y.noalias() += W_.leftCols(m) * w;
    return y;
  }
  /// K v with the current tangent's element blocks from the last prepare() (no assembly).
  template <ElementProblem Problem>
  Eigen::VectorXd multiply_current(const Problem& P, const Eigen::VectorXd& v) const {
    constexpr int ne = Problem::element_size;
    Eigen::VectorXd y = Eigen::VectorXd::Zero(v.size());
    int dofs[ne];
    for (std::size_t e = 0; e < P.num_elements(); ++e) {
      P.element_dofs(e, dofs);
      const double* h = cur_h_.data() + static_cast<std::size_t>(ne * ne) * e;
      for (int i = 0; i < ne; ++i) {
        double s = 0.0;
        for (int j = 0; j < ne; ++j) s += h[ne * i + j] * v[dofs[j]];
        y[dofs[i]] += s;
      }
    }
    return y;
  }
  /// Solves with the reference tangent alone (stiffer than K where joints soften: a cautious predictor).
  Eigen::VectorXd solve_reference(const Eigen::VectorXd& r) const { return chol_.solve(r); }

 private:
  int max_rank(std::size_t n) const {
    if (o_.max_rank > 0) return o_.max_rank;
    return static_cast<int>(
        std::clamp(o_.max_bytes / (8.0 * static_cast<double>(std::max<std::size_t>(n, 1))), 16.0, 3000.0));
  }

  /// Assembles and factorises the secant stiffness at x as the new reference (with a growing shift of
  /// the free diagonal where it is not positive definite: a mechanism of failed joints; the shift is the
  /// one part of A the model does not correct) and keeps its element blocks.
  template <ElementProblem Problem>
  bool refactorize(const Problem& P, const FixedDofs& fx, const double* x, MinimizeStats& st, TangentReport& rep) {
    constexpr int ne = Problem::element_size;
    const std::size_t n = P.size();
    // the secant stand-in (positive semi-definite where joints soften; the tangent where they do not):
    // the model then adds the softening elements' tangent - secant change, so it stays exact
    P.hessian_values(x, ws_.K, true);
    constrain(ws_, fx);
    const double* val = ws_.K.valuePtr();
    const double mean_diag = mean_free_diagonal(ws_, fx);
    double mu = 0.0;
    bool ok = false;
    for (int attempt = 0; attempt < 16 && !ok; ++attempt) {
      if (attempt > 0) {
        const double next = attempt == 1 ? 1e-6 * mean_diag : 10.0 * mu;
        shift_free_diagonal(ws_, fx, next - mu);
        mu = next;
      }
      ok = chol_.factorize(ws_.K);
      ++st.factorizations;
      ++reference_factorizations_;
    }
    diag_.assign(n, 1.0);
    for (std::size_t i = 0; i < n; ++i)
      diag_[i] = std::max(std::fabs(val[ws_.diag_slots[i]]), std::numeric_limits<double>::min());
    ref_h_.resize(ne * ne * P.num_elements());
    P.element_hessians(x, ref_h_.data(), true);
    flagged_.assign(P.num_elements(), 0);
    F_.clear();
    S_.clear();
    pos_.assign(n, -1);
    W_.resize(static_cast<Eigen::Index>(n), 0);
    have_reference_ = ok;
    if (!ok) rep.message = "reference tangent could not be made positive definite";
    return ok;
  }

  /// Adds to F every element whose Hessian changed by more than the threshold and its free DOFs to S,
  /// solves the new columns of W and refreshes G's Cholesky factor. False when S would exceed max_rank.
  template <ElementProblem Problem>
  bool collect(const Problem& P, const FixedDofs& fx) {
    constexpr int ne = Problem::element_size;
    const std::size_t n = P.size();
    std::vector<int> fresh_elements, fresh;
    int dofs[ne];
    for (std::size_t e = 0; e < P.num_elements(); ++e) {
      if (flagged_[e]) continue;
      P.element_dofs(e, dofs);
      const double* hc = cur_h_.data() + static_cast<std::size_t>(ne * ne) * e;
      const double* hr = ref_h_.data() + static_cast<std::size_t>(ne * ne) * e;
      bool changed = false;
      for (int i = 0; i < ne && !changed; ++i)
        for (int j = 0; j < ne; ++j)
          if (std::fabs(hc[ne * i + j] - hr[ne * i + j]) >
              o_.threshold *
                  std::sqrt(diag_[static_cast<std::size_t>(dofs[i])] * diag_[static_cast<std::size_t>(dofs[j])])) {
            changed = true;
            break;
          }
      if (!changed) continue;
      fresh_elements.push_back(static_cast<int>(e));
      for (int i = 0; i < ne; ++i) {
        const auto d = static_cast<std::size_t>(dofs[i]);
        if (!fx.fixed[d] && pos_[d] == -1) {
          pos_[d] = -2;  // marked; numbered below
          fresh.push_back(dofs[i]);
        }
      }
    }
    if (static_cast<int>(S_.size() + fresh.size()) > max_rank(n)) {
      for (int d : fresh) pos_[static_cast<std::size_t>(d)] = -1;
      return false;
    }
    for (int e : fresh_elements) {
      flagged_[static_cast<std::size_t>(e)] = 1;
      F_.push_back(e);
    }
    if (fresh.empty()) return true;
    std::sort(fresh.begin(), fresh.end());
    const ScopedTimer timer{t_columns_};
    const auto m0 = static_cast<Eigen::Index>(S_.size());
    const auto k = static_cast<Eigen::Index>(fresh.size());
    columns_ += k;
    W_.conservativeResize(Eigen::NoChange, m0 + k);
    // new columns A^-1 e_j, solved in blocks of up to 128 right-hand sides (BLAS 3 in the supernodal
    // solve; 32 at a time took 4x longer per column at 100k bricks)
    constexpr Eigen::Index kBlock = 128;
    for (Eigen::Index j0 = 0; j0 < k; j0 += kBlock) {
      const Eigen::Index kb = std::min(kBlock, k - j0);
      Eigen::MatrixXd E = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), kb);
      for (Eigen::Index j = 0; j < kb; ++j) E(fresh[static_cast<std::size_t>(j0 + j)], j) = 1.0;
      W_.middleCols(m0 + j0, kb) = chol_.solve_many(E);
    }
    for (Eigen::Index j = 0; j < k; ++j) {
      pos_[static_cast<std::size_t>(fresh[static_cast<std::size_t>(j)])] = static_cast<int>(m0 + j);
      S_.push_back(fresh[static_cast<std::size_t>(j)]);
    }
    const auto m = m0 + k;
    Eigen::MatrixXd G(m, m);
    for (Eigen::Index a = 0; a < m; ++a) G.row(a) = W_.row(S_[static_cast<std::size_t>(a)]);
    G = 0.5 * (G + G.transpose());
    llt_.compute(G);
    Ginv_ = llt_.solve(Eigen::MatrixXd::Identity(m, m));
    Ginv_ = 0.5 * (Ginv_ + Ginv_.transpose());
    return true;
  }

  NewtonWorkspace& ws_;
  LowRankOptions o_;
  SparseCholesky chol_;
  bool have_reference_ = false;
  std::vector<double> diag_;           ///< |diagonal| of the reference (the scale of the threshold)
  std::vector<double> ref_h_, cur_h_;  ///< element Hessians at the reference and at the current point
  std::vector<std::uint8_t> flagged_;  ///< 1 for the elements in F
  std::vector<int> F_;                 ///< changed elements
  std::vector<int> S_, pos_;           ///< changed DOFs; pos_[dof] = index in S_, -1 (not in S) or -2 (marking)
  Eigen::MatrixXd W_;                  ///< n x |S|: A^-1 P^T
  Eigen::LLT<Eigen::MatrixXd> llt_;    ///< G = P A^-1 P^T = L L^T
  Eigen::MatrixXd Ginv_;               ///< G^-1: the reference's Schur complement onto S
  Eigen::LLT<Eigen::MatrixXd> sllt_;   ///< S = G^-1 + D (the fast path)
  Eigen::MatrixXd V_;                  ///< eigenvectors of H
  std::vector<double> eig_;            ///< 1 + eigenvalues of H; empty when the last prepare() took the fast path
  long long reference_factorizations_ = 0;
  long long columns_ = 0;
  double t_columns_ = 0.0, t_dense_ = 0.0, t_elements_ = 0.0;
  mutable double t_solve_ = 0.0;
};

}  // namespace toughness::core
