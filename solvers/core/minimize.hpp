#pragma once
// Gradient-based minimisers of a smooth energy with prescribed (fixed) degrees of freedom: Newton with a
// backtracking line search and a shifted-Hessian safeguard here, FIRE 2.0 in fire.hpp. Both talk to a
// Problem:
//   std::size_t size() const;
//   double energy(const double* x) const;
//   double gradient(const double* x, double* g) const;          // returns the energy
//   Eigen::SparseMatrix<double> hessian(const double* x) const; // fixed pattern
//   void hessian_values(const double* x, Eigen::SparseMatrix<double>& K, bool secant) const;
//                                           // secant: a positive semi-definite stand-in where it softens
// Options, statistics and the convergence test are in minimize_common.hpp.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "core/minimize_common.hpp"
#include "core/sparse_cholesky.hpp"
#include "core/trace.hpp"

namespace toughness::core {

/// Factorisation and matrix storage that Newton keeps between calls on one problem (a load ramp calls
/// it at every step): the fill-reducing analysis runs once.
struct NewtonWorkspace {
  SparseCholesky chol;
  Eigen::SparseMatrix<double> K;
  std::vector<int> fixed_slots, diag_slots;
  std::vector<std::uint8_t> fixed;  ///< the mask the slots were made for
  double last_mu = 0.0;
  CholeskyBackend backend = CholeskyBackend::automatic;
  explicit NewtonWorkspace(CholeskyBackend b = CholeskyBackend::automatic) : chol(b), backend(b) {}
};

/// prepare() from the Hessian's pattern K (values left to the caller).
inline void prepare_pattern(NewtonWorkspace& ws, Eigen::SparseMatrix<double> K, const FixedDofs& fx) {
  const std::size_t n = fx.fixed.size();
  ws.K = std::move(K);
  ws.fixed = fx.fixed;
  ws.fixed_slots.clear();
  ws.diag_slots.assign(n, -1);
  for (int c = 0; c < ws.K.outerSize(); ++c)
    for (int p = ws.K.outerIndexPtr()[c]; p < ws.K.outerIndexPtr()[c + 1]; ++p) {
      const int r = ws.K.innerIndexPtr()[p];
      if (fx.fixed[static_cast<std::size_t>(r)] || fx.fixed[static_cast<std::size_t>(c)]) ws.fixed_slots.push_back(p);
      if (r == c) ws.diag_slots[static_cast<std::size_t>(c)] = p;
    }
}

/// Sets up ws for P with the fixed DOFs fx (pattern, fixed and diagonal slots); a no-op when it already is.
template <class Problem>
void prepare(NewtonWorkspace& ws, const Problem& P, const FixedDofs& fx, const std::vector<double>& x) {
  const std::size_t n = P.size();
  if (ws.K.rows() == static_cast<Eigen::Index>(n) && ws.fixed == fx.fixed) return;
  prepare_pattern(ws, P.hessian(x.data()), fx);
}

/// Replaces the fixed rows and columns of ws.K by those of the identity (the free block is untouched).
inline void constrain(NewtonWorkspace& ws, const FixedDofs& fx) {
  double* val = ws.K.valuePtr();
  for (int p : ws.fixed_slots) val[p] = 0.0;
  for (std::size_t i = 0; i < fx.fixed.size(); ++i)
    if (fx.fixed[i]) val[ws.diag_slots[i]] = 1.0;
}

/// Mean |diagonal| over the free DOFs of ws.K (summed over the free DOFs, divided by all): the scale of
/// a Levenberg shift.
inline double mean_free_diagonal(const NewtonWorkspace& ws, const FixedDofs& fx) {
  const double* val = ws.K.valuePtr();
  const std::size_t n = fx.fixed.size();
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (!fx.fixed[i]) mean += std::fabs(val[ws.diag_slots[i]]);
  return std::max(mean / static_cast<double>(n), std::numeric_limits<double>::min());
}

/// Adds delta to the free diagonal of ws.K.
inline void shift_free_diagonal(NewtonWorkspace& ws, const FixedDofs& fx, double delta) {
  double* val = ws.K.valuePtr();
  for (std::size_t i = 0; i < fx.fixed.size(); ++i)
    if (!fx.fixed[i]) val[ws.diag_slots[i]] += delta;
}

/// Linearised (Euler) predictor for a change `dc` of the fixed DOFs from the equilibrium q: the free DOFs
/// move by -K_ff^-1 K_fc dc with the tangent at q (its secant stand-in where softening makes it
/// indefinite). Writes q + dc + that move into x. Returns false when no factorisation succeeded.
template <class Problem>
bool tangent_predictor(const Problem& P, const FixedDofs& fx, const std::vector<double>& q,
                       const std::vector<double>& dc, NewtonWorkspace& ws, std::vector<double>& x) {
  prepare(ws, P, fx, q);
  const std::size_t n = P.size();
  const auto N = static_cast<Eigen::Index>(n);
  Eigen::Map<const Eigen::VectorXd> d(dc.data(), N);
  for (int mode = 0; mode < 2; ++mode) {
    P.hessian_values(q.data(), ws.K, mode == 1);
    Eigen::VectorXd b = -(ws.K * d);
    constrain(ws, fx);
    for (std::size_t i = 0; i < n; ++i)
      if (fx.fixed[i]) b[static_cast<Eigen::Index>(i)] = 0.0;
    if (!ws.chol.factorize(ws.K)) continue;
    const Eigen::VectorXd move = ws.chol.solve(b);
    x.resize(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = q[i] + dc[i] + move[static_cast<Eigen::Index>(i)];
    return true;
  }
  return false;
}

/// Line search along a direction z of negative curvature (curvature = z^T K z < 0, gz = g . z) of an
/// energy phi(t) = E(x + t z), phi(0) = E0: both signs, downhill first, each side expanding while the
/// energy falls (from max(2 |gz| / -curvature, t_floor)) or backtracking until it does. The downhill side
/// is enough when it gave at least what the quadratic model promises at its step. Both signs are tried
/// because an interface sitting at its damage threshold is a kink of the incremental potential: the
/// tangent shows the loading (softening) side, and the downhill side of a small residual may be the
/// unloading one. Returns the signed step t and phi(t); t = 0 when neither side lowered the energy.
struct CurvatureStep {
  double t = 0.0;
  double energy = 0.0;
};
template <class Phi>
CurvatureStep negative_curvature_search(Phi&& phi, double E0, double gz, double curvature, double t_floor) {
  const double downhill = gz > 0.0 ? -1.0 : 1.0;
  CurvatureStep best{0.0, E0};
  for (double sign : {downhill, -downhill}) {
    double alpha = std::max(2.0 * std::fabs(gz) / -curvature, t_floor);
    double side_alpha = 0.0, side_E = E0;
    for (int it = 0; it < 60; ++it) {
      const double Et = phi(sign * alpha);
      if (std::isfinite(Et) && Et < side_E) {
        side_E = Et;
        side_alpha = alpha;
        alpha *= 2.0;
      } else if (side_alpha > 0.0) {
        break;
      } else {
        alpha *= 0.25;
      }
    }
    if (side_alpha > 0.0 && side_E < best.energy) best = {sign * side_alpha, side_E};
    if (best.t != 0.0 && E0 - best.energy >= 0.25 * -curvature * best.t * best.t) break;
  }
  return best;
}

/// What a tangent strategy reports after preparing the linear solve at a point (see FullTangent and
/// LowRankTangent in core/low_rank_tangent.hpp).
struct TangentReport {
  bool ok = false;             ///< solve() is available
  bool indefinite = false;     ///< the free block is not positive definite (or needed a shift)
  bool inertia_known = false;  ///< `indefinite` is exact: a negative eigenvalue, not a failed pivot
  double min_eigenvalue_ratio = std::numeric_limits<double>::quiet_NaN();  ///< where known
  Eigen::VectorXd z;       ///< a direction of negative curvature (empty when none was found)
  double curvature = 0.0;  ///< z^T K z (< 0 when z is given)
  std::string message;
};

/// The classic Newton tangent: assemble and factorise the exact tangent at every iteration. When it is
/// not positive definite (softening), the free block is shifted by mu I (Levenberg-Marquardt; mu starts
/// at a third of the last successful shift and grows 10x per failed factorisation) and a direction of
/// negative curvature is sought by inverse iterations with the shifted factor. A failed pivot cannot
/// tell a negative eigenvalue from a near-singular tangent: inertia_known stays false. For a stability
/// check (check_next()) the next prepare() factorises the unshifted tangent first, so that a success
/// proves it positive definite, and a failure runs the inverse iteration until the curvature settles.
class FullTangent {
 public:
  /// `inverse_iterations`: with the shifted factor, per search for a direction of negative curvature.
  explicit FullTangent(NewtonWorkspace& ws, int inverse_iterations = 3)
      : ws_(ws), inverse_iterations_(inverse_iterations) {}
  /// The next prepare() is a stability check of an accepted state (see the class comment).
  void check_next() { check_ = true; }
  template <class Problem>
  TangentReport prepare(const Problem& P, const FixedDofs& fx, const double* x, MinimizeStats& st) {
    TangentReport rep;
    const std::size_t n = P.size();
    const auto N = static_cast<Eigen::Index>(n);
    Eigen::SparseMatrix<double>& K = ws_.K;
    P.hessian_values(x, K, false);
    constrain(ws_, fx);
    const double mean_diag = mean_free_diagonal(ws_, fx);
    const bool check = check_;
    check_ = false;
    // the exact tangent first, unless the last one needed a shift: then start at a third of that shift
    double mu = !check && ws_.last_mu > 1e-8 * mean_diag ? ws_.last_mu / 3.0 : 0.0;
    if (mu > 0.0) shift_free_diagonal(ws_, fx, mu);
    bool ok = ws_.chol.factorize(K);
    ++st.factorizations;
    if (!ok || mu > 0.0) ++st.shifted;
    double next = mu > 0.0 ? 10.0 * mu : std::max(0.1 * ws_.last_mu, 1e-8 * mean_diag);
    for (int attempt = 0; !ok && attempt < 24; ++attempt) {
      shift_free_diagonal(ws_, fx, next - mu);
      mu = next;
      ok = ws_.chol.factorize(K);
      ++st.factorizations;
      next = 10.0 * mu;
    }
    if (ok) ws_.last_mu = mu;
    rep.ok = ok;
    rep.indefinite = mu > 0.0;
    if (!ok) {
      rep.message = "tangent could not be made positive definite";
      return rep;
    }
    if (mu > 0.0) {
      Eigen::VectorXd z(N);
      for (Eigen::Index i = 0; i < N; ++i)
        z[i] = fx.fixed[static_cast<std::size_t>(i)] ? 0.0 : std::sin(12.9898 * static_cast<double>(i + 1));
      // (a check: until the Rayleigh quotient settles, since a missed negative curvature accepts a saddle)
      const int iterations = check ? 40 : inverse_iterations_;
      double curvature = 0.0;
      for (int it = 0; it < iterations; ++it) {
        z = ws_.chol.solve(z);
        for (Eigen::Index i = 0; i < N; ++i)
          if (fx.fixed[static_cast<std::size_t>(i)]) z[i] = 0.0;
        const double m = z.lpNorm<Eigen::Infinity>();
        if (!(m > 0.0)) break;
        z /= m;
        if (!check && it + 1 < iterations) continue;
        const double c = z.dot(K * z) / z.squaredNorm() - mu;
        const bool settled = it > 0 && std::fabs(c - curvature) <= 1e-3 * std::fabs(c);
        curvature = c;
        if (c < 0.0 && settled) break;
      }
      curvature *= z.squaredNorm();
      if (curvature < 0.0) {
        rep.z = std::move(z);
        rep.curvature = curvature;
      }
    }
    return rep;
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const { return ws_.chol.solve(rhs); }
  static constexpr bool can_reset = false;  ///< nothing to refresh: every iteration factorises
  void reset() {}

 private:
  NewtonWorkspace& ws_;
  int inverse_iterations_;
  bool check_ = false;
};

/// Newton's method on the free DOFs with a tangent strategy T (FullTangent: factorise the exact tangent
/// at every iteration; LowRankTangent: one reference factorisation and a low-rank correction). When the
/// tangent is indefinite and a direction of negative curvature is known, an unstable equilibrium (a
/// saddle, where the force is zero but the energy still falls) is left along that direction by an
/// expanding line search instead of being crept away from. Otherwise a backtracking (Armijo) line search
/// follows the Newton step. With opt.require_stable, a
/// state that meets the force test at a saddle is not accepted: it is left along the negative curvature.
template <class Problem, class Tangent>
MinimizeStats newton_with(const Problem& P, const FixedDofs& fx, std::vector<double>& x, const MinimizeOptions& opt,
                          Tangent& tangent) {
  const auto t0 = std::chrono::steady_clock::now();
  MinimizeStats st;
  const std::size_t n = P.size();
  std::vector<double> g(n), trial(n), gt(n);
  double E = P.gradient(x.data(), g.data());
  ++st.energy_evaluations;
  const auto N = static_cast<Eigen::Index>(n);
  double E_history[3] = {E, E, E};
  std::vector<double> residual_history;
  double E_three_ago = E;
  const bool debug = tracing(TraceTopic::newton);
  bool refreshed = false;  ///< the tangent's reference was renewed once in this solve
  // leaves an unstable state along z (negative_curvature_search); true when it lowered the energy
  auto negative_curvature_step = [&](const Eigen::VectorXd& z, double curvature) {
    double gz = 0.0;
    for (std::size_t i = 0; i < n; ++i) gz += g[i] * z[static_cast<Eigen::Index>(i)];
    const auto step = negative_curvature_search(
        [&](double t) {
          for (std::size_t i = 0; i < n; ++i) trial[i] = x[i] + t * z[static_cast<Eigen::Index>(i)];
          ++st.energy_evaluations;
          return P.energy(trial.data());
        },
        E, gz, curvature, 1e-6 * std::sqrt(2.0 * std::fabs(E) / -curvature));
    if (!(step.t != 0.0 && step.energy < E - 1e-14 * std::fabs(E))) return false;
    for (std::size_t i = 0; i < n; ++i) x[i] += step.t * z[static_cast<Eigen::Index>(i)];
    E = P.gradient(x.data(), g.data());
    ++st.energy_evaluations;
    if (debug) std::fprintf(stderr, "newton it %d negative curvature step, E %.15e\n", st.iterations, E);
    return true;
  };
  for (;;) {
    E_three_ago = E_history[st.iterations % 3];
    E_history[st.iterations % 3] = E;
    double rf, rc;
    bool done = false;
    if (detail::record_and_test(st, g, fx, E, opt, rf, rc)) {
      st.converged = true;
      done = true;
    } else if (st.iterations >= 3 && std::fabs(E_three_ago - E) <= 1e-12 * std::fabs(E) &&
               detail::converged(rf, rc, 10.0 * opt.force_tolerance, opt.force_scale)) {
      // Stagnation at round-off: the energy no longer changes (relative 1e-13 over three iterations) and
      // the force is within 10x the tolerance. Near a mechanism (a fully damaged region) the attainable
      // residual is limited by the conditioning; the state is then an equilibrium to the energy's precision.
      st.converged = true;
      st.message = "converged at round-off (energy stagnated)";
      done = true;
    }
    if (done) {
      if (!opt.require_stable || st.iterations >= opt.max_iterations) break;
      // a zero force is not enough: at a saddle the equilibrium is unstable (under displacement control
      // the system jumps away from it); leave it along the negative curvature and go on (the full
      // tangent pays a factorisation for this check, the low-rank one knows its inertia)
      if constexpr (requires { tangent.check_next(); }) tangent.check_next();
      const TangentReport rep = tangent.prepare(P, fx, x.data(), st);
      st.min_eigenvalue_ratio = rep.min_eigenvalue_ratio;
      if (!rep.ok || !rep.indefinite || rep.z.size() == 0) break;
      ++st.iterations;
      if (!negative_curvature_step(rep.z, rep.curvature)) {
        // the model's negative curvature may come from the changes it neglects: check once with a
        // fresh reference (the exact tangent here) before accepting the state
        if (Tangent::can_reset && !refreshed) {
          tangent.reset();
          refreshed = true;
          continue;
        }
        st.message = "saddle point: no descent along the negative curvature";
        break;
      }
      st.converged = false;
      st.message.clear();
      residual_history.clear();
      continue;
    }
    if (st.iterations >= opt.max_iterations) {
      st.message = "Newton reached the iteration limit";
      break;
    }
    // Stalled: a tenfold drop of the residual is the least Newton should give over six iterations; when it
    // creeps instead (an unstable equilibrium, no solution nearby) give up early so that the caller can
    // cut the load increment.
    residual_history.push_back(rf);
    if (opt.stall_window > 0 && static_cast<int>(residual_history.size()) > opt.stall_window &&
        rf > 0.1 * residual_history[residual_history.size() - 1 - static_cast<std::size_t>(opt.stall_window)]) {
      st.message = "Newton stalled (no tenfold residual drop in " + std::to_string(opt.stall_window) + " iterations)";
      break;
    }
    if (detail::seconds_since(t0) > opt.max_seconds) {
      st.message = "Newton reached the time limit";
      break;
    }
    ++st.iterations;
    const auto tf = std::chrono::steady_clock::now();
    const TangentReport rep = tangent.prepare(P, fx, x.data(), st);
    st.seconds_factorizing += detail::seconds_since(tf);
    st.min_eigenvalue_ratio = rep.min_eigenvalue_ratio;
    if (!rep.ok) {
      st.message = rep.message.empty() ? "tangent could not be made positive definite" : rep.message;
      break;
    }
    if (debug && rep.z.size() > 0)
      std::fprintf(stderr, "newton it %d curvature %.3e ratio %.3e\n", st.iterations, rep.curvature,
                   rep.min_eigenvalue_ratio);
    if (rep.z.size() > 0 && negative_curvature_step(rep.z, rep.curvature)) continue;
    Eigen::VectorXd rhs(N);
    for (std::size_t i = 0; i < n; ++i) rhs[static_cast<Eigen::Index>(i)] = fx.fixed[i] ? 0.0 : -g[i];
    const Eigen::VectorXd p = tangent.solve(rhs);
    double slope = 0.0;
    for (std::size_t i = 0; i < n; ++i) slope += g[i] * p[static_cast<Eigen::Index>(i)];
    if (!(slope < 0.0)) {
      st.message = "Newton direction is not a descent direction";
      break;
    }
    double alpha = 1.0, Et = 0.0;
    bool accepted = false;
    // When the whole step's predicted energy change is below the energy's round-off, the Armijo test
    // only sees noise: the line search then asks for a smaller largest out-of-balance force instead.
    const bool resolvable = -slope > 1e-12 * std::fabs(E);
    for (int bt = 0; bt < 40; ++bt) {
      for (std::size_t i = 0; i < n; ++i) trial[i] = x[i] + alpha * p[static_cast<Eigen::Index>(i)];
      Et = P.gradient(trial.data(), gt.data());
      ++st.energy_evaluations;
      if (resolvable) {
        if (std::isfinite(Et) && Et <= E + 1e-4 * alpha * slope) {
          accepted = true;
          break;
        }
      } else {
        double rft, rct;
        detail::residuals(gt, fx, rft, rct);
        if (std::isfinite(Et) && rft < rf) {
          accepted = true;
          break;
        }
      }
      alpha *= 0.5;
      if (!resolvable && bt >= 4) break;
    }
    if (!accepted) {
      // At round-off level the energy cannot decrease any more; accept the full step if it reduced the
      // residual (the energy test is then meaningless), else stop.
      double rft, rct;
      for (std::size_t i = 0; i < n; ++i) trial[i] = x[i] + p[static_cast<Eigen::Index>(i)];
      Et = P.gradient(trial.data(), gt.data());
      ++st.energy_evaluations;
      detail::residuals(gt, fx, rft, rct);
      if (!(rft < rf) || std::fabs(Et - E) > 1e-12 * std::fabs(E) + 1e-300) {
        st.message = "line search failed";
        break;
      }
    }
    if (debug)
      std::fprintf(stderr, "newton it %d E %.15e res %.3e reac %.3e alpha %.3g indefinite %d\n", st.iterations, Et, rf,
                   rc, alpha, rep.indefinite);
    x.swap(trial);
    g.swap(gt);
    E = Et;
  }
  st.seconds = detail::seconds_since(t0);
  return st;
}

/// Newton with the full tangent factorised at every iteration (FullTangent).
template <class Problem>
MinimizeStats newton(const Problem& P, const FixedDofs& fx, std::vector<double>& x, const MinimizeOptions& opt,
                     NewtonWorkspace* workspace = nullptr) {
  NewtonWorkspace local(opt.cholesky);
  NewtonWorkspace& ws = workspace ? *workspace : local;
  prepare(ws, P, fx, x);
  FullTangent tangent(ws, opt.inverse_iterations);
  return newton_with(P, fx, x, opt, tangent);
}

}  // namespace toughness::core
