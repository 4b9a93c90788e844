#include "specimens/kfield.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

#include "core/voigt.hpp"

namespace toughness::specimens {

namespace {
using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;
}  // namespace

PlaneCompliance PlaneCompliance::isotropic(double E, double nu, bool plane_strain) {
  PlaneCompliance a;
  const double Ep = plane_strain ? E / (1.0 - nu * nu) : E;
  const double nup = plane_strain ? nu / (1.0 - nu) : nu;
  a.a11 = a.a22 = 1.0 / Ep;
  a.a12 = -nup / Ep;
  a.a66 = 2.0 * (1.0 + nup) / Ep;
  return a;
}

PlaneCompliance PlaneCompliance::rotated(double angle) const {
  // Transform the compliance as a 4th-order tensor in Voigt form with engineering shear: S' = T^-T S T^-1,
  // with T the stress transformation; equivalently S' = R S R^T for the strain transformation R.
  Eigen::Matrix3d S;
  S << a11, a12, a16, a12, a22, a26, a16, a26, a66;
  const Eigen::Matrix3d R = core::strain_rotation(angle);  // strain in the new axes = R * strain in the old
  const Eigen::Matrix3d Sp = R * S * R.transpose();
  PlaneCompliance o;
  o.a11 = Sp(0, 0);
  o.a22 = Sp(1, 1);
  o.a12 = Sp(0, 1);
  o.a66 = Sp(2, 2);
  o.a16 = Sp(0, 2);
  o.a26 = Sp(1, 2);
  return o;
}

CrackTipRoots crack_tip_roots(const PlaneCompliance& a) {
  Eigen::Matrix3d S;
  S << a.a11, a.a12, a.a16, a.a12, a.a22, a.a26, a.a16, a.a26, a.a66;
  if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(S).eigenvalues().minCoeff() <= 0.0)
    throw std::invalid_argument("crack-tip field: the compliance is not positive definite");
  // Companion matrix of mu^4 + c3 mu^3 + c2 mu^2 + c1 mu + c0 (divided by a11).
  const double c3 = -2.0 * a.a16 / a.a11, c2 = (2.0 * a.a12 + a.a66) / a.a11, c1 = -2.0 * a.a26 / a.a11,
               c0 = a.a22 / a.a11;
  Eigen::Matrix4d C = Eigen::Matrix4d::Zero();
  C(0, 3) = -c0;
  C(1, 3) = -c1;
  C(2, 3) = -c2;
  C(3, 3) = -c3;
  C(1, 0) = C(2, 1) = C(3, 2) = 1.0;
  const Eigen::Vector4cd ev = Eigen::EigenSolver<Eigen::Matrix4d>(C).eigenvalues();
  cd up[4];
  int n = 0;
  for (int k = 0; k < 4; ++k)
    if (ev[k].imag() > 0.0 && n < 2) up[n++] = ev[k];
  if (n < 2) {  // a double root on the axis can split slightly asymmetrically: take the two largest Im
    int i0 = 0, i1 = 1;
    for (int k = 0; k < 4; ++k)
      if (ev[k].imag() > ev[i0].imag()) i0 = k;
    for (int k = 0; k < 4; ++k)
      if (k != i0 && (i1 == i0 || ev[k].imag() > ev[i1].imag())) i1 = k;
    up[0] = {ev[i0].real(), std::abs(ev[i0].imag())};
    up[1] = {ev[i1].real(), std::abs(ev[i1].imag())};
  }
  CrackTipRoots r;
  r.mu1 = up[0];
  r.mu2 = up[1];
  r.near_isotropic = std::abs(r.mu1 - r.mu2) < 1e-6 * std::abs(r.mu1);
  for (int k = 0; k < 2; ++k) {
    const cd mu = k == 0 ? r.mu1 : r.mu2;
    const cd p = a.a11 * mu * mu + a.a12 - a.a16 * mu;
    const cd q = a.a12 * mu + a.a22 / mu - a.a26;
    (k == 0 ? r.p1 : r.p2) = p;
    (k == 0 ? r.q1 : r.q2) = q;
  }
  return r;
}

void crack_tip_displacement(const PlaneCompliance& a_in, double KI, double KII, double r, double theta, double& u,
                            double& v) {
  PlaneCompliance a = a_in;
  CrackTipRoots R = crack_tip_roots(a);
  if (R.near_isotropic) {
    a.a22 *= 1.0 + 1e-5;
    R = crack_tip_roots(a);
  }
  const double c = std::cos(theta), s = std::sin(theta);
  const cd z1 = std::sqrt(cd(c) + R.mu1 * s), z2 = std::sqrt(cd(c) + R.mu2 * s);
  const cd d = R.mu1 - R.mu2;
  const double f = std::sqrt(2.0 * r / kPi);
  const cd uI = (R.mu1 * R.p2 * z2 - R.mu2 * R.p1 * z1) / d;
  const cd vI = (R.mu1 * R.q2 * z2 - R.mu2 * R.q1 * z1) / d;
  const cd uII = (R.p2 * z2 - R.p1 * z1) / d;
  const cd vII = (R.q2 * z2 - R.q1 * z1) / d;
  u = f * (KI * uI.real() + KII * uII.real());
  v = f * (KI * vI.real() + KII * vII.real());
}

void williams_displacement(double E, double nu, bool plane_strain, double KI, double KII, double r, double theta,
                           double& u, double& v) {
  const double G = E / (2.0 * (1.0 + nu));
  const double kappa = plane_strain ? 3.0 - 4.0 * nu : (3.0 - nu) / (1.0 + nu);
  const double f = std::sqrt(r / (2.0 * kPi)) / (2.0 * G);
  const double ch = std::cos(theta / 2), sh = std::sin(theta / 2);
  u = f * (KI * ch * (kappa - 1.0 + 2.0 * sh * sh) + KII * sh * (kappa + 1.0 + 2.0 * ch * ch));
  v = f * (KI * sh * (kappa + 1.0 - 2.0 * ch * ch) - KII * ch * (kappa - 1.0 - 2.0 * sh * sh));
}

double energy_release_rate_anisotropic(const PlaneCompliance& a_in, double KI, double KII) {
  PlaneCompliance a = a_in;
  CrackTipRoots R = crack_tip_roots(a);
  // The formula itself is regular at mu1 = mu2 (no division by mu1 - mu2).
  const cd s = R.mu1 + R.mu2, p = R.mu1 * R.mu2;
  return -0.5 * KI * a.a22 * ((KI * s + KII) / p).imag() + 0.5 * KII * a.a11 * (KII * s + KI * p).imag();
}

double energy_release_rate_orthotropic_I(const PlaneCompliance& a, double KI) {
  return KI * KI * std::sqrt(a.a11 * a.a22 / 2.0) *
         std::sqrt(std::sqrt(a.a22 / a.a11) + (2.0 * a.a12 + a.a66) / (2.0 * a.a11));
}

double energy_release_rate_orthotropic_II(const PlaneCompliance& a, double KII) {
  return KII * KII * a.a11 / std::sqrt(2.0) *
         std::sqrt(std::sqrt(a.a22 / a.a11) + (2.0 * a.a12 + a.a66) / (2.0 * a.a11));
}

}  // namespace toughness::specimens
