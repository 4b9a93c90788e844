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

}  // namespace toughness::core
