#pragma once
// Linear-elastic mortar: psi = (1/2) (k_n dn^2 + k_t dt^2) per unit interface area (docs/physics.md section 1).
// The exemplar law: copy this file to add a mortar law. A law is a small copyable struct whose TOUGH_HD
// members take the opening dn, the sliding dt and the Gauss point's frozen history (law_state.hpp):
//   energy      incremental potential per unit area (stored energy plus dissipation so far)
//   traction    (d psi / d dn, d psi / d dt)
//   tangent     second derivatives (nn, nt, tt)
//   secant_tangent  a positive semi-definite stand-in for the tangent (equal to it where the law does
//               not soften), used by Newton when the true tangent is indefinite
//   updated     the history after a converged step ending at (dn, dt)
//   damage      0 intact .. 1 completely failed (a failure event when it reaches 1)
//   failure_progress  how close a configuration is to failing the point (1 at failure), for step control
//   onset_progress    the failure progress at which the law starts to soften (steps are not limited below)
//   dissipated  energy per unit area dissipated up to this history
#include <cmath>

#include "brick_mortar/laws/law_state.hpp"
#include "core/exec.hpp"

namespace toughness::brick_mortar {

struct LinearElasticMortar {
  double k_n = 0.0;  ///< normal stiffness per unit area, M_m / h  [Pa/m]
  double k_t = 0.0;  ///< shear stiffness per unit area, G_m / h   [Pa/m]

  static constexpr bool has_history = false;

  /// From the mortar's Young's modulus E, Poisson's ratio nu and joint thickness h. The joint is a thin
  /// layer confined by the bricks, so its normal stiffness uses the constrained (P-wave) modulus
  /// M = E (1 - nu) / ((1 + nu)(1 - 2 nu)), and its shear stiffness G = E / (2 (1 + nu)).
  static LinearElasticMortar from_moduli(double E, double nu, double h) {
    const double M = E * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu));
    const double G = E / (2.0 * (1.0 + nu));
    return {M / h, G / h};
  }

  TOUGH_HD double energy(double dn, double dt, const LawState& = {}) const {
    return 0.5 * (k_n * dn * dn + k_t * dt * dt);
  }

  /// How close the joint is to failing with strength sigma_c (the elastic-brittle mortar): its effective
  /// separation sqrt(<dn>^2 + (k_t / k_n) dt^2) over the onset separation d0 = sigma_c / k_n, the measure
  /// and the onset of the bilinear law built from this one (make_bilinear); 1 at onset.
  TOUGH_HD double onset_ratio(double dn, double dt, double strength) const {
    const double d0 = strength / k_n, beta2 = k_t / k_n, p = dn > 0.0 ? dn : 0.0;
    return std::sqrt(p * p + beta2 * dt * dt) / d0;
  }

  TOUGH_HD void traction(double dn, double dt, const LawState&, double& tn, double& tt) const {
    tn = k_n * dn;
    tt = k_t * dt;
  }

  TOUGH_HD void tangent(double, double, const LawState&, double& cnn, double& cnt, double& ctt) const {
    cnn = k_n;
    cnt = 0.0;
    ctt = k_t;
  }

  /// A positive semi-definite stand-in for the tangent where the law softens (Newton's fallback).
  TOUGH_HD void secant_tangent(double dn, double dt, const LawState& s, double& cnn, double& cnt, double& ctt) const {
    tangent(dn, dt, s, cnn, cnt, ctt);
  }

  TOUGH_HD LawState updated(double, double, const LawState& s) const { return s; }
  TOUGH_HD double damage(const LawState&) const { return 0.0; }
  /// How close (dn, dt) is to failing this Gauss point (1 at failure; never for this law).
  TOUGH_HD double failure_progress(double, double, const LawState&) const { return 0.0; }
  TOUGH_HD double onset_progress() const { return 1.0; }
  TOUGH_HD double dissipated(const LawState&) const { return 0.0; }
};

}  // namespace toughness::brick_mortar
