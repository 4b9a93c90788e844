#pragma once
// Displacement-controlled load ramp with adaptive steps (docs/physics.md section 1, "Loading and solution").
// The prescribed DOFs move as lambda * unit_values; at every converged step the history is committed and
// the ramp records load factor, reaction, load-point displacement, stored and dissipated energy, and
// every interface that failed completely (with the load factor). Step control:
//  - a step whose minimiser does not converge is retried with half the increment;
//  - until the first failure, a step may raise the failure progress (1 at failure) by at most
//    max_progress_increment of the softening range (from the laws' onset of softening to 1), measured
//    from the larger of the last equilibrium's progress and the onset; the predictor is checked before
//    the minimiser runs (a step that would soften a long process zone at once is cut before Newton
//    starts far outside its basin) and the equilibrium after it;
//  - the step in which the first interface fails is bisected until its increment is below
//    event_resolution * lambda, so the initiation load is located to that relative accuracy; until the
//    first failure is accepted, a trial that failed (or did not converge) bounds the next ones: an
//    increment after an accepted step grows at most to half the distance to that bound (bisection
//    instead of overshooting it again);
//  - a step whose reaction falls by more than jump_tolerance of the peak is bisected; if it still falls
//    at the smallest increment the equilibrium path has no continuation under displacement control (a
//    snap-back or snap-through): the ramp records an instability event with the reactions before and
//    after the jump and goes on, instead of hiding the jump.
// After a commit that changes the potential (a discrete failure), the step is re-equilibrated at the same
// load factor until no new interface fails.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "brick_mortar/assembly.hpp"
#include "brick_mortar/load_pattern.hpp"
#include "brick_mortar/monte_carlo.hpp"
#include "core/condensed_region.hpp"
#include "core/low_rank_tangent.hpp"
#include "core/minimize.hpp"
#include "core/trace.hpp"

namespace toughness::brick_mortar {

enum class Minimizer { newton, fire, monte_carlo };

enum class StopAt { lambda_max, first_failure, load_drop };

/// Newton's tangent in the ramp. condensed: onto the softening region (core/condensed_region.hpp: one
/// factorisation of the undamaged stiffness, the region's condensed stiffness from sparse columns of its
/// inverse factor, the region solved with its exact elements, densely while it is small and by sparse
/// factorisations of the tangent once that is cheaper, the rest through one substitution per outer
/// iteration). low_rank: one reference factorisation and a low-rank correction for the softening joints
/// (core/low_rank_tangent.hpp). full: the exact tangent factorised at every iteration. Every variant
/// refuses saddles: an accepted equilibrium has a positive definite tangent (the condensed and low-rank
/// ones know their inertia; the full one checks it with an unshifted factorisation).
enum class Tangent { condensed, low_rank, full };

struct RampOptions {
  double lambda_max = 1.0;
  double d_lambda = 0.02, d_lambda_min = 1e-5, d_lambda_max = 0.1;
  StopAt stop = StopAt::lambda_max;
  double drop_fraction = 0.5;      ///< load_drop: stop once P < drop_fraction * peak after the peak
  double event_resolution = 1e-3;  ///< relative accuracy of the first failure's load factor
  double jump_tolerance = 0.2;     ///< relative reaction drop in one step that triggers bisection
  /// largest rise of the failure progress in one step, as a fraction of the softening range (from the
  /// laws' onset of softening to failure); below the onset steps are not limited
  double max_progress_increment = 0.1;
  int max_steps = 100000;
  Minimizer minimizer = Minimizer::newton;
  core::MinimizeOptions minimize{1e-5, 40};
  int fire_fallback_steps = 20000;  ///< FIRE steps per rescue of a stalled Newton solve
  Tangent tangent = Tangent::condensed;
  core::LowRankOptions low_rank_options{};
  core::CondensedOptions condensed_options{};
  core::FireOptions fire{};
  MonteCarloOptions monte_carlo{};
};

struct RampStep {
  double lambda = 0.0, displacement = 0.0, reaction = 0.0, stored = 0.0, dissipated = 0.0;
  int iterations = 0;     ///< minimiser iterations of this step
  int failed_total = 0;   ///< interfaces failed completely so far
  double progress = 0.0;  ///< the largest failure progress of the interfaces not failed (1 at failure)
};

struct FailureEvent {
  int interface = -1;  ///< lattice interface index
  int step = -1;       ///< index into RampResult::steps
  double lambda = 0.0;
};

struct InstabilityEvent {
  int step = -1;
  double lambda = 0.0, reaction_before = 0.0, reaction_after = 0.0;
};

struct RampResult {
  std::vector<RampStep> steps;
  std::vector<FailureEvent> failures;
  std::vector<InstabilityEvent> instabilities;
  int first_failure_step = -1;
  bool initiation_unconverged = false;  ///< the first failure was found in a jump not followed to equilibrium
  int peak_step = 0;
  int sparse_region_from = -1;  ///< the first step whose condensed region was solved sparse (-1: none)
  bool completed = false;       ///< reached the stop condition
  std::string message;
  long long iterations = 0, factorizations = 0, energy_evaluations = 0;
  double seconds = 0.0, seconds_factorizing = 0.0;
  std::vector<double> q;  ///< final configuration
};

/// One equilibrium solve with the chosen minimiser. Newton stalls at saddle points of a softening
/// problem (an unstable equilibrium: zero force, indefinite tangent, the energy still going down along a
/// negative-curvature direction). Then FIRE takes over from Newton's last iterate (its inertia rolls off
/// the saddle toward the minimum the system jumps to) and Newton polishes the result.
template <class Law>
core::MinimizeStats minimize(const BrickSystem<Law>& sys, const core::FixedDofs& fx, std::vector<double>& q,
                             const RampOptions& o, core::NewtonWorkspace* ws = nullptr, bool rescue = true,
                             core::LowRankTangent* low_rank = nullptr, core::CondensedRegion* condensed = nullptr) {
  switch (o.minimizer) {
    case Minimizer::fire:
      return core::fire(sys, fx, q, o.minimize, o.fire);
    case Minimizer::monte_carlo:
      return monte_carlo(sys, fx, q, o.minimize, o.monte_carlo);
    default:
      break;
  }
  // (a saddle is not accepted: it is left along the negative curvature)
  core::MinimizeOptions mo = o.minimize;
  mo.require_stable = true;
  auto full = [&] {
    if (!low_rank) return core::newton(sys, fx, q, mo, ws);
    return core::newton_with(sys, fx, q, mo, *low_rank);
  };
  // stop_at_failure (the condensed region): a solve that meets negative curvature may stop once a joint
  // fails along its path of falling energy
  auto newton = [&](bool stop_at_failure) {
    if (!condensed) return full();
    core::CondensedRegion& cr = *condensed;
    // grow the region around elements outside it that soften, and go on from where the solve got
    core::MinimizeStats s;
    for (int growth = 0;; ++growth) {
      const auto si = cr.solve(sys, fx, q, o.minimize, stop_at_failure);
      s.then(si);
      if (cr.outside_softening().empty() || growth >= 8) break;
      if (!cr.grow(sys, fx, cr.outside_softening(), s, q.data())) {
        s.message = "the condensed region would exceed its largest size";
        break;
      }
    }
    return s;
  };
  const bool may_stop = o.stop == StopAt::first_failure;
  auto s = newton(may_stop);
  for (int round = 0; rescue && !s.converged && !s.stopped_at_failure && round < 4; ++round) {
    core::MinimizeOptions fo = o.minimize;
    fo.force_tolerance = std::max(1e-4, o.minimize.force_tolerance);
    fo.max_iterations = o.fire_fallback_steps;
    const auto f = core::fire(sys, fx, q, fo, o.fire);
    s.then(f);
    s.then(newton(may_stop));
  }
  return s;
}

/// The predictor of run_load_ramp with the low-rank tangent: x = q + dc - K_ff^-1 K_fc dc with the tangent
/// at q, or the reference tangent where that is indefinite.
template <class Law>
bool low_rank_predictor(const BrickSystem<Law>& sys, const core::FixedDofs& fx, const std::vector<double>& q,
                        const std::vector<double>& dc, core::LowRankTangent& lr, std::vector<double>& x,
                        RampResult& R) {
  const std::size_t n = sys.num_dofs();
  const auto N = static_cast<Eigen::Index>(n);
  core::MinimizeStats st;
  const auto rep = lr.prepare(sys, fx, q.data(), st);
  R.factorizations += st.factorizations;
  if (!rep.ok) return false;
  // -K_fc dc from the element blocks prepare() computed at q
  Eigen::VectorXd b = -lr.multiply_current(sys, Eigen::Map<const Eigen::VectorXd>(dc.data(), N));
  for (std::size_t i = 0; i < n; ++i)
    if (fx.fixed[i]) b[static_cast<Eigen::Index>(i)] = 0.0;
  // where the tangent is indefinite (softening past a limit point) its linearised move is no guide: the
  // reference (elastic) tangent gives a cautious, stiffer one, as the secant does for the full tangent
  const Eigen::VectorXd move = rep.indefinite ? lr.solve_reference(b) : lr.solve(b);
  x.resize(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = q[i] + dc[i] + move[static_cast<Eigen::Index>(i)];
  return true;
}

/// Runs the ramp on sys (whose history it advances). `start` is the initial configuration (zeros if empty).
template <class Law>
RampResult run_load_ramp(BrickSystem<Law>& sys, const LoadPattern& load, const RampOptions& o,
                         std::vector<double> start = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  RampResult R;
  const std::size_t n = sys.num_dofs();
  const core::FixedDofs fx = core::FixedDofs::from_list(n, load.dofs);
  const bool debug = core::tracing(core::TraceTopic::ramp);
  core::NewtonWorkspace workspace(o.minimize.cholesky);
  std::vector<double> q = start.empty() ? std::vector<double>(n, 0.0) : std::move(start);
  const bool newton = o.minimizer == Minimizer::newton;
  core::CondensedRegion condensed(o.minimize.cholesky, o.condensed_options);
  core::CondensedRegion* cr = newton && o.tangent == Tangent::condensed ? &condensed : nullptr;
  if (!cr) core::prepare(workspace, sys, fx, q);  // (the condensed region keeps its own reference)
  core::LowRankTangent low_rank(workspace, o.low_rank_options);
  core::LowRankTangent* lr = newton && o.tangent == Tangent::low_rank ? &low_rank : nullptr;
  std::vector<double> q_prev = q, g(n);
  double lambda = 0.0, lambda_prev = 0.0, dl = o.d_lambda, peak = 0.0, peak_force = 0.0;
  double p_lo = 0.0;  // failure progress at the last equilibrium
  const double p_onset = sys.onset_progress();
  // the largest failure progress a step may reach, and the increment that would reach it from p (> limit)
  auto progress_limit = [&] { return std::max(p_lo, p_onset) + o.max_progress_increment * (1.0 - p_onset); };
  auto cut_to_limit = [&](double d, double p, double d_min) {
    return std::max(d * std::clamp(0.8 * (progress_limit() - p_lo) / (p - p_lo), 0.2, 1.0), d_min);
  };
  auto reaction_at = [&](const std::vector<double>& x) {
    if (!(cr && cr->cached_gradient(x, g))) sys.gradient(x.data(), g.data());
    double P = 0.0;
    for (std::size_t i = 0; i < load.dofs.size(); ++i)
      P += load.reaction_weights[i] * g[static_cast<std::size_t>(load.dofs[i])];
    return P;
  };
  auto account = [&](const core::MinimizeStats& s) {
    if (cr && cr->sparse() && R.sparse_region_from < 0) R.sparse_region_from = static_cast<int>(R.steps.size());
    R.iterations += s.iterations;
    R.factorizations += s.factorizations;
    R.energy_evaluations += s.energy_evaluations;
    R.seconds_factorizing += s.seconds_factorizing;
  };
  {
    const auto split = sys.energy_split(q.data());
    R.steps.push_back({0.0, 0.0, reaction_at(q), split.stored, split.dissipated, 0, 0});
  }
  std::vector<double> g_q = g;     // gradient at the last equilibrium q (the history's commit leaves it)
  auto saved_state = sys.state();  // (one buffer for the whole ramp)
  // time split for the ramp trace: predictor, minimiser, commits, failure progress, energies, states
  double t_pred = 0.0, t_min = 0.0, t_commit = 0.0, t_prog = 0.0, t_energy = 0.0, t_state = 0.0;
  auto timed = [](double& acc, auto&& f) {
    const auto ts = std::chrono::steady_clock::now();
    f();
    acc += core::detail::seconds_since(ts);
  };
  int failed_total = 0;
  // before the first failure: the smallest load factor of a trial that failed (or did not converge)
  double lambda_fail = std::numeric_limits<double>::infinity();
  while (lambda < o.lambda_max * (1.0 - 1e-12) && static_cast<int>(R.steps.size()) <= o.max_steps) {
    // the smallest increment: absolute, or half the event resolution relative to the load factor
    const double dmin = std::max(o.d_lambda_min, 0.5 * o.event_resolution * lambda);
    if (R.first_failure_step < 0 && lambda_fail > lambda && std::isfinite(lambda_fail))
      dl = std::min(dl, std::max(0.5 * (lambda_fail - lambda), dmin));
    const double lt = std::min(lambda + dl, o.lambda_max);
    // the history at the start of the step, saved before its first commit (a trial that commits nothing
    // leaves the history as it was)
    bool saved = false;
    auto commit = [&](const std::vector<double>& xc) {
      if (!saved) timed(t_state, [&] { saved_state = sys.state(); });
      saved = true;
      std::vector<int> e;
      timed(t_commit, [&] { e = sys.commit(xc.data()); });
      return e;
    };
    auto restore = [&] {
      if (saved) timed(t_state, [&] { sys.set_state(saved_state); });
      saved = false;
    };
    std::vector<double> x = q;
    // Predictor: linearised about the last equilibrium (a linear elastic solve for the first step). Moving
    // only the grips would put the whole increment into the joints next to them, which a cohesive law
    // may then break in the very first guess.
    std::vector<double> dc(n, 0.0);
    for (std::size_t i = 0; i < load.dofs.size(); ++i)
      dc[static_cast<std::size_t>(load.dofs[i])] = lt * load.unit_values[i] - q[static_cast<std::size_t>(load.dofs[i])];
    core::MinimizeStats pst;
    auto ts0 = std::chrono::steady_clock::now();
    const bool predicted = cr   ? cr->predict(sys, fx, q, dc, x, pst, &g_q)
                           : lr ? low_rank_predictor(sys, fx, q, dc, *lr, x, R)
                                : core::tangent_predictor(sys, fx, q, dc, workspace, x);
    t_pred += core::detail::seconds_since(ts0);
    account(pst);
    if (!predicted) {
      x = q;
      if (lambda > lambda_prev)
        for (std::size_t i = 0; i < n; ++i) x[i] = q[i] + (lt - lambda) / (lambda - lambda_prev) * (q[i] - q_prev[i]);
    }
    for (std::size_t i = 0; i < load.dofs.size(); ++i)
      x[static_cast<std::size_t>(load.dofs[i])] = lt * load.unit_values[i];
    const bool at_min = dl <= dmin * (1.0 + 1e-9);
    if (!at_min && R.first_failure_step < 0) {
      double p_pred = 0.0;
      timed(t_prog, [&] { p_pred = sys.max_failure_progress(x.data()); });
      if (p_pred > progress_limit()) {
        dl = cut_to_limit(dl, p_pred, dmin);
        continue;
      }
    }
    RampOptions ostep = o;
    ostep.minimize.force_scale = std::max(o.minimize.force_scale, peak_force);
    // while the increment can still be cut, a creeping Newton solve is abandoned early
    ostep.minimize.stall_window = at_min ? 0 : 6;
    // Newton alone while the increment can still shrink; at the smallest increment (no equilibrium
    // nearby: an unstable jump) FIRE rescues it (minimize's rescue)
    core::MinimizeStats stats;
    timed(t_min, [&] { stats = minimize(sys, fx, x, ostep, &workspace, at_min, lr, cr); });
    account(stats);
    if (debug)
      std::fprintf(stderr, "ramp lambda %.6f dl %.2e at_min %d converged %d iterations %d residual %.3e rank %d %s\n",
                   lt, dl, at_min, stats.converged, stats.iterations, stats.residual,
                   cr   ? static_cast<int>(cr->region_size())
                   : lr ? lr->rank()
                        : 0,
                   stats.message.c_str());
    int step_iterations = stats.iterations;
    bool ok = stats.converged;
    std::vector<int> events;
    // commit, re-equilibrating while discrete failures change the potential
    for (int cascade = 0; ok && cascade < 1000; ++cascade) {
      const auto e = commit(x);
      if (e.empty()) break;
      events.insert(events.end(), e.begin(), e.end());
      timed(t_min, [&] { stats = minimize(sys, fx, x, ostep, &workspace, true, lr, cr); });
      account(stats);
      step_iterations += stats.iterations;
      ok = stats.converged;
    }
    // Resolve the growth of damage (history makes the result depend on the step otherwise).
    double p_new = -1.0;  // failure progress at x, once computed
    if (ok && !at_min && R.first_failure_step < 0) {
      timed(t_prog, [&] { p_new = sys.max_failure_progress(x.data()); });
      if (p_new > progress_limit()) {
        restore();
        dl = cut_to_limit(dl, p_new, dmin);
        continue;
      }
    }
    bool unconverged_initiation = false;
    if (!ok && at_min && o.stop == StopAt::first_failure && R.first_failure_step < 0) {
      // The jump could not be followed to its end, but initiation only needs to know that an interface
      // fails within this smallest increment: commit the furthest state reached and look.
      const auto e = commit(x);
      if (!e.empty()) {
        events.insert(events.end(), e.begin(), e.end());
        ok = true;
        unconverged_initiation = true;
      }
    }
    auto retry = [&](const char* why) {
      restore();
      if (R.first_failure_step < 0) lambda_fail = std::min(lambda_fail, lt);
      if (at_min) {
        R.message = std::string(why) + " at the smallest load increment (lambda = " + std::to_string(lt) + ")";
        return false;
      }
      dl = std::max(0.5 * dl, dmin);
      return true;
    };
    if (!ok) {
      if (retry(("minimiser did not converge: " + stats.message).c_str())) continue;
      break;
    }
    if (!events.empty() && R.first_failure_step < 0 && dl > o.event_resolution * lt && !at_min) {
      // Locate the first failure: interpolate the failure progress (1 at failure) between the last
      // equilibrium and this trial (regula falsi, kept within 10..90 % of the increment; a jump in the
      // progress falls back to halving).
      restore();
      lambda_fail = std::min(lambda_fail, lt);
      const double p_hi = sys.max_failure_progress(x.data());
      double f = 0.5;
      if (p_lo < 1.0 && p_hi > 1.0) f = std::clamp((1.0 - p_lo) / (p_hi - p_lo), 0.1, 0.9);
      dl = std::max(f * dl * (1.0 + 0.5 * o.event_resolution), dmin);
      continue;
    }
    double P = 0.0;
    timed(t_energy, [&] { P = reaction_at(x); });
    const double P_before = R.steps.back().reaction;
    if (debug) std::fprintf(stderr, "ramp   candidate lambda %.6f P %.6e events %zu\n", lt, P, events.size());
    const bool jump = peak > 0.0 && (P_before - P) > o.jump_tolerance * peak;
    if (jump && !at_min && !unconverged_initiation) {
      restore();
      dl = std::max(0.5 * dl, dmin);
      continue;
    }
    // accept
    const int step = static_cast<int>(R.steps.size());
    if (jump || unconverged_initiation) R.instabilities.push_back({step, lt, P_before, P});
    if (unconverged_initiation) {
      R.message = "initiation in an unstable jump (the post-jump state was not converged)";
      R.initiation_unconverged = true;
    }
    failed_total += static_cast<int>(events.size());
    for (int k : events) R.failures.push_back({sys.lattice_interface(static_cast<std::size_t>(k)), step, lt});
    if (!events.empty() && R.first_failure_step < 0) R.first_failure_step = step;
    ts0 = std::chrono::steady_clock::now();
    const auto split = sys.energy_split(x.data());
    t_energy += core::detail::seconds_since(ts0);
    R.steps.push_back(
        {lt, lt * load.unit_displacement, P, split.stored, split.dissipated, step_iterations, failed_total});
    for (double v : g) peak_force = std::max(peak_force, std::fabs(v));  // g: gradient at x (reaction_at)
    if (std::fabs(P) > peak) {
      peak = std::fabs(P);
      R.peak_step = step;
    }
    q_prev.swap(q);
    q.swap(x);
    g_q.swap(g);  // (g is rewritten by the next reaction_at)
    lambda_prev = lambda;
    lambda = lt;
    p_lo = p_new >= 0.0 ? p_new : sys.max_failure_progress(q.data());  // (same state, same history)
    R.steps.back().progress = p_lo;

    if (step_iterations <= 8 && events.empty()) dl = std::min(1.5 * dl, o.d_lambda_max);
    if (o.stop == StopAt::first_failure && R.first_failure_step >= 0) {
      R.completed = true;
      break;
    }
    if (o.stop == StopAt::load_drop && R.peak_step < step && std::fabs(P) < o.drop_fraction * peak) {
      R.completed = true;
      break;
    }
  }
  if (lambda >= o.lambda_max * (1.0 - 1e-12)) R.completed = o.stop == StopAt::lambda_max || R.completed;
  if (!R.completed && R.message.empty()) {
    R.message = o.stop == StopAt::first_failure ? "no interface failed up to the largest load factor"
                                                : "stop condition not reached";
  }
  R.q = std::move(q);
  R.seconds = core::detail::seconds_since(t0);
  if (debug)
    std::fprintf(stderr,
                 "ramp time: %.2f s; predictor %.2f, minimiser %.2f, commits %.2f, failure progress %.2f, energies "
                 "%.2f, states %.2f\n",
                 R.seconds, t_pred, t_min, t_commit, t_prog, t_energy, t_state);
  return R;
}

}  // namespace toughness::brick_mortar
