#pragma once
// Gauss-Legendre rules on [-1, 1], orders 1..5 (abscissae and weights from Abramowitz & Stegun 25.4.29).
#include <array>

namespace toughness::core {

inline constexpr int kMaxGaussPoints = 5;

struct GaussRule {
  int n = 0;
  std::array<double, kMaxGaussPoints> xi{};
  std::array<double, kMaxGaussPoints> w{};
};

/// Rule with n points; n outside [1, kMaxGaussPoints] returns a rule with n == 0.
constexpr GaussRule gauss_legendre(int n) {
  GaussRule r;
  switch (n) {
    case 1:
      r = {1, {0.0}, {2.0}};
      break;
    case 2:
      r = {2, {-0.5773502691896257645, 0.5773502691896257645}, {1.0, 1.0}};
      break;
    case 3:
      r = {3,
           {-0.7745966692414833770, 0.0, 0.7745966692414833770},
           {0.5555555555555555556, 0.8888888888888888889, 0.5555555555555555556}};
      break;
    case 4:
      r = {4,
           {-0.8611363115940525752, -0.3399810435848562648, 0.3399810435848562648, 0.8611363115940525752},
           {0.3478548451374538574, 0.6521451548625461426, 0.6521451548625461426, 0.3478548451374538574}};
      break;
    case 5:
      r = {5,
           {-0.9061798459386639928, -0.5384693101056830910, 0.0, 0.5384693101056830910, 0.9061798459386639928},
           {0.2369268850561890875, 0.4786286704993664680, 0.5688888888888888889, 0.4786286704993664680,
            0.2369268850561890875}};
      break;
    default:
      break;
  }
  return r;
}

}  // namespace toughness::core
