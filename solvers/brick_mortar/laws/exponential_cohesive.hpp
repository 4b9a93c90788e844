#pragma once
// Exponential cohesive mortar after Xu and Needleman (1993): the normal traction of their potential,
// sigma(d) = sigma_c (d / delta) exp(1 - d / delta), peak sigma_c at d = delta, work of separation
// Gamma = e sigma_c delta. Its initial stiffness k = e sigma_c / delta = e^2 sigma_c^2 / Gamma is intrinsic
// to the law (not the mortar modulus). Shear enters through the effective separation with
// beta^2 = G_m / M_m from the mortar moduli. Unlike the original (reversible) potential, unloading is
// secant with irreversible damage (secant_damage.hpp), so monotonic loading follows Xu-Needleman exactly
// and unloading does not heal. A Gauss point counts as failed once d >= 10 delta (traction below 0.15 %
// of sigma_c, 99.95 % of Gamma spent).
#include <cmath>
#include <string>

#include "brick_mortar/laws/linear_elastic.hpp"
#include "brick_mortar/laws/secant_damage.hpp"

namespace toughness::brick_mortar {

struct ExponentialEnvelope {
  double k = 0.0;         ///< e sigma_c / delta
  double strength = 0.0;  ///< sigma_c
  double delta = 0.0;     ///< separation at peak traction

  TOUGH_HD double sigma(double d) const { return strength * (d / delta) * std::exp(1.0 - d / delta); }
  TOUGH_HD double slope(double d) const { return strength / delta * (1.0 - d / delta) * std::exp(1.0 - d / delta); }
  TOUGH_HD double work(double d) const {
    return 2.718281828459045 * strength * delta * (1.0 - (1.0 + d / delta) * std::exp(-d / delta));
  }
  /// the traction's peak: its slope turns negative beyond
  TOUGH_HD double onset_separation() const { return delta; }
  TOUGH_HD double failure_separation() const { return 10.0 * delta; }
};

using ExponentialCohesiveMortar = SecantDamageLaw<ExponentialEnvelope>;

inline std::string check_exponential(double strength, double work_of_fracture) {
  if (!(strength > 0.0)) return "mortar strength must be positive";
  if (!(work_of_fracture > 0.0)) return "work of fracture must be positive";
  return {};
}

/// strength sigma_c [Pa], work of fracture Gamma [J/m^2]; `elastic` supplies only the ratio k_t / k_n.
inline ExponentialCohesiveMortar make_exponential(const LinearElasticMortar& elastic, double strength,
                                                  double work_of_fracture) {
  ExponentialEnvelope e;
  e.strength = strength;
  e.delta = work_of_fracture / (2.718281828459045 * strength);
  e.k = 2.718281828459045 * strength / e.delta;
  return {e, elastic.k_t / elastic.k_n};
}

}  // namespace toughness::brick_mortar
