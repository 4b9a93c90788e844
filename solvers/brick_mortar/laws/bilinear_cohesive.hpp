#pragma once
// Bilinear cohesive mortar (the default failing law): linear up to the strength sigma_c at
// d_0 = sigma_c / k_n, linear softening to zero at d_f = 2 Gamma / sigma_c, so the work of separation is
// exactly Gamma per unit area. Mixed mode, secant damage and the incremental potential: secant_damage.hpp.
#include <limits>
#include <string>

#include "brick_mortar/laws/linear_elastic.hpp"
#include "brick_mortar/laws/secant_damage.hpp"

namespace toughness::brick_mortar {

struct BilinearEnvelope {
  double k = 0.0;         ///< initial stiffness k_n [Pa/m]
  double strength = 0.0;  ///< sigma_c [Pa]
  double d0 = 0.0;        ///< onset separation sigma_c / k
  double df = 0.0;        ///< failure separation 2 Gamma / sigma_c

  TOUGH_HD double sigma(double d) const {
    if (d <= d0) return k * d;
    if (d >= df) return 0.0;
    return strength * (df - d) / (df - d0);
  }
  TOUGH_HD double slope(double d) const {
    if (d <= d0) return k;
    if (d >= df) return 0.0;
    return -strength / (df - d0);
  }
  TOUGH_HD double work(double d) const {
    if (d <= d0) return 0.5 * k * d * d;
    const double e = d < df ? d : df;
    const double soft = strength / (df - d0) * (df * (e - d0) - 0.5 * (e * e - d0 * d0));
    return 0.5 * strength * d0 + soft;
  }
  TOUGH_HD double onset_separation() const { return d0; }
  TOUGH_HD double failure_separation() const { return df; }
};

using BilinearCohesiveMortar = SecantDamageLaw<BilinearEnvelope>;

/// Empty when the parameters make a bilinear law, else why not.
inline std::string check_bilinear(const LinearElasticMortar& elastic, double strength, double work_of_fracture) {
  if (!(strength > 0.0)) return "mortar strength must be positive";
  if (!(work_of_fracture > 0.0)) return "work of fracture must be positive";
  const double d0 = strength / elastic.k_n, df = 2.0 * work_of_fracture / strength;
  if (!(df > d0))
    return "work of fracture too small for this strength and stiffness: 2 Gamma / sigma_c must exceed "
           "sigma_c / k_n (the elastic energy at the strength already exceeds Gamma)";
  return {};
}

/// Normal and shear stiffness from the elastic mortar; strength sigma_c [Pa]; work of fracture Gamma [J/m^2].
inline BilinearCohesiveMortar make_bilinear(const LinearElasticMortar& elastic, double strength,
                                            double work_of_fracture) {
  BilinearEnvelope e;
  e.k = elastic.k_n;
  e.strength = strength;
  e.d0 = strength / elastic.k_n;
  e.df = 2.0 * work_of_fracture / strength;
  return {e, elastic.k_t / elastic.k_n};
}

}  // namespace toughness::brick_mortar
