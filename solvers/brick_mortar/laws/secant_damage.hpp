#pragma once
// Mixed-mode cohesive law with irreversible secant damage, for any scalar traction-separation envelope
// sigma(d) (bilinear_cohesive.hpp, exponential_cohesive.hpp). docs/physics.md section 1.
//
// Effective separation d = sqrt(<dn>_+^2 + beta^2 dt^2), beta^2 = k_t / k (so that below damage onset the
// law is exactly the linear-elastic mortar with k_n = k, k_t). Interpenetration (dn < 0) adds the
// undamaged penalty k dn^2 / 2 and never damages. History: LawState::a = kappa, the largest effective
// separation reached at a converged step.
//
// Incremental potential per unit area, with W(d) = int_0^d sigma and S(m) = sigma(m) / m the secant:
//   psi(d; kappa) = W(d)                                      d >  kappa  (loading on the envelope)
//                 = S(kappa) d^2 / 2 + W(kappa) - S(kappa) kappa^2 / 2   d <= kappa  (secant unloading)
// psi is C1 in d (both branches have slope sigma(kappa) at d = kappa), so it is continuous and
// differentiable in the DOFs within a step, and every minimiser (Newton, FIRE, Monte Carlo) sees the same
// function. The constant W(kappa) - S(kappa) kappa^2 / 2 is the energy dissipated so far. Damage
// D = 1 - S(m) / k with m = max(d, kappa); a Gauss point has failed completely when m >= the envelope's
// failure separation.
#include <cmath>

#include "brick_mortar/laws/law_state.hpp"
#include "core/exec.hpp"

namespace toughness::brick_mortar {

template <class Envelope>
struct SecantDamageLaw {
  Envelope env;      ///< sigma(d), sigma'(d), W(d), initial stiffness k, failure separation
  double beta2 = 1;  ///< k_t / k

  static constexpr bool has_history = true;

  TOUGH_HD double secant(double m) const { return m > 0.0 ? env.sigma(m) / m : env.k; }
  TOUGH_HD double effective(double dn, double dt) const {
    const double p = dn > 0.0 ? dn : 0.0;
    return std::sqrt(p * p + beta2 * dt * dt);
  }
  TOUGH_HD double compression(double dn) const { return dn < 0.0 ? 0.5 * env.k * dn * dn : 0.0; }

  TOUGH_HD double energy(double dn, double dt, const LawState& s) const {
    const double d = effective(dn, dt), kappa = s.a;
    if (d > kappa) return env.work(d) + compression(dn);
    const double S = secant(kappa);
    return 0.5 * S * d * d + env.work(kappa) - 0.5 * S * kappa * kappa + compression(dn);
  }

  TOUGH_HD void traction(double dn, double dt, const LawState& s, double& tn, double& tt) const {
    const double d = effective(dn, dt);
    const double S = d > s.a ? secant(d) : secant(s.a);
    tn = dn > 0.0 ? S * dn : env.k * dn;
    tt = S * beta2 * dt;
  }

  TOUGH_HD void tangent(double dn, double dt, const LawState& s, double& cnn, double& cnt, double& ctt) const {
    const double d = effective(dn, dt);
    const double p = dn > 0.0 ? dn : 0.0;
    const bool loading = d > s.a;
    const double S = loading ? secant(d) : secant(s.a);
    // dS/dd on the envelope; zero on the secant branch and wherever the envelope is linear
    const double dS = (loading && d > 0.0) ? (env.slope(d) * d - env.sigma(d)) / (d * d) : 0.0;
    const double dd_dn = d > 0.0 ? p / d : 0.0, dd_dt = d > 0.0 ? beta2 * dt / d : 0.0;
    cnn = (dn > 0.0 ? S : env.k) + dS * p * dd_dn;
    cnt = dS * p * dd_dt;
    ctt = S * beta2 + dS * beta2 * dt * dd_dt;
  }

  /// The secant S(max(d, kappa)) in place of the softening tangent: positive semi-definite.
  TOUGH_HD void secant_tangent(double dn, double dt, const LawState& s, double& cnn, double& cnt, double& ctt) const {
    const double d = effective(dn, dt);
    const double S = d > s.a ? secant(d) : secant(s.a);
    cnn = dn > 0.0 ? S : env.k;
    cnt = 0.0;
    ctt = S * beta2;
  }

  TOUGH_HD LawState updated(double dn, double dt, const LawState& s) const {
    LawState n = s;
    const double d = effective(dn, dt);
    if (d > n.a) n.a = d;
    return n;
  }

  /// max(d, kappa) over the failure separation: 1 when the point fails completely.
  TOUGH_HD double failure_progress(double dn, double dt, const LawState& s) const {
    const double d = effective(dn, dt);
    return (d > s.a ? d : s.a) / env.failure_separation();
  }

  /// The failure progress at which the envelope starts to soften.
  TOUGH_HD double onset_progress() const { return env.onset_separation() / env.failure_separation(); }

  TOUGH_HD double damage(const LawState& s) const {
    if (s.a >= env.failure_separation()) return 1.0;
    const double D = 1.0 - secant(s.a) / env.k;
    return D < 0.0 ? 0.0 : D;
  }

  TOUGH_HD double dissipated(const LawState& s) const { return env.work(s.a) - 0.5 * secant(s.a) * s.a * s.a; }
};

}  // namespace toughness::brick_mortar
