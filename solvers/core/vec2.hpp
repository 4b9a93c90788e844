#pragma once
// Minimal 2D vector and rotation algebra for kernels (TOUGH_HD, no allocation).
#include <cmath>

#include "exec.hpp"

namespace toughness::core {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

TOUGH_HD inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
TOUGH_HD inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
TOUGH_HD inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
TOUGH_HD inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
/// Quarter turn J v = (-v.y, v.x): dR(theta)/dtheta = R(theta) J.
TOUGH_HD inline Vec2 perp(Vec2 a) { return {-a.y, a.x}; }

/// Rotation by angle theta given its cosine and sine.
struct Rot2 {
  double c = 1.0;
  double s = 0.0;
  TOUGH_HD static Rot2 of(double theta) { return {std::cos(theta), std::sin(theta)}; }
  TOUGH_HD Vec2 operator*(Vec2 v) const { return {c * v.x - s * v.y, s * v.x + c * v.y}; }
};

/// R(theta) - I, with cos(theta) - 1 = -2 sin^2(theta/2) so that small rotations keep full relative
/// precision (no cancellation against the identity).
struct Rot2MinusI {
  double cm1 = 0.0;
  double s = 0.0;
  TOUGH_HD static Rot2MinusI of(double theta) {
    const double h = std::sin(0.5 * theta);
    return {-2.0 * h * h, std::sin(theta)};
  }
  TOUGH_HD Vec2 operator*(Vec2 v) const { return {cm1 * v.x - s * v.y, s * v.x + cm1 * v.y}; }
};

/// R(theta) and R(theta) - I together, from one sine and cosine of the half angle (sin theta =
/// 2 sin(theta/2) cos(theta/2), cos theta - 1 = -2 sin^2(theta/2)): a kernel that needs both for the same
/// angle pays one trigonometric evaluation instead of three.
struct Rotation {
  Rot2 R;
  Rot2MinusI RmI;
  TOUGH_HD static Rotation of(double theta) {
    const double x = 0.5 * theta;
    double h, ch;
    if (std::fabs(x) <= 0.05) {
      // the rotations of a loaded specimen are small: Taylor series to x^9 and x^10, whose remainders
      // (|x|^11 / 11!, x^12 / 12!) are below 1e-20 relative here, are several times cheaper than libm
      const double x2 = x * x;
      h = x * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0 * (1.0 - x2 / 72.0))));
      ch = 1.0 - x2 / 2.0 * (1.0 - x2 / 12.0 * (1.0 - x2 / 30.0 * (1.0 - x2 / 56.0 * (1.0 - x2 / 90.0))));
    } else {
      h = std::sin(x);
      ch = std::cos(x);
    }
    const double s = 2.0 * h * ch, cm1 = -2.0 * h * h;
    return {{1.0 + cm1, s}, {cm1, s}};
  }
};

}  // namespace toughness::core
