#pragma once
// Bond-based prototype microelastic brittle (PMB) material, Silling & Askari (2005); docs/physics.md section 2.
// The exemplar peridynamic law: copy this file to add a bond-based law. A bond of reference length L
// stretched by s = (|xi + eta| - L) / L carries the pairwise force density c s along the deformed bond
// (force per unit volume squared) and stores the micropotential w = c s^2 L / 2 (energy per unit volume
// squared); W_i = (1/2) sum_j w V_j is point i's energy density (the 1/2 shares each bond between its ends).
// It breaks for good when s > s0.
#include <cmath>
#include <stdexcept>

#include "core/exec.hpp"

namespace toughness::peridynamics {

/// How a 2D model reads its out-of-plane direction.
enum class Dimension { three, plane_stress, plane_strain };

inline int spatial_dimension(Dimension d) { return d == Dimension::three ? 3 : 2; }
inline const char* dimension_name(Dimension d) {
  return d == Dimension::three ? "3d" : (d == Dimension::plane_stress ? "plane_stress" : "plane_strain");
}

/// Poisson's ratio a bond-based model is restricted to (Cauchy relations): 1/4 in 3D and plane strain, 1/3
/// in plane stress.
inline double pmb_poisson_ratio(Dimension d) { return d == Dimension::plane_stress ? 1.0 / 3.0 : 0.25; }

struct PmbLaw {
  double c = 0.0;   ///< micromodulus [N/m^6]
  double s0 = 0.0;  ///< critical stretch; +infinity for a law that never breaks

  /// From the Young's modulus E (with PMB's fixed Poisson's ratio), horizon delta, out-of-plane thickness
  /// (2D only; the point volumes carry it) and critical energy release rate G0 (<= 0: no failure).
  /// The micromodulus makes W under a uniform stretch equal the continuum value; s0 makes the work to
  /// break every bond across a plane equal G0 (docs/physics.md section 2 table, Ha & Bobaru 2010 for 2D).
  static PmbLaw from_moduli(Dimension dim, double E, double delta, double thickness, double G0) {
    constexpr double pi = 3.14159265358979323846;
    if (!(E > 0.0) || !(delta > 0.0)) throw std::invalid_argument("PMB: E and delta must be positive");
    PmbLaw law;
    switch (dim) {
      case Dimension::three: {
        const double kappa = 2.0 * E / 3.0;  // K = E / (3 (1 - 2 nu)), nu = 1/4
        law.c = 18.0 * kappa / (pi * delta * delta * delta * delta);
        law.s0 = G0 > 0.0 ? std::sqrt(5.0 * G0 / (9.0 * kappa * delta)) : INFINITY;
        break;
      }
      case Dimension::plane_stress:
        if (!(thickness > 0.0)) throw std::invalid_argument("PMB: 2D needs a positive thickness");
        law.c = 9.0 * E / (pi * thickness * delta * delta * delta);
        law.s0 = G0 > 0.0 ? std::sqrt(4.0 * pi * G0 / (9.0 * E * delta)) : INFINITY;
        break;
      case Dimension::plane_strain:
        if (!(thickness > 0.0)) throw std::invalid_argument("PMB: 2D needs a positive thickness");
        law.c = 48.0 * E / (5.0 * pi * thickness * delta * delta * delta);
        law.s0 = G0 > 0.0 ? std::sqrt(5.0 * pi * G0 / (12.0 * E * delta)) : INFINITY;
        break;
    }
    return law;
  }

  /// Pairwise force density per unit stretch (times V_j gives the force density on i).
  template <class R>
  TOUGH_HD R force(R s) const {
    return c * s;
  }
  /// Micropotential of a bond of reference length L at stretch s.
  template <class R>
  TOUGH_HD R micropotential(R s, double L) const {
    return 0.5 * c * s * s * L;
  }
  /// Stiffness of the bond along itself, d(force)/d(elongation), for time-step bounds.
  TOUGH_HD double axial_stiffness(double L) const { return c / L; }
  TOUGH_HD bool breaks(double s) const { return s > s0; }
};

}  // namespace toughness::peridynamics
