#pragma once
// Plane tensors in Voigt form with engineering shear, (xx, yy, xy).
#include <Eigen/Core>
#include <cmath>

namespace toughness::core {

/// The strain transformation for axes turned by `angle` [rad] counterclockwise: e' = T e, with the
/// engineering shear gamma_xy in the third place. A compliance transforms as S' = T S T^T, a stiffness as
/// C' = T^-T C T^-1 (energy invariance).
inline Eigen::Matrix3d strain_rotation(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix3d T;
  T << c * c, s * s, c * s, s * s, c * c, -c * s, -2 * c * s, 2 * c * s, c * c - s * s;
  return T;
}

}  // namespace toughness::core
