#pragma once
// Newton's method for a structure that stays linear elastic except in a region R where it softens (the
// process zone ahead of a crack), by condensation of everything else onto R.
//
// The reference stiffness A (the undamaged structure at rest) is factorised once, A = P^T L L^T P (core/
// block_cholesky.hpp). For any region, W = L^-1 P U_R (U_R: the unit columns of R's DOFs) is sparse: a
// column reaches only the factor rows of its ancestors in the elimination tree. W^T W = (A^-1)_RR, so
// S = (W^T W)^-1 is the stiffness of the whole structure condensed onto R, and a new region costs these
// columns, not a new factorisation. Split the energy into the elements of R (all of their DOFs in R or
// fixed), Pi_R, and the rest, Pi_X, which is modelled as quadratic with Hessian A - A_R (A_R: the
// reference blocks of R's elements). Eliminating the DOFs outside R from that model leaves, for a move
// d of R's DOFs from the current state x,
//     m(d) = g^.d + d.(S - A_R)d / 2 + Pi_R(x + d) - Pi_R(x),   g^ = r_R - A_RE A_EE^-1 r_E = S (A^-1 r)_R
// with r the gradient of Pi_X at x ((A^-1 r)_R = W^T y, y = L^-1 P r: one forward substitution). m is
// minimised by a dense Newton method with R's exact element energies, so every softening interface is
// followed exactly and the inertia of the dense Hessian S - A_R + K_R(x + d) is that of the condensed
// tangent (a Cholesky failure is a true negative eigenvalue). The DOFs outside R then follow by one
// backward substitution: s = A^-1 (-r + U_R lambda) with lambda = S (d + (A^-1 r)_R), so that s_R = d.
// This outer step is exact where Pi_X is quadratic; the small nonlinearity outside R (exact rotations)
// is corrected by repeating it from the exact residual, so the converged state is an equilibrium of the
// full energy to the same test as the other minimisers. Each outer iteration costs one gradient, one
// forward and one backward substitution; the inner iterations cost O(|R|^3) dense work and no full-size
// operation.
//
// A long process zone makes that cube the whole cost. The same inner Newton then runs on a sparse form
// of its matrices (RegionSolver::sparse): the tangent with R's exact elements and the reference outside,
// K = A - A_R + K_R(x + d), has the Schur complement S - A_R + K_R(x + d) onto R, because R's elements
// touch no DOF outside R. So a sparse Cholesky factorisation of K (plus mu on R's diagonal for a
// shift) succeeds exactly when the dense Hessian is positive definite, (K^-1 [0; v])_R is the dense
// Hessian's inverse times v, and with A_OO (the reference on the free DOFs outside R, factorised once
// per region) S v = A_RR v - A_RO A_OO^-1 A_OR v, g^ = r_R - A_RO A_OO^-1 r_O and the outer step's
// s_O = -A_OO^-1 (r_O + A_OR d). The iterates are the dense ones to round-off, at a sparse factorisation
// per dense one: the choice (RegionSolver::automatic) is by measured cost alone.
//
// R must hold every element that leaves its linear behaviour. After each solve the elements outside R
// are checked (Problem::element_softening); any that soften are reported (outside_softening()) and the
// solve counts as not converged: the caller grows R around them and around the elements closest to
// failure (grow()) and solves again. R starts empty: while everything is elastic no region is needed.
// The reference is refactorised (with R last, where W is L_tt^-1 on R's rows alone) only for new fixed
// DOFs or when W would be too large (CondensedOptions::max_columns).
//
// Problem: a RegionProblem (core/problem.hpp): that of core/minimize.hpp plus hessian_pattern(), dofs_per_particle,
// elements (element_size, num_elements, element_dofs, element_gradient(k, x, g), element_hessian(k, x, h)),
// initial_hessian_values(K), initial_element_hessian(k, h), element_softening(x), element_failure_progress(x) and
// element_progress(k, x) (brick_mortar::BrickSystem).
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "core/block_cholesky.hpp"
#include "core/minimize.hpp"
#include "core/problem.hpp"
#include "core/trace.hpp"

namespace toughness::core {

/// How the region's Newton systems are solved. dense: the condensed Hessian as an |R| x |R| matrix
/// (O(|R|^3) per factorisation, nothing of full size). sparse: the structure's tangent with R's exact
/// elements, factorised as a sparse matrix (its Schur complement onto R is the dense Hessian, so the
/// iterates are the dense ones to round-off; O(a sparse factorisation) each, whatever |R|). automatic:
/// dense while a dense factorisation's operations (|R|^3 / 3) cost less than those of a sparse one
/// (counted on the reference's factorisation, times CondensedOptions::sparse_operation_cost), sparse
/// from then on. The choice is by operation counts, not by timings, so that it, and with it every
/// result, is the same on any machine and at any load.
enum class RegionSolver { automatic, dense, sparse };

struct CondensedOptions {
  double region_fraction = 0.5;       ///< grow(): also the elements within this fraction of the largest softening
  int margin = 2;                     ///< element layers added around the elements R must hold
  double softening_threshold = 0.02;  ///< element_softening above which an element outside R grows R
  int max_outer = 40;
  int max_inner = 500;
  std::size_t max_region = 9000;  ///< largest |R| (DOFs) of the dense region: its work grows as the cube
  double max_columns = 3e7;       ///< largest |R| x (factor rows R reaches) before R is refactorised last
  RegionSolver region_solver = RegionSolver::automatic;
  /// automatic: the cost of a sparse factorisation's operation in dense ones (Eigen's blocked dense
  /// Cholesky against the sparse factorisations of these lattices, measured, docs/decisions.md item 39)
  double sparse_operation_cost = 8.0;
};

class CondensedRegion {
 public:
  explicit CondensedRegion(CholeskyBackend backend = CholeskyBackend::automatic, CondensedOptions o = {})
      : o_(o), chol_(backend), ws_(backend), oo_chol_(backend), hess_chol_(backend) {}
  ~CondensedRegion() {
    if (tracing(TraceTopic::region))
      std::fprintf(
          stderr,
          "condensed region: %lld factorisations (%.2f s), region %zu DOFs (%s), outer %lld, inner %lld "
          "(%.2f s), substitutions %.2f s, checks %.2f s, dense factorisations %lld (%.2f s), sparse %lld (%.2f s)\n",
          factorizations_, t_factor_, dofs_.size(), sparse_ ? "sparse" : "dense", outer_, inner_, t_dense_, t_subst_,
          t_check_, dense_factorizations_, t_llt_, sparse_factorizations_, t_sparse_factor_);
  }

  std::size_t region_size() const { return dofs_.size(); }
  long long factorizations() const { return factorizations_; }
  /// Elements outside R found softening by the last solve (empty when R was large enough).
  const std::vector<int>& outside_softening() const { return outside_; }
  /// True while the region is solved sparse (RegionSolver).
  bool sparse() const { return sparse_; }
  /// True once grow() refused a region larger than max_region.
  bool at_size_limit() const { return at_size_limit_; }

  /// Adds the DOFs of the elements `seed` (and, given x, of the elements that soften most there) and of
  /// `margin` element layers around them to R (set_region). Returns false when R would exceed max_region.
  template <RegionProblem Problem>
  bool grow(const Problem& P, const FixedDofs& fx, const std::vector<int>& seed_in, MinimizeStats& st,
            const double* x = nullptr) {
    build_adjacency(P);
    std::vector<int> seed = seed_in;
    if (x) {
      // with the elements that soften most at x (within region_fraction of the largest softening), the
      // process zone's core, whose neighbours are the next to soften
      const std::vector<double> p = P.element_softening(x);
      const double pmax = p.empty() ? 0.0 : *std::max_element(p.begin(), p.end());
      if (pmax > 0.0)
        for (std::size_t k = 0; k < p.size(); ++k)
          if (p[k] >= o_.region_fraction * pmax) seed.push_back(static_cast<int>(k));
    }
    std::vector<std::uint8_t> in(P.size(), 0);
    for (int d : dofs_) in[static_cast<std::size_t>(d)] = 1;
    constexpr int ne = Problem::element_size;
    int dofs[ne];
    std::vector<int> frontier;
    for (int e : seed) {
      P.element_dofs(static_cast<std::size_t>(e), dofs);
      for (int d : dofs)
        if (!fx.fixed[static_cast<std::size_t>(d)] && !in[static_cast<std::size_t>(d)]) {
          in[static_cast<std::size_t>(d)] = 1;
          frontier.push_back(d);
        }
    }
    for (int layer = 0; layer < o_.margin; ++layer) {
      std::vector<int> next;
      for (int d : frontier)
        for (int s = dof_elem_offset_[static_cast<std::size_t>(d)];
             s < dof_elem_offset_[static_cast<std::size_t>(d) + 1]; ++s) {
          P.element_dofs(static_cast<std::size_t>(dof_elem_[static_cast<std::size_t>(s)]), dofs);
          for (int d2 : dofs)
            if (!fx.fixed[static_cast<std::size_t>(d2)] && !in[static_cast<std::size_t>(d2)]) {
              in[static_cast<std::size_t>(d2)] = 1;
              next.push_back(d2);
            }
        }
      frontier.swap(next);
    }
    std::vector<int> region;
    for (std::size_t i = 0; i < in.size(); ++i)
      if (in[i]) region.push_back(static_cast<int>(i));
    if (region.size() > o_.max_region && !use_sparse(region.size())) {  // (held dense)
      at_size_limit_ = true;
      return false;
    }
    return set_region(P, fx, region, st);
  }

  /// Sets R to the given free DOFs. The reference is factorised (with R last) only when it has not been
  /// for these fixed DOFs, or when R reaches too much of the factor; otherwise the condensed stiffness on
  /// R comes from the factor at hand: S = ((A^-1)_RR)^-1 = (W^T W)^-1 with W = L^-1 P U_R, whose columns
  /// are sparse (BlockCholesky::forward_columns).
  template <RegionProblem Problem>
  bool set_region(const Problem& P, const FixedDofs& fx, const std::vector<int>& region_in, MinimizeStats& st) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t n = P.size();
    const bool debug = tracing(TraceTopic::region);
    std::vector<int> region = region_in;
    std::sort(region.begin(), region.end());
    // the reference does not depend on the state: assembled once per set of fixed DOFs, with the fixed
    // rows and columns of the identity
    bool refactor = !factorised_;
    if (ws_.K.rows() != static_cast<Eigen::Index>(n) || ws_.fixed != fx.fixed) {
      auto ta = std::chrono::steady_clock::now();
      prepare_pattern(ws_, P.hessian_pattern(), fx);
      P.initial_hessian_values(ws_.K);
      // its coupling of free to fixed DOFs, the part constrain() removes and the predictor needs: the
      // fixed columns' free rows
      std::vector<Eigen::Triplet<double>> t;
      for (std::size_t c = 0; c < n; ++c)
        if (fx.fixed[c])
          for (Eigen::SparseMatrix<double>::InnerIterator it(ws_.K, static_cast<Eigen::Index>(c)); it; ++it)
            if (!fx.fixed[static_cast<std::size_t>(it.row())])
              t.emplace_back(static_cast<int>(it.row()), static_cast<int>(c), it.value());
      coupling_.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
      coupling_.setFromTriplets(t.begin(), t.end());
      constrain(ws_, fx);
      if (debug) std::fprintf(stderr, "condensed region: reference assembled in %.2f s\n", detail::seconds_since(ta));
      refactor = true;
    }
    const bool sparse = use_sparse(region.size());
    // the columns of W cost |R| x (rows they reach) in memory and about twice that times the reached
    // supernodes' widths in work: past o_.max_columns entries a factorisation with R last (where W is
    // L_tt^-1 on R's rows alone) is the cheaper way. The sparse region needs the reference only for the
    // predictor's solves.
    if (!refactor && !sparse &&
        static_cast<double>(chol_.reach(region)) * static_cast<double>(region.size()) > o_.max_columns)
      refactor = true;
    double t_refactor = 0.0;
    if (refactor) {
      ++factorizations_;
      ++st.factorizations;
      factorised_ = false;
      const auto tf = std::chrono::steady_clock::now();
      const std::vector<int> last = sparse ? std::vector<int>{} : region;
      const bool ok = chol_.factorize(ws_.K, last, Problem::dofs_per_particle);
      t_refactor = detail::seconds_since(tf);
      if (ok && last.empty()) reference_flops_ = chol_.factor_flops();
      if (debug)
        std::fprintf(stderr, "condensed region: %zu DOFs, factorisation %.2f s (%.3g nonzeros, %s)\n", region.size(),
                     t_refactor, chol_.factor_nonzeros(), chol_.name().c_str());
      if (!ok) {
        ready_ = false;
        return false;
      }
      factorised_ = true;
    }
    dofs_ = region;
    pos_.assign(n, -1);
    for (std::size_t j = 0; j < dofs_.size(); ++j) pos_[static_cast<std::size_t>(dofs_[j])] = static_cast<int>(j);
    find_region_elements(P, fx);
    const auto tw = std::chrono::steady_clock::now();
    const bool ok = sparse ? set_sparse_region(P) : set_dense_region(P);
    if (debug)
      std::fprintf(stderr, "condensed region: %zu DOFs (%s), set up in %.2f s (reference factorisation %.3g flops)\n",
                   dofs_.size(), sparse ? "sparse" : "dense", detail::seconds_since(tw), reference_flops_);
    if (!ok) {
      ready_ = false;
      return false;
    }
    ready_ = true;
    const double t_set = detail::seconds_since(t0);
    t_factor_ += t_set;
    st.seconds_factorizing += t_set;
    return true;
  }

  /// Linear elastic predictor for a change dc of the fixed DOFs from the equilibrium q (g_at_q: the
  /// gradient there, if known; a commit of the history at q does not change it): x = q + dc, and
  /// the next solve's first iteration takes the gradient outside R as g(q) + A dc (linearised) instead of
  /// that at x, where the whole increment sits in the joints next to the fixed DOFs, far outside the
  /// linear range the condensation assumes. Where R's elements touch a moved DOF (their energy at x is
  /// then not that at q), x = q + dc - A_ff^-1 A_fc dc instead (one substitution).
  template <RegionProblem Problem>
  bool predict(const Problem& P, const FixedDofs& fx, const std::vector<double>& q, const std::vector<double>& dc,
               std::vector<double>& x, MinimizeStats& st, const std::vector<double>* g_at_q = nullptr) {
    if (!ready_ || ws_.fixed != fx.fixed) {
      if (!set_region(P, fx, dofs_, st)) return false;
    }
    const std::size_t n = P.size();
    const auto N = static_cast<Eigen::Index>(n);
    Eigen::VectorXd b = coupling_ * Eigen::Map<const Eigen::VectorXd>(dc.data(), N);
    x.resize(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = q[i] + dc[i];
    constexpr int ne = Problem::element_size;
    int dofs[ne];
    bool touches = false;
    for (int e : elems_) {
      P.element_dofs(static_cast<std::size_t>(e), dofs);
      for (int d : dofs) touches = touches || dc[static_cast<std::size_t>(d)] != 0.0;
    }
    if (!touches) {
      std::vector<double> own;
      if (!g_at_q) {
        own.resize(n);
        P.gradient(q.data(), own.data());
        ++st.energy_evaluations;
      }
      const std::vector<double>& g = g_at_q ? *g_at_q : own;
      pending_r_.resize(N);
      for (std::size_t i = 0; i < n; ++i)
        pending_r_[static_cast<Eigen::Index>(i)] = fx.fixed[i] ? 0.0 : g[i] + b[static_cast<Eigen::Index>(i)];
      pending_ = true;
      return true;
    }
    for (std::size_t i = 0; i < n; ++i)
      if (fx.fixed[i]) b[static_cast<Eigen::Index>(i)] = 0.0;
    const auto ts = std::chrono::steady_clock::now();
    const Eigen::VectorXd move = chol_.solve(b);
    t_subst_ += detail::seconds_since(ts);
    for (std::size_t i = 0; i < n; ++i)
      if (!fx.fixed[i]) x[i] -= move[static_cast<Eigen::Index>(i)];
    return true;
  }

  /// Minimises from x. With stop_at_failure, a solve that has met negative curvature (an unstable jump)
  /// stops as soon as an element of R fails completely: the stats' stopped_at_failure is then true, x is
  /// that state (not an equilibrium) and the stats say not converged.
  template <RegionProblem Problem>
  MinimizeStats solve(const Problem& P, const FixedDofs& fx, std::vector<double>& x, const MinimizeOptions& opt,
                      bool stop_at_failure = false) {
    const auto t0 = std::chrono::steady_clock::now();
    MinimizeStats st;
    outside_.clear();
    stop_at_failure_ = stop_at_failure;
    went_unstable_ = false;
    failed_in_jump_ = false;
    if (!ready_ || ws_.fixed != fx.fixed) {
      if (!set_region(P, fx, dofs_, st)) {
        st.message = "the reference stiffness is not positive definite";
        return st;
      }
    }
    const std::size_t n = P.size();
    const auto N = static_cast<Eigen::Index>(n);
    const auto m = static_cast<Eigen::Index>(dofs_.size());
    constexpr int ne = Problem::element_size;
    const bool debug = tracing(TraceTopic::newton);
    std::vector<double> g(n), trial(n);
    Eigen::VectorXd r(N);
    int dofs[ne];
    double ge[ne];
    std::vector<double> gt(n);
    double E = P.gradient(x.data(), g.data()), rf_prev = std::numeric_limits<double>::infinity();
    ++st.energy_evaluations;
    for (int outer = 0;; ++outer) {
      double rf, rc;
      const bool force_ok = detail::record_and_test(st, g, fx, E, opt, rf, rc);
      // an element outside R that softens makes the outer iteration crawl (its model is the elastic one):
      // where the force has not dropped tenfold, look, and hand back for growth at once
      if (!force_ok && outer >= 2 && rf > 0.1 * rf_prev && find_outside_softening(P, x)) break;
      rf_prev = rf;
      // at a small enough force, only stability is left to check: R's condensed tangent (that outside R
      // is the reference, positive definite)
      if (force_ok && !failed_in_jump_ && region_stable(P, x)) {
        st.converged = true;
        break;
      }
      if (outer >= o_.max_outer) {
        st.message = "condensed Newton reached the iteration limit";
        break;
      }
      // r = gradient of Pi_X: the full gradient (or the predictor's linearised one) less that of R's elements
      if (pending_) {
        r = pending_r_;
        pending_ = false;
      } else {
        for (std::size_t i = 0; i < n; ++i) r[static_cast<Eigen::Index>(i)] = fx.fixed[i] ? 0.0 : g[i];
      }
      for (int e : elems_) {
        P.element_gradient(static_cast<std::size_t>(e), x.data(), ge);
        P.element_dofs(static_cast<std::size_t>(e), dofs);
        for (int a = 0; a < ne; ++a)
          if (!fx.fixed[static_cast<std::size_t>(dofs[a])]) r[dofs[a]] -= ge[a];
      }
      const double scale = std::max({rc, opt.force_scale, std::numeric_limits<double>::min()});
      const Eigen::VectorXd ghat = condensed_gradient(r);
      Eigen::VectorXd d = Eigen::VectorXd::Zero(m);
      bool stable = true;
      int inner_it = 0;
      if (m > 0) {
        const auto td = std::chrono::steady_clock::now();
        const bool ok = minimize_inner(P, x, ghat, 0.3 * opt.force_tolerance * scale, d, stable, inner_it);
        t_dense_ += detail::seconds_since(td);
        inner_ += inner_it;
        st.iterations += inner_it;
        if (!ok) {
          st.message = "condensed Newton: the region's problem did not converge";
          break;
        }
      }
      if (!failed_in_jump_ && force_ok && stable && (m == 0 || d.lpNorm<Eigen::Infinity>() == 0.0)) {
        st.converged = true;
        break;
      }
      ++outer_;
      ++st.iterations;
      const Eigen::VectorXd step = outer_step(r, d);
      // the model is exact up to the nonlinearity outside R: take the step, backtracking only when the
      // energy rises beyond round-off
      double alpha = 1.0, Et = E;
      bool accepted = false;
      for (int bt = 0; bt < 20; ++bt) {
        for (std::size_t i = 0; i < n; ++i) trial[i] = x[i] + alpha * step[static_cast<Eigen::Index>(i)];
        Et = P.gradient(trial.data(), gt.data());
        ++st.energy_evaluations;
        if (std::isfinite(Et) && Et <= E + 1e-12 * std::fabs(E)) {
          accepted = true;
          break;
        }
        alpha *= 0.5;
      }
      if (debug) {
        double pred = 0.0;
        for (std::size_t i = 0; i < n; ++i)
          pred += 0.5 * r[static_cast<Eigen::Index>(i)] * step[static_cast<Eigen::Index>(i)];
        std::fprintf(stderr,
                     "condensed it %d E %.15e res %.3e reac %.3e inner %d stable %d alpha %.3g  |step| %.3e  r.step/2 "
                     "%.3e  dE %.3e\n",
                     outer, E, rf, rc, inner_it, stable, alpha, step.lpNorm<Eigen::Infinity>(), pred, Et - E);
      }
      if (!accepted) {
        st.message = "condensed Newton: no energy decrease along the step";
        break;
      }
      x.swap(trial);
      g.swap(gt);
      E = Et;
      if (failed_in_jump_) {
        st.stopped_at_failure = true;
        st.message = "an interface fails in an unstable jump (the jump was not followed to its end)";
        break;
      }
    }
    // R must hold every element that left its linear behaviour
    if (outside_.empty()) find_outside_softening(P, x);
    if (!outside_.empty()) {
      st.converged = false;
      st.message =
          "the condensed region is too small (" + std::to_string(outside_.size()) + " elements outside it soften)";
    }
    // the gradient at the final x, for the caller's reaction (cached_gradient)
    x_last_ = x;
    g_last_.swap(g);
    st.seconds = detail::seconds_since(t0);
    return st;
  }

  /// Copies into g the gradient at x when x is the state the last solve ended at (under the history of
  /// that solve; committing the history at x does not change it). False otherwise.
  bool cached_gradient(const std::vector<double>& x, std::vector<double>& g) const {
    if (x.size() != x_last_.size() || x != x_last_) return false;
    g = g_last_;
    return true;
  }

 private:
  /// R's elements (every DOF in R or fixed, at least one in R) and the mask of the elements inside R.
  template <RegionProblem Problem>
  void find_region_elements(const Problem& P, const FixedDofs& fx) {
    constexpr int ne = Problem::element_size;
    elems_.clear();
    in_region_elem_.assign(P.num_elements(), 0);
    int dofs[ne];
    for (std::size_t e = 0; e < P.num_elements(); ++e) {
      P.element_dofs(e, dofs);
      bool all = true, any = false;
      for (int d : dofs) {
        const bool r = pos_[static_cast<std::size_t>(d)] >= 0;
        any = any || r;
        all = all && (r || fx.fixed[static_cast<std::size_t>(d)]);
      }
      // (an element with no free DOF cannot move: it is never "outside")
      if (all) in_region_elem_[e] = 1;
      if (all && any) elems_.push_back(static_cast<int>(e));
    }
  }

  /// Whether a region of m DOFs is solved sparse (RegionSolver). automatic: once the operations of a
  /// dense factorisation exceed those of a sparse one, weighted, or m exceeds the dense region's largest
  /// size; it stays sparse then, since the region only grows.
  bool use_sparse(std::size_t m) const {
    if (o_.region_solver != RegionSolver::automatic) return o_.region_solver == RegionSolver::sparse;
    if (sparse_ || m > o_.max_region) return true;
    if (reference_flops_ <= 0.0) return false;
    const double md = static_cast<double>(m);
    return md * md * md / 3.0 > o_.sparse_operation_cost * reference_flops_;
  }

  /// The dense region: S = (W^T W)^-1 and M0 = S - A_R as |R| x |R| matrices.
  template <RegionProblem Problem>
  bool set_dense_region(const Problem& P) {
    sparse_ = false;
    const auto m = static_cast<Eigen::Index>(dofs_.size());
    W_ = chol_.forward_columns(dofs_);
    S_.resize(m, m);
    if (m > 0) {
      Eigen::MatrixXd G(m, m);
      G.setZero();
      G.selfadjointView<Eigen::Lower>().rankUpdate(W_.values.transpose());  // W^T W (lower half)
      Eigen::LLT<Eigen::MatrixXd> llt(G);
      if (llt.info() != Eigen::Success) return false;
      S_ = llt.solve(Eigen::MatrixXd::Identity(m, m));
      S_ = (0.5 * (S_ + S_.transpose())).eval();
    }
    M0_ = S_;
    // less the reference blocks of R's elements, as A holds them (at rest, fresh history)
    double h[Problem::element_size * Problem::element_size];
    for (int e : elems_) {
      P.initial_element_hessian(static_cast<std::size_t>(e), h);
      scatter_to_region(P, e, h, -1.0, M0_);
    }
    local_diag0_ = local_reference_diagonal(P);
    return true;
  }

  /// The sparse region: the reference with R's rows and columns replaced by the identity (A_OO, O: the
  /// free DOFs outside R) factorised, and the reference less R's element blocks (A - A_R) whose R rows
  /// take R's exact elements in each Hessian.
  template <RegionProblem Problem>
  bool set_sparse_region(const Problem& P) {
    sparse_ = true;
    W_ = {};
    S_.resize(0, 0);
    M0_.resize(0, 0);
    H_.resize(0, 0);
    constexpr int ne = Problem::element_size;
    const double* ref = ws_.K.valuePtr();
    const auto nnz = static_cast<std::size_t>(ws_.K.nonZeros());
    oo_values_.assign(ref, ref + nnz);
    for (int c = 0; c < ws_.K.outerSize(); ++c)
      for (int p = ws_.K.outerIndexPtr()[c]; p < ws_.K.outerIndexPtr()[c + 1]; ++p) {
        const int r = ws_.K.innerIndexPtr()[p];
        if (pos_[static_cast<std::size_t>(r)] >= 0 || pos_[static_cast<std::size_t>(c)] >= 0)
          oo_values_[static_cast<std::size_t>(p)] = r == c ? 1.0 : 0.0;
      }
    const auto tf = std::chrono::steady_clock::now();
    if (!oo_chol_.factorize(matrix_with(oo_values_.data()))) return false;
    t_sparse_factor_ += detail::seconds_since(tf);
    ++sparse_factorizations_;
    // each element's 36 (ne^2) positions in K's values (-1 off the free block)
    slots_.assign(elems_.size() * ne * ne, -1);
    int dofs[ne];
    for (std::size_t k = 0; k < elems_.size(); ++k) {
      P.element_dofs(static_cast<std::size_t>(elems_[k]), dofs);
      for (int a = 0; a < ne; ++a)
        for (int b = 0; b < ne; ++b)
          if (pos_[static_cast<std::size_t>(dofs[a])] >= 0 && pos_[static_cast<std::size_t>(dofs[b])] >= 0)
            slots_[(k * ne + static_cast<std::size_t>(a)) * ne + static_cast<std::size_t>(b)] =
                value_slot(dofs[a], dofs[b]);
    }
    base_values_.assign(ref, ref + nnz);
    double h[ne * ne];
    for (std::size_t k = 0; k < elems_.size(); ++k) {
      P.initial_element_hessian(static_cast<std::size_t>(elems_[k]), h);
      add_element_values(k, ne, h, -1.0, base_values_);
    }
    // diag(A_RR - A_R), read from A - A_R
    local_diag0_.resize(static_cast<Eigen::Index>(dofs_.size()));
    for (std::size_t j = 0; j < dofs_.size(); ++j)
      local_diag0_[static_cast<Eigen::Index>(j)] =
          base_values_[static_cast<std::size_t>(ws_.diag_slots[static_cast<std::size_t>(dofs_[j])])];
    return true;
  }

  /// The position of entry (row, col) in ws_.K's values (it must be in the pattern).
  int value_slot(int row, int col) const {
    const int* inner = ws_.K.innerIndexPtr();
    const int b = ws_.K.outerIndexPtr()[col], e = ws_.K.outerIndexPtr()[col + 1];
    const int* it = std::lower_bound(inner + b, inner + e, row);
    if (it == inner + e || *it != row)
      throw std::logic_error("condensed region: an element entry is not in the pattern");
    return static_cast<int>(it - inner);
  }

  /// values += sign * the block h of R's k-th element on its free-free entries.
  void add_element_values(std::size_t k, int ne, const double* h, double sign, std::vector<double>& values) const {
    const int* sl = slots_.data() + k * static_cast<std::size_t>(ne * ne);
    for (int i = 0; i < ne * ne; ++i)
      if (sl[i] >= 0) values[static_cast<std::size_t>(sl[i])] += sign * h[i];
  }

  /// ws_.K's pattern with other values.
  Eigen::Map<const Eigen::SparseMatrix<double>> matrix_with(const double* values) const {
    return {ws_.K.rows(), ws_.K.cols(), ws_.K.nonZeros(), ws_.K.outerIndexPtr(), ws_.K.innerIndexPtr(), values};
  }

  /// diag(A_RR - A_R): the diagonal of the region's own stiffness without its elements, the scale of the
  /// shifts (the same in both region solvers, so that they take the same steps).
  template <RegionProblem Problem>
  Eigen::VectorXd local_reference_diagonal(const Problem& P) const {
    Eigen::VectorXd diag(static_cast<Eigen::Index>(dofs_.size()));
    for (std::size_t j = 0; j < dofs_.size(); ++j)
      diag[static_cast<Eigen::Index>(j)] = ws_.K.valuePtr()[ws_.diag_slots[static_cast<std::size_t>(dofs_[j])]];
    constexpr int ne = Problem::element_size;
    double h[ne * ne];
    int dofs[ne];
    for (int e : elems_) {
      P.initial_element_hessian(static_cast<std::size_t>(e), h);
      P.element_dofs(static_cast<std::size_t>(e), dofs);
      for (int a = 0; a < ne; ++a)
        if (const int ia = pos_[static_cast<std::size_t>(dofs[a])]; ia >= 0) diag[ia] -= h[ne * a + a];
    }
    return diag;
  }

  // ---- the region's linear algebra, dense or sparse ----

  Eigen::VectorXd embed(const Eigen::VectorXd& v) const {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(ws_.K.rows());
    for (std::size_t j = 0; j < dofs_.size(); ++j) u[dofs_[j]] = v[static_cast<Eigen::Index>(j)];
    return u;
  }
  Eigen::VectorXd restrict_to_region(const Eigen::VectorXd& u) const {
    Eigen::VectorXd v(static_cast<Eigen::Index>(dofs_.size()));
    for (std::size_t j = 0; j < dofs_.size(); ++j) v[static_cast<Eigen::Index>(j)] = u[dofs_[j]];
    return v;
  }
  /// u with its entries on R and on the fixed DOFs set to zero (the free DOFs outside R).
  void keep_outside(Eigen::VectorXd& u) const {
    for (Eigen::Index i = 0; i < u.size(); ++i)
      if (pos_[static_cast<std::size_t>(i)] >= 0 || ws_.fixed[static_cast<std::size_t>(i)]) u[i] = 0.0;
  }

  /// The Schur complement onto R of the matrix with K's pattern and these values (equal to the reference
  /// off R x R), times v: K_RR v - A_RO A_OO^-1 A_OR v.
  Eigen::VectorXd schur_times(const double* values, const Eigen::VectorXd& v) const {
    const auto K = matrix_with(values);
    Eigen::VectorXd t = K * embed(v);
    Eigen::VectorXd out = restrict_to_region(t);
    keep_outside(t);
    const Eigen::VectorXd w = oo_chol_.solve(t);
    out -= restrict_to_region(ws_.K * w);
    return out;
  }

  /// (S - A_R) v.
  Eigen::VectorXd m0_times(const Eigen::VectorXd& v) const {
    return sparse_ ? schur_times(base_values_.data(), v) : Eigen::VectorXd(M0_ * v);
  }

  /// Assembles the Hessian of the region's model at xw (with R's exact elements at xw).
  template <RegionProblem Problem>
  void assemble_hessian(const Problem& P, const std::vector<double>& xw) {
    constexpr int ne = Problem::element_size;
    double he[ne * ne];
    if (!sparse_) {
      H_ = M0_;
      for (int k : elems_) {
        P.element_hessian(static_cast<std::size_t>(k), xw.data(), he);
        scatter_to_region(P, k, he, 1.0, H_);
      }
      local_diag_ = local_diag0_ + H_.diagonal() - M0_.diagonal();
      return;
    }
    hess_values_ = base_values_;
    for (std::size_t k = 0; k < elems_.size(); ++k) {
      P.element_hessian(static_cast<std::size_t>(elems_[k]), xw.data(), he);
      add_element_values(k, ne, he, 1.0, hess_values_);
    }
    local_diag_ = local_diag0_;
    for (std::size_t j = 0; j < dofs_.size(); ++j) {
      const auto s = static_cast<std::size_t>(ws_.diag_slots[static_cast<std::size_t>(dofs_[j])]);
      local_diag_[static_cast<Eigen::Index>(j)] += hess_values_[s] - base_values_[s];
    }
  }

  /// Factorises the assembled Hessian plus mu I; true when that is positive definite.
  bool factor_hessian(double mu) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!sparse_) {
      if (mu == 0.0) {
        llt_.compute(H_);
      } else {
        Hs_ = H_;
        Hs_.diagonal().array() += mu;
        llt_.compute(Hs_);
      }
      t_llt_ += detail::seconds_since(t0);
      ++dense_factorizations_;
      return llt_.info() == Eigen::Success;
    }
    shifted_values_ = hess_values_;
    if (mu != 0.0)
      for (int d : dofs_) shifted_values_[static_cast<std::size_t>(ws_.diag_slots[static_cast<std::size_t>(d)])] += mu;
    const bool ok = hess_chol_.factorize(matrix_with(shifted_values_.data()));
    t_sparse_factor_ += detail::seconds_since(t0);
    ++sparse_factorizations_;
    return ok;
  }

  /// (Hessian + mu I)^-1 v with the last successful factor_hessian.
  Eigen::VectorXd solve_hessian(const Eigen::VectorXd& v) const {
    if (!sparse_) return llt_.solve(v);
    return restrict_to_region(hess_chol_.solve(embed(v)));
  }

  /// The assembled Hessian times v.
  Eigen::VectorXd hessian_times(const Eigen::VectorXd& v) const {
    return sparse_ ? schur_times(hess_values_.data(), v) : Eigen::VectorXd(H_ * v);
  }

  /// The condensed gradient g^ = S (A^-1 r)_R = r_R - A_RO A_OO^-1 r_O of Pi_X's gradient r (dense: from
  /// y = L^-1 P r, kept for outer_step).
  Eigen::VectorXd condensed_gradient(const Eigen::VectorXd& r) {
    if (!sparse_) {
      const auto ts = std::chrono::steady_clock::now();
      y_ = chol_.forward(r);
      t_subst_ += detail::seconds_since(ts);
      if (dofs_.empty()) return {};
      vR_ = W_.values.transpose() * y_(W_.rows);
      return S_ * vR_;
    }
    Eigen::VectorXd t = r;
    keep_outside(t);
    const Eigen::VectorXd w = oo_chol_.solve(t);
    return restrict_to_region(r - ws_.K * w);
  }

  /// The outer step s with s_R = d that minimises the quadratic model of Pi_X outside R:
  /// s_O = -A_OO^-1 (r_O + A_OR d) (dense: s = L^-T (-y + W S (d + (A^-1 r)_R)) in factor order).
  Eigen::VectorXd outer_step(const Eigen::VectorXd& r, const Eigen::VectorXd& d) {
    const auto ts = std::chrono::steady_clock::now();
    Eigen::VectorXd step;
    if (!sparse_) {
      Eigen::VectorXd w = -y_;
      if (!dofs_.empty()) w(W_.rows) += W_.values * (S_ * (d + vR_));
      step = chol_.backward(w);
    } else {
      const Eigen::VectorXd u = embed(d);
      Eigen::VectorXd t = r + ws_.K * u;
      keep_outside(t);
      step = -oo_chol_.solve(t) + u;
    }
    t_subst_ += detail::seconds_since(ts);
    return step;
  }

  /// Dense Newton on m(d) (file comment) with R's exact elements; d starts at 0. `stable`: the Hessian at
  /// the final d is positive definite. False when it does not converge.
  template <RegionProblem Problem>
  bool minimize_inner(const Problem& P, const std::vector<double>& x, const Eigen::VectorXd& ghat, double tol,
                      Eigen::VectorXd& d, bool& stable, int& iterations) {
    constexpr int ne = Problem::element_size;
    const auto m = static_cast<Eigen::Index>(dofs_.size());
    xw_ = x;
    xbase_ = x;
    int dofs[ne];
    double ge[ne];
    // energy of R's elements at x + d (xw_ holds x + d)
    auto region_energy = [&](Eigen::VectorXd* grad) {
      double e = 0.0;
      for (int k : elems_) {
        e += P.element_gradient(static_cast<std::size_t>(k), xw_.data(), ge);
        if (!grad) continue;
        P.element_dofs(static_cast<std::size_t>(k), dofs);
        for (int a = 0; a < ne; ++a) {
          const int ia = pos_[static_cast<std::size_t>(dofs[a])];
          if (ia >= 0) (*grad)[ia] += ge[a];
        }
      }
      return e;
    };
    auto set_point = [&](const Eigen::VectorXd& dd) {
      for (Eigen::Index j = 0; j < m; ++j)
        xw_[static_cast<std::size_t>(dofs_[static_cast<std::size_t>(j)])] =
            x[static_cast<std::size_t>(dofs_[static_cast<std::size_t>(j)])] + dd[j];
    };
    // model value and gradient at d
    auto model = [&](const Eigen::VectorXd& dd, Eigen::VectorXd* grad) {
      set_point(dd);
      const Eigen::VectorXd Md = m0_times(dd);
      if (grad) *grad = ghat + Md;
      return ghat.dot(dd) + 0.5 * dd.dot(Md) + region_energy(grad);
    };
    const double e0 = region_energy(nullptr);  // at d = 0 (xw_ = x)
    Eigen::VectorXd grad(m), gt(m), p(m), dt(m);
    double f = model(d, &grad) - e0;
    iterations = 0;
    for (;;) {
      // Hessian at d
      set_point(d);
      assemble_hessian(P, xw_);
      stable = factor_hessian(0.0);
      const double gmax = grad.lpNorm<Eigen::Infinity>();
      if (debug_inner_)
        std::fprintf(stderr, "  inner %d f %.15e |g| %.3e tol %.3e stable %d\n", iterations, f, gmax, tol, stable);
      if (stable && gmax <= tol) return true;
      if (iterations >= o_.max_inner) return false;
      ++iterations;
      if (stable) {
        p = -solve_hessian(grad);
      } else {
        went_unstable_ = true;
        // indefinite: the factorisation of H + mu I (mu from the last one that worked, growing until it is
        // positive definite) gives by inverse iteration a direction of negative curvature, followed by an
        // expanding line search (both signs: a joint at its threshold is a kink), else a shifted Newton step.
        // The curvature step is taken only when it gains at least a thousandth of the shifted step's
        // first-order decrease: next to a kink (a joint just past its threshold, stiff on its unloading
        // side) the negative curvature reaches only a sliver of the displacement scale, and steps along it
        // would creep while the gradient stays.
        const double mean_diag = std::max(local_diag_.cwiseAbs().mean(), std::numeric_limits<double>::min());
        if (!bracket_shift(mean_diag)) return false;
        p = -solve_hessian(grad);
        const double shifted_gain = -grad.dot(p);
        Eigen::VectorXd z(m);
        for (Eigen::Index i = 0; i < m; ++i) z[i] = std::sin(12.9898 * static_cast<double>(i + 1));
        for (int it = 0; it < 6; ++it) {
          z = solve_hessian(z);
          z /= z.lpNorm<Eigen::Infinity>();
        }
        const double curv = z.dot(hessian_times(z));
        if (curv < 0.0 && curvature_step(model, z, curv, 1e-3 * shifted_gain, d, grad, f, e0)) continue;
        if (gmax <= 3.0 * tol) {
          // no descent along the negative curvature next to an equilibrium: a joint sits at its damage
          // threshold, a kink of the incremental potential whose unloading side is stiff: a minimum
          stable = true;
          return true;
        }
      }
      const double slope = grad.dot(p);
      if (!(slope < 0.0)) return gmax <= tol;  // round-off: nothing left to gain
      double alpha = 1.0;
      bool accepted = false;
      for (int bt = 0; bt < 50; ++bt) {
        dt = d + alpha * p;
        const double ft = model(dt, &gt) - e0;
        if (std::isfinite(ft) && ft <= f + 1e-4 * alpha * slope) {
          d = dt;
          grad = gt;
          f = ft;
          accepted = true;
          break;
        }
        // below the model's round-off the Armijo test sees noise: accept a smaller gradient
        if (-alpha * slope < 1e-13 * (std::fabs(f) + std::fabs(e0)) && gt.lpNorm<Eigen::Infinity>() < gmax) {
          d = dt;
          grad = gt;
          f = ft;
          accepted = true;
          break;
        }
        alpha *= 0.5;
      }
      if (!accepted) return gmax <= 10.0 * tol && stable;
      // in an unstable jump (the Hessian was indefinite in this solve), where the caller only asks whether
      // an interface fails: it has, along a path of falling energy from the last equilibrium
      if (stop_at_failure_ && went_unstable_ && region_failed(P, d)) {
        failed_in_jump_ = true;
        return true;
      }
    }
  }

  /// Factorises H + mu I for the smallest mu that makes it positive definite, to a factor 1.2 (bracketed
  /// from the last mu that worked), so that inverse iteration with the factor finds the most negative
  /// eigenvector fast. False when no shift works.
  bool bracket_shift(double mean_diag) {
    double lo = 0.0, mu = std::max(last_mu_, 1e-8 * mean_diag);
    int attempt = 0;
    if (factor_hessian(mu)) {
      // from above: down until it fails (lo), so that the bracket is tight
      for (lo = mu / 4.0; attempt < 60 && factor_hessian(lo); ++attempt) {
        mu = lo;
        lo /= 4.0;
      }
    } else {
      for (lo = mu, mu *= 4.0; attempt < 60 && !factor_hessian(mu); ++attempt) {
        lo = mu;
        mu *= 4.0;
      }
    }
    if (attempt == 60) return false;
    while (mu > 1.2 * lo) {
      const double mid = std::sqrt(lo * mu);
      if (factor_hessian(mid))
        mu = mid;
      else
        lo = mid;
    }
    if (!factor_hessian(mu)) return false;
    last_mu_ = mu;
    return true;
  }

  /// M += sign * the element block h (row-major) of element e, on R's DOFs.
  template <RegionProblem Problem>
  void scatter_to_region(const Problem& P, int e, const double* h, double sign, Eigen::MatrixXd& M) const {
    constexpr int ne = Problem::element_size;
    int dofs[ne];
    P.element_dofs(static_cast<std::size_t>(e), dofs);
    for (int a = 0; a < ne; ++a) {
      const int ia = pos_[static_cast<std::size_t>(dofs[a])];
      if (ia < 0) continue;
      for (int b = 0; b < ne; ++b) {
        const int ib = pos_[static_cast<std::size_t>(dofs[b])];
        if (ib >= 0) M(ia, ib) += sign * h[ne * a + b];
      }
    }
  }

  /// True when the condensed tangent S - A_R + K_R(x) is positive definite.
  template <RegionProblem Problem>
  bool region_stable(const Problem& P, const std::vector<double>& x) {
    if (dofs_.empty()) return true;
    assemble_hessian(P, x);
    return factor_hessian(0.0);
  }

  /// Fills outside_ with the elements outside R that soften at x; true when there are any.
  template <RegionProblem Problem>
  bool find_outside_softening(const Problem& P, const std::vector<double>& x) {
    const auto tc = std::chrono::steady_clock::now();
    const std::vector<double> soft = P.element_softening(x.data());
    outside_.clear();
    for (std::size_t e = 0; e < soft.size(); ++e)
      if (!in_region_elem_[e] && soft[e] > o_.softening_threshold) outside_.push_back(static_cast<int>(e));
    t_check_ += detail::seconds_since(tc);
    return !outside_.empty();
  }

  /// True when an element of R fails completely at x + d.
  template <RegionProblem Problem>
  bool region_failed(const Problem& P, const Eigen::VectorXd& d) {
    const auto m = static_cast<Eigen::Index>(dofs_.size());
    for (Eigen::Index j = 0; j < m; ++j) {
      const auto i = static_cast<std::size_t>(dofs_[static_cast<std::size_t>(j)]);
      xw_[i] = xbase_[i] + d[j];
    }
    for (int k : elems_)
      if (P.element_progress(static_cast<std::size_t>(k), xw_.data()) >= 1.0) return true;
    return false;
  }

  /// A step of d along the negative curvature direction z (core::negative_curvature_search on the model);
  /// true (and d moved) when the model decreased by at least min_gain.
  template <class Model>
  bool curvature_step(Model& model, const Eigen::VectorXd& z, double curv, double min_gain, Eigen::VectorXd& d,
                      Eigen::VectorXd& grad, double& f, double e0) {
    const double gz = grad.dot(z);
    Eigen::VectorXd dt;
    const auto step = negative_curvature_search(
        [&](double t) {
          dt = d + t * z;
          return model(dt, nullptr) - e0;
        },
        f, gz, curv, 1e-3 * std::sqrt(std::max(std::fabs(f), 1e-300) / -curv));
    if (debug_inner_)
      std::fprintf(stderr, "   curvature step: gz %.3e curv %.3e |z| %.3e t %.3e df %.3e\n", gz, curv, z.norm(), step.t,
                   step.energy - f);
    if (step.t == 0.0 || !(f - step.energy >= min_gain)) return false;
    d += step.t * z;
    f = model(d, &grad) - e0;
    return true;
  }

  template <RegionProblem Problem>
  void build_adjacency(const Problem& P) {
    if (!dof_elem_offset_.empty()) return;
    constexpr int ne = Problem::element_size;
    const std::size_t n = P.size();
    dof_elem_offset_.assign(n + 1, 0);
    int dofs[ne];
    for (std::size_t e = 0; e < P.num_elements(); ++e) {
      P.element_dofs(e, dofs);
      for (int d : dofs) ++dof_elem_offset_[static_cast<std::size_t>(d) + 1];
    }
    for (std::size_t i = 0; i < n; ++i) dof_elem_offset_[i + 1] += dof_elem_offset_[i];
    dof_elem_.assign(static_cast<std::size_t>(dof_elem_offset_[n]), 0);
    std::vector<int> fill(dof_elem_offset_.begin(), dof_elem_offset_.end() - 1);
    for (std::size_t e = 0; e < P.num_elements(); ++e) {
      P.element_dofs(e, dofs);
      for (int d : dofs) dof_elem_[static_cast<std::size_t>(fill[static_cast<std::size_t>(d)]++)] = static_cast<int>(e);
    }
  }

  CondensedOptions o_;
  BlockCholesky chol_;
  bool ready_ = false, factorised_ = false;
  NewtonWorkspace ws_;                    ///< ws_.K: the reference, fixed rows and columns of the identity
  Eigen::SparseMatrix<double> coupling_;  ///< the reference's entries A_fc (free rows, fixed columns)
  std::vector<int> dofs_;                 ///< R, ascending
  std::vector<int> pos_;                  ///< DOF -> position in R (-1 outside)
  std::vector<int> elems_;                ///< R's elements
  std::vector<std::uint8_t> in_region_elem_;
  BlockCholesky::Columns W_;  ///< L^-1 P U_R on the factor rows R reaches
  Eigen::MatrixXd S_;         ///< the reference condensed onto R, (W^T W)^-1
  Eigen::MatrixXd M0_;
  std::vector<double> xw_, xbase_, x_last_, g_last_;
  Eigen::VectorXd pending_r_;
  bool pending_ = false;  ///< the next solve starts from the predictor's linearised gradient
  Eigen::MatrixXd Hs_;
  double last_mu_ = 0.0;
  bool debug_inner_ = tracing(TraceTopic::inner);
  bool stop_at_failure_ = false, went_unstable_ = false, failed_in_jump_ = false;
  std::vector<int> outside_;
  std::vector<int> dof_elem_offset_, dof_elem_;
  long long factorizations_ = 0, outer_ = 0, inner_ = 0;
  double t_factor_ = 0.0, t_dense_ = 0.0, t_subst_ = 0.0, t_check_ = 0.0;
  double reference_flops_ = 0.0;  ///< operations of the reference's factorisation without a trailing block
  // the region's factorisations (the region trace)
  double t_llt_ = 0.0, t_sparse_factor_ = 0.0;
  long long dense_factorizations_ = 0, sparse_factorizations_ = 0;
  bool sparse_ = false;
  Eigen::MatrixXd H_;  ///< dense: the Hessian of the region's model, assembled at a point
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd y_, vR_;  ///< dense: L^-1 P r and (A^-1 r)_R of the outer iteration
  // sparse: A_OO's factor and values, (A - A_R)'s values, the Hessian's values at a point and shifted,
  // its factor, each element's value slots
  SparseCholesky oo_chol_, hess_chol_;
  std::vector<double> oo_values_, base_values_, hess_values_, shifted_values_;
  std::vector<int> slots_;
  Eigen::VectorXd local_diag0_, local_diag_;  ///< diag(A_RR - A_R), and with R's elements at a point
  bool at_size_limit_ = false;
};

}  // namespace toughness::core
