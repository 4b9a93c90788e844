#pragma once
// Elastic-perfectly-plastic shear mortar with a failure strain (a ductile mortar): the sliding traction
// is k_t (dt - p), bounded by the shear yield stress tau_y; the plastic slip p flows at |tau| = tau_y. The
// joint fails completely when its shear strain |dt| / h reaches gamma_f, or when the normal traction
// reaches the tensile strength sigma_t (infinite unless given). The normal response is linear elastic;
// after failure only contact in compression remains.
//
// History: LawState::a = plastic slip p, b = energy dissipated so far (plastic work, plus the stored
// energy released at failure), c = 1 once failed.
// Incremental potential for frozen p (the minimum over the new slip of elastic energy + tau_y |slip
// increment|): with e = dt - p and e_y = tau_y / k_t,
//   psi_t = k_t e^2 / 2                      |e| <= e_y
//         = tau_y |e| - tau_y e_y / 2         |e| >  e_y       (C1, convex: a Huber function)
// plus k_n dn^2 / 2 and the constant b.
#include <cmath>
#include <limits>
#include <string>

#include "brick_mortar/laws/law_state.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"
#include "core/exec.hpp"

namespace toughness::brick_mortar {

struct EppShearMortar {
  double k_n = 0.0, k_t = 0.0;
  double tau_y = 0.0;                                        ///< shear yield stress [Pa]
  double slip_f = 0.0;                                       ///< gamma_f h, the sliding at failure [m]
  double sigma_t = std::numeric_limits<double>::infinity();  ///< tensile strength [Pa]

  static constexpr bool has_history = true;

  TOUGH_HD double energy(double dn, double dt, const LawState& s) const {
    if (s.c > 0.0) return (dn < 0.0 ? 0.5 * k_n * dn * dn : 0.0) + s.b;
    const double e = dt - s.a, ey = tau_y / k_t, ae = std::fabs(e);
    const double shear = ae <= ey ? 0.5 * k_t * e * e : tau_y * ae - 0.5 * tau_y * ey;
    return 0.5 * k_n * dn * dn + shear + s.b;
  }

  TOUGH_HD void traction(double dn, double dt, const LawState& s, double& tn, double& tt) const {
    if (s.c > 0.0) {
      tn = dn < 0.0 ? k_n * dn : 0.0;
      tt = 0.0;
      return;
    }
    tn = k_n * dn;
    const double e = dt - s.a;
    tt = k_t * e;
    if (tt > tau_y) tt = tau_y;
    if (tt < -tau_y) tt = -tau_y;
  }

  TOUGH_HD void tangent(double dn, double dt, const LawState& s, double& cnn, double& cnt, double& ctt) const {
    cnt = 0.0;
    if (s.c > 0.0) {
      cnn = dn < 0.0 ? k_n : 0.0;
      ctt = 0.0;
      return;
    }
    cnn = k_n;
    ctt = std::fabs(dt - s.a) <= tau_y / k_t ? k_t : 0.0;
  }

  TOUGH_HD void secant_tangent(double dn, double dt, const LawState& s, double& cnn, double& cnt, double& ctt) const {
    tangent(dn, dt, s, cnn, cnt, ctt);  // already positive semi-definite
  }

  TOUGH_HD LawState updated(double dn, double dt, const LawState& s) const {
    if (s.c > 0.0) return s;
    LawState n = s;
    const double ey = tau_y / k_t;
    double e = dt - s.a;
    if (e > ey) e = ey;
    if (e < -ey) e = -ey;
    n.a = dt - e;
    n.b = s.b + tau_y * std::fabs(n.a - s.a);
    if (std::fabs(dt) >= slip_f || k_n * dn >= sigma_t) {
      n.c = 1.0;
      n.b += 0.5 * k_t * e * e + (dn > 0.0 ? 0.5 * k_n * dn * dn : 0.0);
    }
    return n;
  }

  TOUGH_HD double damage(const LawState& s) const { return s.c > 0.0 ? 1.0 : 0.0; }
  /// How close (dn, dt) is to failing this Gauss point: 1 at failure.
  TOUGH_HD double failure_progress(double dn, double dt, const LawState& s) const {
    if (s.c > 0.0) return 1.0;
    const double a = std::fabs(dt) / slip_f, b = sigma_t < 1e300 ? k_n * dn / sigma_t : 0.0;
    return a > b ? a : b;
  }
  /// The failure progress at which the joint yields in shear (the normal mode is brittle: no onset before
  /// failure).
  TOUGH_HD double onset_progress() const {
    const double p = tau_y / k_t / slip_f;
    return p < 1.0 ? p : 1.0;
  }
  TOUGH_HD double dissipated(const LawState& s) const { return s.b; }
};

inline std::string check_epp_shear(double tau_y, double failure_strain) {
  if (!(tau_y > 0.0)) return "shear yield stress must be positive";
  if (!(failure_strain > 0.0)) return "failure strain must be positive";
  return {};
}

/// tau_y [Pa], gamma_f (shear strain at failure, dimensionless), joint thickness h [m], sigma_t [Pa].
inline EppShearMortar make_epp_shear(const LinearElasticMortar& elastic, double tau_y, double failure_strain, double h,
                                     double sigma_t = std::numeric_limits<double>::infinity()) {
  return {elastic.k_n, elastic.k_t, tau_y, failure_strain * h, sigma_t};
}

}  // namespace toughness::brick_mortar
