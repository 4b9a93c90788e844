#pragma once
// SPH kernels W(r, h) and their radial derivatives dW/dr, 2D and 3D. Each integrates to 1 over its
// support (tests/unit/test_sph.cpp checks it by quadrature).
//   wendland_c2: support 2h, W = alpha_d (1 - q/2)^4 (2q + 1), q = r/h; alpha_2 = 7/(4 pi h^2),
//     alpha_3 = 21/(16 pi h^3) (Wendland 1995; Dehnen and Aly 2012). Positive Fourier transform, hence no
//     pairing instability: the kernel of the Lagrangian solid.
//   poly6: support h, W = 315/(64 pi h^9) (h^2 - r^2)^3 in 3D, 4/(pi h^8) (h^2 - r^2)^3 in 2D (Mueller,
//     Charypar and Gross 2003): the density kernel of the lecture's fluid.
//   spiky: support h, W = 15/(pi h^6) (h - r)^3 in 3D, 10/(pi h^5) (h - r)^3 in 2D (the same authors): the
//     fluid's pressure gradient, which, unlike poly6's, does not vanish as two particles meet.
//   viscosity (3D): the lecture's W_mu = 15/(2 pi h^3) (-r^3/(2h^3) + r^2/h^2 + h/(2r) - 1), whose
//     Laplacian 45/(pi h^6) (h - r) the viscous force uses.
#include "core/exec.hpp"

namespace toughness::sph {

inline constexpr double kPi = 3.14159265358979323846;

struct WendlandC2 {
  int dim = 3;
  double h = 1.0;
  TOUGH_HD double support() const { return 2.0 * h; }
  TOUGH_HD double alpha() const { return dim == 3 ? 21.0 / (16.0 * kPi * h * h * h) : 7.0 / (4.0 * kPi * h * h); }
  TOUGH_HD double value(double r) const {
    const double q = r / h;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    return alpha() * t * t * t * t * (2.0 * q + 1.0);
  }
  /// dW/dr (<= 0).
  TOUGH_HD double derivative(double r) const {
    const double q = r / h;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    return -5.0 * alpha() * q * t * t * t / h;
  }
};

struct Poly6 {
  int dim = 3;
  double h = 1.0;
  TOUGH_HD double support() const { return h; }
  TOUGH_HD double value(double r) const {
    if (r >= h) return 0.0;
    const double h2 = h * h, d = h2 - r * r;
    const double a = dim == 3 ? 315.0 / (64.0 * kPi * h2 * h2 * h2 * h2 * h) : 4.0 / (kPi * h2 * h2 * h2 * h2);
    return a * d * d * d;
  }
  TOUGH_HD double derivative(double r) const {
    if (r >= h) return 0.0;
    const double h2 = h * h, d = h2 - r * r;
    const double a = dim == 3 ? 315.0 / (64.0 * kPi * h2 * h2 * h2 * h2 * h) : 4.0 / (kPi * h2 * h2 * h2 * h2);
    return -6.0 * a * r * d * d;
  }
};

struct Spiky {
  int dim = 3;
  double h = 1.0;
  TOUGH_HD double support() const { return h; }
  TOUGH_HD double norm() const {
    return dim == 3 ? 15.0 / (kPi * h * h * h * h * h * h) : 10.0 / (kPi * h * h * h * h * h);
  }
  TOUGH_HD double value(double r) const {
    if (r >= h) return 0.0;
    const double d = h - r;
    return norm() * d * d * d;
  }
  TOUGH_HD double derivative(double r) const {
    if (r >= h) return 0.0;
    const double d = h - r;
    return -3.0 * norm() * d * d;
  }
};

struct Viscosity3 {
  double h = 1.0;
  TOUGH_HD double value(double r) const {
    if (r >= h) return 0.0;
    const double q = r / h;
    return 15.0 / (2.0 * kPi * h * h * h) * (-0.5 * q * q * q + q * q + 0.5 / q - 1.0);
  }
  TOUGH_HD double laplacian(double r) const { return r >= h ? 0.0 : 45.0 / (kPi * h * h * h * h * h * h) * (h - r); }
};

}  // namespace toughness::sph
