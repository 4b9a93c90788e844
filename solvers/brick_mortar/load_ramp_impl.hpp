#pragma once
// The load ramp's implementation (load_ramp.hpp describes the step control): the equilibrium solve with
// the chosen minimiser and tangent, the low-rank predictor, and the LoadRamp controller. Included by
// load_ramp.cpp, which instantiates it for the shipped mortar laws, and by code that ramps another law.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "brick_mortar/load_ramp.hpp"
#include "core/trace.hpp"

namespace toughness::brick_mortar {

/// One equilibrium solve with the chosen minimiser. Newton stalls at saddle points of a softening
/// problem (an unstable equilibrium: zero force, indefinite tangent, the energy still going down along a
/// negative-curvature direction). Then FIRE takes over from Newton's last iterate (its inertia rolls off
/// the saddle toward the minimum the system jumps to) and Newton polishes the result.
template <class Law>
core::MinimizeStats minimize(const BrickSystem<Law>& sys, const core::FixedDofs& fx, std::vector<double>& q,
                             const RampOptions& o, core::NewtonWorkspace* ws = nullptr, bool rescue = true,
                             core::LowRankTangent* low_rank = nullptr, core::CondensedRegion* condensed = nullptr) {
  if (o.minimizer != Minimizer::newton && o.device.active) {
    const MinimizerHooks<Law>* h = o.device.template of<Law>();
    const bool fire = o.minimizer == Minimizer::fire;
    if (!h || (fire ? h->fire == nullptr : h->monte_carlo == nullptr))
      throw std::invalid_argument("this mortar law has no device minimiser: run it on the host");
    return fire ? h->fire(sys, fx, q, o.minimize, o.fire) : h->monte_carlo(sys, fx, q, o.minimize, o.monte_carlo);
  }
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

/// Seconds spent in each part of the ramp (printed by the ramp trace).
struct RampTimes {
  double predictor = 0.0, minimiser = 0.0, commits = 0.0, progress = 0.0, energies = 0.0, states = 0.0;
};

/// The ramp controller: every trial step from the last equilibrium runs the named steps of run() (predict,
/// limit the failure progress, solve and commit, locate the first failure, reject a jump, accept) and
/// either accepts the trial or cuts the increment and tries again.
template <class Law>
class LoadRamp {
 public:
  LoadRamp(BrickSystem<Law>& sys, const core::LoadPattern& load, const RampOptions& o, std::vector<double> start)
      : sys_(sys),
        load_(load),
        o_(o),
        n_(sys.num_dofs()),
        fx_(core::FixedDofs::from_list(n_, load.dofs)),
        trace_(core::tracing(core::TraceTopic::ramp)),
        workspace_(o.minimize.cholesky),
        q_(start.empty() ? std::vector<double>(n_, 0.0) : std::move(start)),
        condensed_(o.minimize.cholesky, o.condensed_options),
        low_rank_(workspace_, o.low_rank_options),
        q_prev_(q_),
        g_(n_),
        dl_(o.d_lambda),
        p_onset_(sys.onset_progress()),
        saved_state_(sys.state()) {
    const bool newton = o.minimizer == Minimizer::newton;
    cr_ = newton && o.tangent == Tangent::condensed ? &condensed_ : nullptr;
    lr_ = newton && o.tangent == Tangent::low_rank ? &low_rank_ : nullptr;
    if (!cr_) core::prepare(workspace_, sys, fx_, q_);  // (the condensed region keeps its own reference)
  }

  RampResult run() {
    const auto t0 = std::chrono::steady_clock::now();
    record_start();
    while (lambda_ < o_.lambda_max * (1.0 - 1e-12) && static_cast<int>(R_.steps.size()) <= o_.max_steps) {
      Trial t = begin_trial();
      predict(t);
      if (!t.at_min && before_first_failure() && progress_exceeded(t, predicted_progress(t))) continue;
      solve(t);
      if (t.converged && !t.at_min && before_first_failure() && progress_exceeded(t, equilibrium_progress(t))) {
        restore();
        continue;
      }
      accept_unconverged_initiation(t);
      if (!t.converged) {
        if (retry(t, "minimiser did not converge: " + t.message)) continue;
        break;
      }
      if (bracket_first_failure(t)) continue;
      double P = 0.0;
      timed(times_.energies, [&] { P = reaction_at(t.x); });
      const double P_before = R_.steps.back().reaction;
      if (trace_) std::fprintf(stderr, "ramp   candidate lambda %.6f P %.6e events %zu\n", t.lt, P, t.events.size());
      const bool jump = peak_ > 0.0 && (P_before - P) > o_.jump_tolerance * peak_;
      if (jump && !t.at_min && !t.unconverged_initiation) {
        restore();
        dl_ = std::max(0.5 * dl_, t.dmin);
        continue;
      }
      accept(t, P, P_before, jump);
      if (t.iterations <= 8 && t.events.empty()) dl_ = std::min(1.5 * dl_, o_.d_lambda_max);
      if (stop_reached(P)) {
        R_.completed = true;
        break;
      }
    }
    return finish(t0);
  }

 private:
  /// One trial step from the last equilibrium (q_ at lambda_) to the load factor lt.
  struct Trial {
    double lt = 0.0, dmin = 0.0;
    bool at_min = false;  ///< the increment is the smallest allowed
    std::vector<double> x;
    std::vector<int> events;  ///< interfaces failed completely in this trial
    int iterations = 0;
    bool converged = false;
    std::string message;
    double progress = -1.0;  ///< failure progress at x, once computed
    bool unconverged_initiation = false;
  };

  bool before_first_failure() const { return R_.first_failure_step < 0; }

  template <class F>
  static void timed(double& acc, F&& f) {
    const auto ts = std::chrono::steady_clock::now();
    f();
    acc += core::detail::seconds_since(ts);
  }

  void record_start() {
    const auto split = sys_.energy_split(q_.data());
    R_.steps.push_back({0.0, 0.0, reaction_at(q_), split.stored, split.dissipated, 0, 0});
    g_q_ = g_;  // gradient at the last equilibrium q (the history's commit leaves it)
  }

  /// The next trial's load factor: the increment, bounded before the first failure by half the distance
  /// to the smallest load factor at which a trial failed.
  Trial begin_trial() {
    Trial t;
    // the smallest increment: absolute, or half the event resolution relative to the load factor
    t.dmin = std::max(o_.d_lambda_min, 0.5 * o_.event_resolution * lambda_);
    if (before_first_failure() && lambda_fail_ > lambda_ && std::isfinite(lambda_fail_))
      dl_ = std::min(dl_, std::max(0.5 * (lambda_fail_ - lambda_), t.dmin));
    t.lt = std::min(lambda_ + dl_, o_.lambda_max);
    t.at_min = dl_ <= t.dmin * (1.0 + 1e-9);
    saved_ = false;
    return t;
  }

  /// Predictor: linearised about the last equilibrium (a linear elastic solve for the first step). Moving
  /// only the grips would put the whole increment into the joints next to them, which a cohesive law may
  /// then break in the very first guess. Where the tangent gives no predictor, the last two equilibria
  /// are extrapolated.
  void predict(Trial& t) {
    t.x = q_;
    std::vector<double> dc(n_, 0.0);
    for (std::size_t i = 0; i < load_.dofs.size(); ++i) {
      const auto d = static_cast<std::size_t>(load_.dofs[i]);
      dc[d] = t.lt * load_.unit_values[i] - q_[d];
    }
    core::MinimizeStats pst;
    bool predicted = false;
    timed(times_.predictor, [&] {
      predicted = cr_   ? cr_->predict(sys_, fx_, q_, dc, t.x, pst, &g_q_)
                  : lr_ ? low_rank_predictor(sys_, fx_, q_, dc, *lr_, t.x, R_)
                        : core::tangent_predictor(sys_, fx_, q_, dc, workspace_, t.x);
    });
    account(pst);
    if (!predicted) {
      t.x = q_;
      if (lambda_ > lambda_prev_)
        for (std::size_t i = 0; i < n_; ++i)
          t.x[i] = q_[i] + (t.lt - lambda_) / (lambda_ - lambda_prev_) * (q_[i] - q_prev_[i]);
    }
    for (std::size_t i = 0; i < load_.dofs.size(); ++i)
      t.x[static_cast<std::size_t>(load_.dofs[i])] = t.lt * load_.unit_values[i];
  }

  double predicted_progress(const Trial& t) {
    double p = 0.0;
    timed(times_.progress, [&] { p = sys_.max_failure_progress(t.x.data()); });
    return p;
  }

  /// The failure progress at the trial's equilibrium (history makes the result depend on the step
  /// otherwise: the growth of damage is resolved).
  double equilibrium_progress(Trial& t) {
    timed(times_.progress, [&] { t.progress = sys_.max_failure_progress(t.x.data()); });
    return t.progress;
  }

  /// The largest failure progress a step may reach.
  double progress_limit() const { return std::max(p_lo_, p_onset_) + o_.max_progress_increment * (1.0 - p_onset_); }

  /// True (and the increment cut toward the limit) when the trial's progress p exceeds the limit.
  bool progress_exceeded(const Trial& t, double p) {
    if (p <= progress_limit()) return false;
    dl_ = std::max(dl_ * std::clamp(0.8 * (progress_limit() - p_lo_) / (p - p_lo_), 0.2, 1.0), t.dmin);
    return true;
  }

  RampOptions step_options(bool at_min) const {
    RampOptions s = o_;
    s.minimize.force_scale = std::max(o_.minimize.force_scale, peak_force_);
    // while the increment can still be cut, a creeping Newton solve is abandoned early
    s.minimize.stall_window = at_min ? 0 : 6;
    return s;
  }

  /// Minimises at the trial's load, then commits, re-equilibrating while discrete failures change the
  /// potential. Newton alone while the increment can still shrink; at the smallest increment (no
  /// equilibrium nearby: an unstable jump) FIRE rescues it (minimize's rescue).
  void solve(Trial& t) {
    const RampOptions so = step_options(t.at_min);
    core::MinimizeStats stats;
    timed(times_.minimiser, [&] { stats = minimize(sys_, fx_, t.x, so, &workspace_, t.at_min, lr_, cr_); });
    account(stats);
    trace_solve(t, stats);
    t.iterations = stats.iterations;
    t.converged = stats.converged;
    for (int cascade = 0; t.converged && cascade < 1000; ++cascade) {
      const auto e = commit(t.x);
      if (e.empty()) break;
      t.events.insert(t.events.end(), e.begin(), e.end());
      timed(times_.minimiser, [&] { stats = minimize(sys_, fx_, t.x, so, &workspace_, true, lr_, cr_); });
      account(stats);
      t.iterations += stats.iterations;
      t.converged = stats.converged;
    }
    t.message = stats.message;
  }

  void trace_solve(const Trial& t, const core::MinimizeStats& s) const {
    if (!trace_) return;
    const int rank = cr_ ? static_cast<int>(cr_->region_size()) : lr_ ? lr_->rank() : 0;
    std::fprintf(stderr, "ramp lambda %.6f dl %.2e at_min %d converged %d iterations %d residual %.3e rank %d %s\n",
                 t.lt, dl_, t.at_min, s.converged, s.iterations, s.residual, rank, s.message.c_str());
  }

  /// A jump that could not be followed to its end at the smallest increment: initiation only needs to know
  /// that an interface fails within it, so the furthest state reached is committed and looked at.
  void accept_unconverged_initiation(Trial& t) {
    if (t.converged || !t.at_min || o_.stop != StopAt::first_failure || !before_first_failure()) return;
    const auto e = commit(t.x);
    if (e.empty()) return;
    t.events.insert(t.events.end(), e.begin(), e.end());
    t.converged = true;
    t.unconverged_initiation = true;
  }

  /// A trial that failed: halve the increment (true), or give up at the smallest one (false).
  bool retry(const Trial& t, const std::string& why) {
    restore();
    if (before_first_failure()) lambda_fail_ = std::min(lambda_fail_, t.lt);
    if (t.at_min) {
      R_.message = why + " at the smallest load increment (lambda = " + std::to_string(t.lt) + ")";
      return false;
    }
    dl_ = std::max(0.5 * dl_, t.dmin);
    return true;
  }

  /// Locates the first failure: a trial in which interfaces failed, with an increment still above the
  /// event resolution, is rejected and the next increment interpolates the failure progress (1 at
  /// failure) between the last equilibrium and this trial (regula falsi, kept within 10..90 % of the
  /// increment; a jump in the progress falls back to halving).
  bool bracket_first_failure(const Trial& t) {
    if (t.events.empty() || !before_first_failure() || dl_ <= o_.event_resolution * t.lt || t.at_min) return false;
    restore();
    lambda_fail_ = std::min(lambda_fail_, t.lt);
    const double p_hi = sys_.max_failure_progress(t.x.data());
    double f = 0.5;
    if (p_lo_ < 1.0 && p_hi > 1.0) f = std::clamp((1.0 - p_lo_) / (p_hi - p_lo_), 0.1, 0.9);
    dl_ = std::max(f * dl_ * (1.0 + 0.5 * o_.event_resolution), t.dmin);
    return true;
  }

  /// Records the trial as the next equilibrium of the ramp.
  void accept(Trial& t, double P, double P_before, bool jump) {
    const int step = static_cast<int>(R_.steps.size());
    if (jump || t.unconverged_initiation) R_.instabilities.push_back({step, t.lt, P_before, P});
    if (t.unconverged_initiation) {
      R_.message = "initiation in an unstable jump (the post-jump state was not converged)";
      R_.initiation_unconverged = true;
    }
    failed_total_ += static_cast<int>(t.events.size());
    for (int k : t.events) R_.failures.push_back({sys_.lattice_interface(static_cast<std::size_t>(k)), step, t.lt});
    if (!t.events.empty() && before_first_failure()) R_.first_failure_step = step;
    EnergySplit split;
    timed(times_.energies, [&] { split = sys_.energy_split(t.x.data()); });
    R_.steps.push_back(
        {t.lt, t.lt * load_.unit_displacement, P, split.stored, split.dissipated, t.iterations, failed_total_});
    for (double v : g_) peak_force_ = std::max(peak_force_, std::fabs(v));  // g_: gradient at x (reaction_at)
    if (std::fabs(P) > peak_) {
      peak_ = std::fabs(P);
      R_.peak_step = step;
    }
    q_prev_.swap(q_);
    q_.swap(t.x);
    g_q_.swap(g_);  // (g_ is rewritten by the next reaction_at)
    lambda_prev_ = lambda_;
    lambda_ = t.lt;
    p_lo_ = t.progress >= 0.0 ? t.progress : sys_.max_failure_progress(q_.data());  // (same state and history)
    R_.steps.back().progress = p_lo_;
  }

  bool stop_reached(double P) const {
    if (o_.stop == StopAt::first_failure) return !before_first_failure();
    return o_.stop == StopAt::load_drop && R_.peak_step < static_cast<int>(R_.steps.size()) - 1 &&
           std::fabs(P) < o_.drop_fraction * peak_;
  }

  RampResult finish(std::chrono::steady_clock::time_point t0) {
    if (lambda_ >= o_.lambda_max * (1.0 - 1e-12)) R_.completed = o_.stop == StopAt::lambda_max || R_.completed;
    if (!R_.completed && R_.message.empty()) {
      R_.message = o_.stop == StopAt::first_failure ? "no interface failed up to the largest load factor"
                                                    : "stop condition not reached";
    }
    R_.q = std::move(q_);
    R_.seconds = core::detail::seconds_since(t0);
    if (trace_)
      std::fprintf(stderr,
                   "ramp time: %.2f s; predictor %.2f, minimiser %.2f, commits %.2f, failure progress %.2f, "
                   "energies %.2f, states %.2f\n",
                   R_.seconds, times_.predictor, times_.minimiser, times_.commits, times_.progress, times_.energies,
                   times_.states);
    return std::move(R_);
  }

  /// The reaction at x: the load pattern's weights on the gradient (left in g_).
  double reaction_at(const std::vector<double>& x) {
    if (!(cr_ && cr_->cached_gradient(x, g_))) sys_.gradient(x.data(), g_.data());
    double P = 0.0;
    for (std::size_t i = 0; i < load_.dofs.size(); ++i)
      P += load_.reaction_weights[i] * g_[static_cast<std::size_t>(load_.dofs[i])];
    return P;
  }

  void account(const core::MinimizeStats& s) {
    if (cr_ && cr_->sparse() && R_.sparse_region_from < 0) R_.sparse_region_from = static_cast<int>(R_.steps.size());
    R_.iterations += s.iterations;
    R_.factorizations += s.factorizations;
    R_.energy_evaluations += s.energy_evaluations;
    R_.seconds_factorizing += s.seconds_factorizing;
  }

  /// Commits x to the history; the history at the start of the step is saved before its first commit (a
  /// trial that commits nothing leaves the history as it was).
  std::vector<int> commit(const std::vector<double>& x) {
    if (!saved_) timed(times_.states, [&] { saved_state_ = sys_.state(); });
    saved_ = true;
    std::vector<int> e;
    timed(times_.commits, [&] { e = sys_.commit(x.data()); });
    return e;
  }

  /// Returns the history to the start of the step.
  void restore() {
    if (saved_) timed(times_.states, [&] { sys_.set_state(saved_state_); });
    saved_ = false;
  }

  BrickSystem<Law>& sys_;
  const core::LoadPattern& load_;
  const RampOptions& o_;
  const std::size_t n_;
  const core::FixedDofs fx_;
  const bool trace_;
  core::NewtonWorkspace workspace_;
  std::vector<double> q_;  ///< the last equilibrium
  core::CondensedRegion condensed_;
  core::LowRankTangent low_rank_;
  core::CondensedRegion* cr_ = nullptr;
  core::LowRankTangent* lr_ = nullptr;
  std::vector<double> q_prev_;  ///< the equilibrium before q_
  std::vector<double> g_, g_q_;
  double lambda_ = 0.0, lambda_prev_ = 0.0, dl_, peak_ = 0.0, peak_force_ = 0.0;
  double p_lo_ = 0.0;  ///< failure progress at the last equilibrium
  const double p_onset_;
  /// before the first failure: the smallest load factor of a trial that failed (or did not converge)
  double lambda_fail_ = std::numeric_limits<double>::infinity();
  int failed_total_ = 0;
  std::vector<LawState> saved_state_;  ///< the history at the start of the step (one buffer for the ramp)
  bool saved_ = false;
  RampTimes times_;
  RampResult R_;
};

/// Runs the ramp on sys (whose history it advances). `start` is the initial configuration (zeros if empty).
template <class Law>
RampResult run_load_ramp(BrickSystem<Law>& sys, const core::LoadPattern& load, const RampOptions& o,
                         std::vector<double> start) {
  return LoadRamp<Law>(sys, load, o, std::move(start)).run();
}

}  // namespace toughness::brick_mortar
