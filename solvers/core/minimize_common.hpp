#pragma once
// What every minimiser shares (Newton in minimize.hpp, FIRE in fire.hpp, Monte Carlo in
// brick_mortar/monte_carlo.hpp): options, statistics, the fixed DOFs and the convergence test.
// Convergence (the same test for every minimiser, so they can be compared at equal accuracy): the largest
// out-of-balance force on a free DOF is at most `force_tolerance` times the largest force on a fixed DOF
// (the reaction), or the energy reached `target_energy` when one is given.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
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
  /// Newton: a state that meets the force test is accepted only where the tangent is positive definite
  /// (LowRankTangent knows its inertia; FullTangent pays one factorisation of the unshifted tangent).
  bool require_stable = false;
  /// Newton with the full tangent: inverse iterations with the shifted factor per search for a
  /// direction of negative curvature.
  int inverse_iterations = 3;
};

struct MinimizeStats {
  bool converged = false;
  int iterations = 0;
  int factorizations = 0;
  int shifted = 0;                   ///< Newton iterations whose tangent was not positive definite
  long long energy_evaluations = 0;  ///< full-energy (or full-gradient) evaluations
  double energy = 0.0;
  double residual = 0.0;  ///< max |g| over free DOFs
  double reaction = 0.0;  ///< max |g| over fixed DOFs
  double seconds = 0.0;
  double seconds_factorizing = 0.0;
  /// Smallest eigenvalue of the last tangent relative to the reference tangent (LowRankTangent; NaN else)
  double min_eigenvalue_ratio = std::numeric_limits<double>::quiet_NaN();
  /// CondensedRegion with stop_at_failure: stopped in an unstable jump once an interface failed
  bool stopped_at_failure = false;
  std::string message;
  /// Continues these stats with a solve that started where they ended: its counts add, its outcome
  /// (convergence, energy, residuals, message) replaces.
  void then(const MinimizeStats& next) {
    iterations += next.iterations;
    factorizations += next.factorizations;
    shifted += next.shifted;
    energy_evaluations += next.energy_evaluations;
    seconds += next.seconds;
    seconds_factorizing += next.seconds_factorizing;
    converged = next.converged;
    energy = next.energy;
    residual = next.residual;
    reaction = next.reaction;
    min_eigenvalue_ratio = next.min_eigenvalue_ratio;
    stopped_at_failure = next.stopped_at_failure;
    message = next.message;
  }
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

}  // namespace toughness::core
