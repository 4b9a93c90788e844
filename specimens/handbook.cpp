#include "specimens/handbook.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace toughness::specimens {

namespace {
constexpr double kPi = 3.14159265358979323846;
void require(bool ok, const char* what, double x) {
  if (!ok) throw std::invalid_argument(std::string(what) + ", found " + std::to_string(x));
}
}  // namespace

double senb_f(double x) {
  require(x > 0.0 && x < 1.0, "SE(B): a/W must lie in (0, 1)", x);
  return 3.0 * std::sqrt(x) * (1.99 - x * (1.0 - x) * (2.15 - 3.93 * x + 2.7 * x * x)) /
         (2.0 * (1.0 + 2.0 * x) * std::pow(1.0 - x, 1.5));
}

double sen4pb_F(double x) {
  require(x > 0.0 && x <= 0.6, "pure bending: a/W must lie in (0, 0.6] for Brown and Srawley's polynomial", x);
  return 1.122 + x * (-1.40 + x * (7.33 + x * (-13.08 + x * 14.0)));
}

double ct_f(double x) {
  require(x >= 0.2 && x < 1.0, "C(T): a/W must lie in [0.2, 1) for the ASTM E399 polynomial", x);
  return (2.0 + x) * (0.886 + 4.64 * x - 13.32 * x * x + 14.72 * x * x * x - 5.6 * x * x * x * x) /
         std::pow(1.0 - x, 1.5);
}

double dct_f(double x) {
  require(x >= 0.2 && x < 1.0, "DC(T): a/W must lie in [0.2, 1) for the ASTM E399 polynomial", x);
  return (2.0 + x) * (0.76 + 4.8 * x - 11.58 * x * x + 11.43 * x * x * x - 4.08 * x * x * x * x) /
         std::pow(1.0 - x, 1.5);
}

double sent_F(double x) {
  require(x > 0.0 && x < 1.0, "SENT: a/W must lie in (0, 1)", x);
  const double t = kPi * x / 2.0;
  const double s = 1.0 - std::sin(t);
  return std::sqrt(2.0 / (kPi * x) * std::tan(t)) * (0.752 + 2.02 * x + 0.37 * s * s * s) / std::cos(t);
}

double centre_crack_F(double a_over_b) {
  require(a_over_b > 0.0 && a_over_b < 1.0, "centre crack: a/b must lie in (0, 1)", a_over_b);
  return std::sqrt(1.0 / std::cos(kPi * a_over_b / 2.0));
}

double dcb_beam_G(double P, double a, double E, double B, double h) {
  require(a > 0.0 && E > 0.0 && B > 0.0 && h > 0.0, "DCB: a, E, B and h must be positive", a);
  return 12.0 * P * P * a * a / (E * B * B * h * h * h);
}

double dcb_root_rotation_chi(double E11, double E22, double G13) {
  require(E11 > 0.0 && E22 > 0.0 && G13 > 0.0, "DCB: the moduli E11, E22 and G13 must be positive", G13);
  const double Gamma = 1.18 * std::sqrt(E11 * E22) / G13, r = Gamma / (1.0 + Gamma);
  return std::sqrt(E11 / (11.0 * G13) * (3.0 - 2.0 * r * r));
}

}  // namespace toughness::specimens
