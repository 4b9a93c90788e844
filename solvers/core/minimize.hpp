#pragma once
// Gradient-based minimisers of a smooth energy with prescribed (fixed) degrees of freedom: Newton with a
// backtracking line search and a shifted-Hessian safeguard, and FIRE 2.0. Both talk to a Problem:
//   std::size_t size() const;
//   double energy(const double* x) const;
//   double gradient(const double* x, double* g) const;          // returns the energy
//   Eigen::SparseMatrix<double> hessian(const double* x) const; // fixed pattern
//   void hessian_values(const double* x, Eigen::SparseMatrix<double>& K, bool secant) const;
//                                           // secant: a positive semi-definite stand-in where it softens
// Convergence (the same test for every minimiser, so they can be compared at equal accuracy): the largest
// out-of-balance force on a free DOF is at most `force_tolerance` times the largest force on a fixed DOF
// (the reaction), or the energy reached `target_energy` when one is given.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/sparse_cholesky.hpp"

namespace toughness::core {

struct MinimizeOptions {
  double force_tolerance = 1e-8;  ///< relative out-of-balance force, see file comment
  int max_iterations = 100;
  double target_energy = -std::numeric_limits<double>::infinity();  ///< stop once E <= this (benchmarks)
  double max_seconds = std::numeric_limits<double>::infinity();
  CholeskyBackend cholesky = CholeskyBackend::automatic;  ///< Newton only
  /// Newton gives up when the residual has not dropped tenfold over this many iterations (0: never).
  int stall_window = 0;
  /// Floor of the force scale in the convergence test (a load ramp passes its peak reaction, so that the
  /// test stays meaningful when the reaction falls to zero after complete separation).
  double force_scale = 0.0;
};

struct MinimizeStats {
  bool converged = false;
  int iterations = 0;
  int factorizations = 0;
  int shifted = 0;           ///< Newton iterations whose tangent was not positive definite
  long long energy_evaluations = 0;  ///< full-energy (or full-gradient) evaluations
  double energy = 0.0;
  double residual = 0.0;     ///< max |g| over free DOFs
  double reaction = 0.0;     ///< max |g| over fixed DOFs
  double seconds = 0.0;
  double seconds_factorizing = 0.0;
  bool last_tangent_indefinite = false;  ///< Newton: the last factorised tangent needed a shift
  std::string message;
};

/// Which DOFs are fixed (value prescribed in x before the call).
struct FixedDofs {
  std::vector<std::uint8_t> fixed;  ///< size n, 1 where fixed
  static FixedDofs from_list(std::size_t n, const std::vector<int>& dofs) {
    FixedDofs f;
    f.fixed.assign(n, 0);
    for (int d : dofs) f.fixed[static_cast<std::size_t>(d)] = 1;
    return f;
  }
};

namespace detail {

inline void residuals(const std::vector<double>& g, const FixedDofs& fx, double& free_max, double& fixed_max) {
  free_max = 0.0;
  fixed_max = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double a = std::fabs(g[i]);
    if (fx.fixed[i])
      fixed_max = std::max(fixed_max, a);
    else
      free_max = std::max(free_max, a);
  }
}

inline bool converged(double free_max, double fixed_max, double tol, double floor = 0.0) {
  return free_max <= tol * std::max({fixed_max, floor, std::numeric_limits<double>::min()});
}

/// Records energy and residuals in st; true when the options' convergence test is met.
template <class Stats, class Options>
bool record_and_test(Stats& st, const std::vector<double>& g, const FixedDofs& fx, double E, const Options& opt,
                     double& rf, double& rc) {
  residuals(g, fx, rf, rc);
  st.energy = E;
  st.residual = rf;
  st.reaction = rc;
  return converged(rf, rc, opt.force_tolerance, opt.force_scale) || E <= opt.target_energy;
}

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace detail

/// Factorisation and matrix storage that Newton keeps between calls on one problem (a load ramp calls
/// it at every step): the fill-reducing analysis runs once.
/// Inverse iterations with the shifted factor to find a direction of negative curvature.
inline int kInverseIterations = 3;

struct NewtonWorkspace {
  SparseCholesky chol;
  Eigen::SparseMatrix<double> K;
  std::vector<int> fixed_slots, diag_slots;
  std::vector<std::uint8_t> fixed;  ///< the mask the slots were made for
  double last_mu = 0.0;
  explicit NewtonWorkspace(CholeskyBackend b = CholeskyBackend::automatic) : chol(b) {}
};

/// Sets up ws for P with the fixed DOFs fx (pattern, fixed and diagonal slots); a no-op when it already is.
template <class Problem>
void prepare(NewtonWorkspace& ws, const Problem& P, const FixedDofs& fx, const std::vector<double>& x) {
  const std::size_t n = P.size();
  if (ws.K.rows() == static_cast<Eigen::Index>(n) && ws.fixed == fx.fixed) return;
  ws.K = P.hessian(x.data());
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

/// Replaces the fixed rows and columns of ws.K by those of the identity (the free block is untouched).
inline void constrain(NewtonWorkspace& ws, const FixedDofs& fx) {
  double* val = ws.K.valuePtr();
  for (int p : ws.fixed_slots) val[p] = 0.0;
  for (std::size_t i = 0; i < fx.fixed.size(); ++i)
    if (fx.fixed[i]) val[ws.diag_slots[i]] = 1.0;
}

/// Linearised (Euler) predictor for a change `dc` of the fixed DOFs from the equilibrium q: the free DOFs
/// move by -K_ff^-1 K_fc dc with the tangent at q (its secant stand-in where softening makes it
/// indefinite). Writes q + dc + that move into x. Returns false when no factorisation succeeded.
template <class Problem>
bool tangent_predictor(const Problem& P, const FixedDofs& fx, const std::vector<double>& q, const std::vector<double>& dc,
                       NewtonWorkspace& ws, std::vector<double>& x) {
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

/// Newton's method on the free DOFs. Each iteration factorises the tangent with the fixed rows and
/// columns replaced by the identity. When the tangent is not positive definite (softening), the free
/// block is shifted by mu I (Levenberg-Marquardt; mu starts at a tenth of the last successful shift and
/// grows 10x per failed factorisation), and a direction of negative curvature is taken from three
/// inverse iterations with the shifted factor: an unstable equilibrium (a saddle, where the force is zero
/// but the energy still falls) is left along that direction by an expanding line search instead of being
/// crept away from. Otherwise a backtracking (Armijo) line search follows the Newton step.
template <class Problem>
MinimizeStats newton(const Problem& P, const FixedDofs& fx, std::vector<double>& x, const MinimizeOptions& opt,
                     NewtonWorkspace* workspace = nullptr) {
  const auto t0 = std::chrono::steady_clock::now();
  MinimizeStats st;
  const std::size_t n = P.size();
  std::vector<double> g(n), trial(n), gt(n);
  NewtonWorkspace local(opt.cholesky);
  NewtonWorkspace& ws = workspace ? *workspace : local;
  prepare(ws, P, fx, x);
  Eigen::SparseMatrix<double>& K = ws.K;
  SparseCholesky& chol = ws.chol;
  double E = P.gradient(x.data(), g.data());
  ++st.energy_evaluations;
  const auto N = static_cast<Eigen::Index>(n);
  double E_history[3] = {E, E, E};
  std::vector<double> residual_history;
  double E_three_ago = E;
  for (;;) {
    E_three_ago = E_history[st.iterations % 3];
    E_history[st.iterations % 3] = E;
    double rf, rc;
    if (detail::record_and_test(st, g, fx, E, opt, rf, rc)) {
      st.converged = true;
      break;
    }
    // Stagnation at round-off: the energy no longer changes (relative 1e-13 over three iterations) and the
    // force is within 10x the tolerance. Near a mechanism (a fully damaged region) the attainable residual
    // is limited by the conditioning; the state is then an equilibrium to the energy's precision.
    if (st.iterations >= 3 && std::fabs(E_three_ago - E) <= 1e-12 * std::fabs(E) &&
        detail::converged(rf, rc, 10.0 * opt.force_tolerance, opt.force_scale)) {
      st.converged = true;
      st.message = "converged at round-off (energy stagnated)";
      break;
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
    double* val = K.valuePtr();
    P.hessian_values(x.data(), K, false);
    constrain(ws, fx);
    double mean_diag = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      if (!fx.fixed[i]) mean_diag += std::fabs(val[ws.diag_slots[i]]);
    mean_diag = std::max(mean_diag / static_cast<double>(n), std::numeric_limits<double>::min());
    // The exact tangent first, unless the last one needed a shift: then start at a third of that shift
    // (one factorisation instead of a failed one and a shifted one while the tangent stays indefinite).
    double mu = ws.last_mu > 1e-8 * mean_diag ? ws.last_mu / 3.0 : 0.0;
    if (mu > 0.0)
      for (std::size_t i = 0; i < n; ++i)
        if (!fx.fixed[i]) val[ws.diag_slots[i]] += mu;
    bool ok = chol.factorize(K);
    ++st.factorizations;
    if (!ok || mu > 0.0) ++st.shifted;
    double next = mu > 0.0 ? 10.0 * mu : std::max(0.1 * ws.last_mu, 1e-8 * mean_diag);
    for (int attempt = 0; !ok && attempt < 24; ++attempt) {
      for (std::size_t i = 0; i < n; ++i)
        if (!fx.fixed[i]) val[ws.diag_slots[i]] += next - mu;
      mu = next;
      ok = chol.factorize(K);
      ++st.factorizations;
      next = 10.0 * mu;
    }
    if (ok) ws.last_mu = mu;
    st.last_tangent_indefinite = mu > 0.0;
    st.seconds_factorizing += detail::seconds_since(tf);
    if (!ok) {
      st.message = "tangent could not be made positive definite";
      break;
    }
    if (mu > 0.0) {
      // negative curvature: z from inverse iteration with the shifted factor, curvature z^T (K - mu I) z
      Eigen::VectorXd z(N);
      for (Eigen::Index i = 0; i < N; ++i)
        z[i] = fx.fixed[static_cast<std::size_t>(i)] ? 0.0 : std::sin(12.9898 * static_cast<double>(i + 1));
      for (int it = 0; it < kInverseIterations; ++it) {
        z = chol.solve(z);
        for (Eigen::Index i = 0; i < N; ++i)
          if (fx.fixed[static_cast<std::size_t>(i)]) z[i] = 0.0;
        const double m = z.lpNorm<Eigen::Infinity>();
        if (!(m > 0.0)) break;
        z /= m;
      }
      const Eigen::VectorXd Kz = K * z;
      const double curvature = z.dot(Kz) - mu * z.squaredNorm();
      if (std::getenv("TOUGHNESS_DEBUG_NEWTON"))
        std::fprintf(stderr, "newton it %d curvature %.3e zKz %.3e mu|z|^2 %.3e\n", st.iterations, curvature, z.dot(Kz), mu * z.squaredNorm());
      if (curvature < 0.0) {
        double gz = 0.0;
        for (std::size_t i = 0; i < n; ++i) gz += g[i] * z[static_cast<Eigen::Index>(i)];
        const double sign = gz > 0.0 ? -1.0 : 1.0;
        // first trial where the quadratic model's decrease equals the slope term's, then expand/backtrack
        double alpha = std::max(2.0 * std::fabs(gz) / -curvature, 1e-6 * std::sqrt(2.0 * std::fabs(E) / -curvature));
        double best_alpha = 0.0, best_E = E;
        auto try_alpha = [&](double a) {
          for (std::size_t i = 0; i < n; ++i) trial[i] = x[i] + sign * a * z[static_cast<Eigen::Index>(i)];
          const double Et = P.energy(trial.data());
          ++st.energy_evaluations;
          return Et;
        };
        for (int it = 0; it < 60; ++it) {
          const double Et = try_alpha(alpha);
          if (std::isfinite(Et) && Et < best_E) {
            best_E = Et;
            best_alpha = alpha;
            alpha *= 2.0;
          } else if (best_alpha > 0.0) {
            break;
          } else {
            alpha *= 0.25;
          }
        }
        if (best_alpha > 0.0 && best_E < E - 1e-14 * std::fabs(E)) {
          for (std::size_t i = 0; i < n; ++i) x[i] += sign * best_alpha * z[static_cast<Eigen::Index>(i)];
          E = P.gradient(x.data(), g.data());
          ++st.energy_evaluations;
          if (std::getenv("TOUGHNESS_DEBUG_NEWTON"))
            std::fprintf(stderr, "newton it %d negative curvature step, E %.15e\n", st.iterations, E);
          continue;
        }
      }
    }
    Eigen::VectorXd rhs(N);
    for (std::size_t i = 0; i < n; ++i) rhs[static_cast<Eigen::Index>(i)] = fx.fixed[i] ? 0.0 : -g[i];
    const Eigen::VectorXd p = chol.solve(rhs);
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
    if (std::getenv("TOUGHNESS_DEBUG_NEWTON"))
      std::fprintf(stderr, "newton it %d E %.15e res %.3e reac %.3e alpha %.3g mu %.3g shifted %d\n", st.iterations, Et, rf, rc, alpha, mu, st.shifted);
    x.swap(trial);
    g.swap(gt);
    E = Et;
  }
  st.seconds = detail::seconds_since(t0);
  return st;
}

struct FireOptions {
  double dt_start = 0.1, dt_max = 1.0, dt_min = 1e-4;  ///< in units where the mass is the tangent diagonal
  int n_delay = 5;
  double f_inc = 1.1, f_dec = 0.5, alpha_start = 0.1, f_alpha = 0.99;
  int check_every = 10;  ///< convergence is tested every this many steps
};

/// FIRE 2.0 (Guenole et al. 2020, semi-implicit Euler, "half step back" on uphill motion) with a
/// diagonal mass equal to the tangent's diagonal at the start, so that every DOF (translations and
/// rotations, stiff and soft joints) moves on the same time scale. `iterations` counts MD steps.
template <class Problem>
MinimizeStats fire(const Problem& P, const FixedDofs& fx, std::vector<double>& x, const MinimizeOptions& opt,
                   const FireOptions& fo = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  MinimizeStats st;
  const std::size_t n = P.size();
  std::vector<double> g(n), v(n, 0.0), inv_sqrt_m(n, 0.0);
  {
    const Eigen::SparseMatrix<double> K = P.hessian(x.data());
    const Eigen::VectorXd d = K.diagonal();
    double mean = 0.0;
    for (std::size_t i = 0; i < n; ++i) mean += std::fabs(d[static_cast<Eigen::Index>(i)]);
    mean /= static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double m = std::max(std::fabs(d[static_cast<Eigen::Index>(i)]), 1e-6 * mean);
      inv_sqrt_m[i] = fx.fixed[i] ? 0.0 : 1.0 / std::sqrt(m);
    }
  }
  double dt = fo.dt_start, alpha = fo.alpha_start;
  int n_pos = 0;
  double E = P.gradient(x.data(), g.data());
  ++st.energy_evaluations;
  for (;;) {
    if (st.iterations % fo.check_every == 0) {
      double rf, rc;
      if (detail::record_and_test(st, g, fx, E, opt, rf, rc)) {
        st.converged = true;
        break;
      }
      if (st.iterations >= opt.max_iterations) {
        st.message = "FIRE reached the step limit";
        break;
      }
      if (detail::seconds_since(t0) > opt.max_seconds) {
        st.message = "FIRE reached the time limit";
        break;
      }
    }
    ++st.iterations;
    // scaled force f = -g / sqrt(m); power P = f . v
    double power = 0.0, fnorm2 = 0.0, vnorm2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double f = -g[i] * inv_sqrt_m[i];
      power += f * v[i];
      fnorm2 += f * f;
      vnorm2 += v[i] * v[i];
    }
    if (power > 0.0) {
      if (++n_pos > fo.n_delay) {
        dt = std::min(dt * fo.f_inc, fo.dt_max);
        alpha *= fo.f_alpha;
      }
    } else {
      n_pos = 0;
      dt = std::max(dt * fo.f_dec, fo.dt_min);
      alpha = fo.alpha_start;
      for (std::size_t i = 0; i < n; ++i) {
        x[i] -= 0.5 * dt * v[i] * inv_sqrt_m[i];
        v[i] = 0.0;
      }
      vnorm2 = 0.0;
    }
    // semi-implicit Euler: v += dt f, mix, x += dt v
    vnorm2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      v[i] += dt * (-g[i] * inv_sqrt_m[i]);
      vnorm2 += v[i] * v[i];
    }
    if (fnorm2 > 0.0) {
      const double mix = alpha * std::sqrt(vnorm2 / fnorm2);
      for (std::size_t i = 0; i < n; ++i) v[i] = (1.0 - alpha) * v[i] + mix * (-g[i] * inv_sqrt_m[i]);
    }
    for (std::size_t i = 0; i < n; ++i) x[i] += dt * v[i] * inv_sqrt_m[i];
    E = P.gradient(x.data(), g.data());
    ++st.energy_evaluations;
  }
  st.seconds = detail::seconds_since(t0);
  return st;
}

}  // namespace toughness::core
