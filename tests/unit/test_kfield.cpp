// The anisotropic crack-tip field of the K-field boundary layer: it reduces to Williams's isotropic field,
// its J-integral equals the Sih-Paris-Irwin energy release rate (an independent numerical contour
// integral over the displacement field alone), and the general G equals the orthotropic closed form.
// Also the handbook K factors of the standard specimens.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "specimens/handbook.hpp"
#include "specimens/kfield.hpp"
#include "specimens/standard.hpp"

using namespace toughness::specimens;

namespace {

/// J = integral over a circle of radius R of (W n_x - t . du/dx) ds, with the displacement gradient from
/// central differences of crack_tip_displacement and the stress from the stiffness S^-1.
double j_integral(const PlaneCompliance& a, double KI, double KII, double R, int n) {
  Eigen::Matrix3d S;
  S << a.a11, a.a12, a.a16, a.a12, a.a22, a.a26, a.a16, a.a26, a.a66;
  const Eigen::Matrix3d C = S.inverse();
  auto disp = [&](double x, double y, double& u, double& v) {
    crack_tip_displacement(a, KI, KII, std::hypot(x, y), std::atan2(y, x), u, v);
  };
  const double h = 1e-6 * R;
  double J = 0.0;
  for (int k = 0; k < n; ++k) {
    const double th = -M_PI + (k + 0.5) * 2 * M_PI / n;
    const double x = R * std::cos(th), y = R * std::sin(th);
    double u1, v1, u2, v2, u3, v3, u4, v4;
    disp(x + h, y, u1, v1);
    disp(x - h, y, u2, v2);
    disp(x, y + h, u3, v3);
    disp(x, y - h, u4, v4);
    const double ux = (u1 - u2) / (2 * h), vx = (v1 - v2) / (2 * h), uy = (u3 - u4) / (2 * h), vy = (v3 - v4) / (2 * h);
    const Eigen::Vector3d eps(ux, vy, uy + vx);
    const Eigen::Vector3d sig = C * eps;
    const double W = 0.5 * sig.dot(eps);
    const double nx = std::cos(th), ny = std::sin(th);
    const double tx = sig[0] * nx + sig[2] * ny, ty = sig[2] * nx + sig[1] * ny;
    J += (W * nx - tx * ux - ty * vx) * R * 2 * M_PI / n;
  }
  return J;
}

PlaneCompliance orthotropic(double E1, double E2, double G12, double nu12) {
  PlaneCompliance a;
  a.a11 = 1 / E1;
  a.a22 = 1 / E2;
  a.a12 = -nu12 / E1;
  a.a66 = 1 / G12;
  return a;
}

}  // namespace

TEST(KField, IsotropicLimitIsWilliamsAndGIsKSquaredOverE) {
  const double E = 70e9, nu = 0.3, KI = 1e6, KII = 0.4e6;
  for (const bool strain : {false, true}) {
    const PlaneCompliance a = PlaneCompliance::isotropic(E, nu, strain);
    const double Ep = strain ? E / (1 - nu * nu) : E;
    EXPECT_NEAR(energy_release_rate_anisotropic(a, KI, 0), KI * KI / Ep, 1e-9 * KI * KI / Ep);
    EXPECT_NEAR(energy_release_rate_anisotropic(a, 0, KII), KII * KII / Ep, 1e-9 * KII * KII / Ep);
    for (double th : {-3.1, -2.0, -0.5, 0.0, 0.7, 1.9, 3.1})
      for (double r : {1e-6, 1e-3}) {
        double u, v, uw, vw;
        crack_tip_displacement(a, KI, KII, r, th, u, v);
        williams_displacement(E, nu, strain, KI, KII, r, th, uw, vw);
        const double scale = std::hypot(uw, vw);
        // The closed form is 0/0 at isotropy; it is evaluated at a22 (1 + 1e-5): error O(1e-5).
        EXPECT_NEAR(u, uw, 5e-5 * scale) << "theta " << th << (strain ? " plane strain" : " plane stress");
        EXPECT_NEAR(v, vw, 5e-5 * scale) << "theta " << th;
      }
  }
}

TEST(KField, JIntegralOfTheFieldEqualsSihParisIrwin) {
  // A strongly orthotropic solid (a layered composite), turned by 30 degrees so that a16, a26 != 0, in
  // mixed mode. The contour integral uses only the displacement field and the compliance.
  const PlaneCompliance a = orthotropic(100e9, 10e9, 4e9, 0.3).rotated(30.0 * M_PI / 180.0);
  ASSERT_GT(std::abs(a.a16), 1e-13);
  const double KI = 1e6, KII = 0.5e6;
  const double G = energy_release_rate_anisotropic(a, KI, KII);
  for (double R : {1e-4, 1.0}) EXPECT_NEAR(j_integral(a, KI, KII, R, 4000), G, 1e-5 * G) << "R " << R;
  // Path independence with the pure modes too.
  EXPECT_NEAR(j_integral(a, KI, 0, 0.3, 4000), energy_release_rate_anisotropic(a, KI, 0), 1e-5 * G);
  EXPECT_NEAR(j_integral(a, 0, KII, 0.3, 4000), energy_release_rate_anisotropic(a, 0, KII), 1e-5 * G);
}

TEST(KField, GeneralGEqualsTheOrthotropicClosedForm) {
  for (const auto& a :
       {orthotropic(100e9, 10e9, 4e9, 0.3), orthotropic(10e9, 100e9, 4e9, 0.03), orthotropic(50e9, 45e9, 30e9, 0.2)}) {
    const double KI = 2e6, KII = 0.7e6;
    EXPECT_NEAR(energy_release_rate_anisotropic(a, KI, 0), energy_release_rate_orthotropic_I(a, KI),
                1e-10 * energy_release_rate_orthotropic_I(a, KI));
    EXPECT_NEAR(energy_release_rate_anisotropic(a, 0, KII), energy_release_rate_orthotropic_II(a, KII),
                1e-10 * energy_release_rate_orthotropic_II(a, KII));
    // No mode coupling along a symmetry axis.
    EXPECT_NEAR(energy_release_rate_anisotropic(a, KI, KII),
                energy_release_rate_orthotropic_I(a, KI) + energy_release_rate_orthotropic_II(a, KII),
                1e-10 * energy_release_rate_orthotropic_I(a, KI));
    EXPECT_NEAR(j_integral(a, KI, KII, 1.0, 4000), energy_release_rate_anisotropic(a, KI, KII),
                1e-5 * energy_release_rate_anisotropic(a, KI, KII));
  }
}

TEST(KField, RotationAndBadCompliance) {
  const PlaneCompliance a = orthotropic(100e9, 10e9, 4e9, 0.3);
  const PlaneCompliance b = a.rotated(M_PI / 2);
  EXPECT_NEAR(b.a11, a.a22, 1e-12 * a.a22);
  EXPECT_NEAR(b.a22, a.a11, 1e-12 * a.a22);
  EXPECT_NEAR(b.a66, a.a66, 1e-12 * a.a66);
  EXPECT_NEAR(b.a16, 0.0, 1e-12 * a.a22);
  PlaneCompliance bad = a;
  bad.a12 = -2 * std::sqrt(a.a11 * a.a22);
  EXPECT_THROW(crack_tip_roots(bad), std::invalid_argument);
}

// Values quoted in docs/physics.md section 3 and the limits of the handbook formulas.
TEST(Handbook, ReferenceValuesAndLimits) {
  EXPECT_NEAR(senb_f(0.5), 2.6625, 5e-4);
  EXPECT_NEAR(ct_f(0.5), 9.659, 5e-3);
  EXPECT_NEAR(sent_F(0.5), 2.827, 2e-3);
  EXPECT_NEAR(sent_F(1e-6), 1.122, 1e-3);        // the edge-crack limit
  EXPECT_NEAR(centre_crack_F(1e-6), 1.0, 1e-9);  // Griffith's crack in an infinite plate
  EXPECT_NEAR(dcb_beam_G(10.0, 0.05, 70e9, 0.01, 0.005), 12 * 100 * 0.0025 / (70e9 * 1e-4 * 1.25e-7), 1e-9);
  EXPECT_THROW(senb_f(0.0), std::invalid_argument);
  EXPECT_THROW(senb_f(1.0), std::invalid_argument);
  EXPECT_THROW(ct_f(0.1), std::invalid_argument);
  EXPECT_THROW(sent_F(1.2), std::invalid_argument);
  EXPECT_THROW(centre_crack_F(-0.1), std::invalid_argument);
}

// The pure-bending edge crack (SEN(4PB)): the edge-crack limit 1.122; by hand at x = 0.5,
// 1.122 - 0.70 + 1.8325 - 1.635 + 0.875 = 1.4945; against Tada's closed form for the same case,
// sqrt((2 / (pi x)) tan(pi x / 2)) [0.923 + 0.199 (1 - sin(pi x / 2))^4] / cos(pi x / 2), quoted at 0.5 %,
// within the 2.2 % the two fits differ by (largest near x = 0.3); the range ends at 0.6.
TEST(Handbook, PureBendingEdgeCrack) {
  EXPECT_NEAR(sen4pb_F(1e-9), 1.122, 1e-8);
  EXPECT_NEAR(sen4pb_F(0.5), 1.4945, 1e-12);
  for (double x = 0.05; x <= 0.6; x += 0.05) {
    const double t = M_PI * x / 2, s = 1.0 - std::sin(t);
    const double tada = std::sqrt(2.0 / (M_PI * x) * std::tan(t)) * (0.923 + 0.199 * s * s * s * s) / std::cos(t);
    EXPECT_NEAR(sen4pb_F(x) / tada, 1.0, 0.025) << x;
  }
  // the beam's K / P = 6 M / (P B W^2) sqrt(pi a) F with M = P (S - S_i) / 4: at W = B = 1, S = 4, S_i = 2,
  // a = 0.5 by hand 3 sqrt(pi / 2) 1.4945 = 5.6195; load points nearer the crack than W: none
  StandardParameters p;
  p.type = StandardType::sen4pb;
  p.width = 1.0;
  p.span = 4.0;
  p.inner_span = 2.0;
  EXPECT_NEAR(handbook_k_per_load(p, 0.5), 3.0 * std::sqrt(M_PI / 2) * 1.4945, 1e-12);
  p.inner_span = 1.9;
  EXPECT_TRUE(std::isnan(handbook_k_per_load(p, 0.5)));
  EXPECT_THROW(sen4pb_F(0.0), std::invalid_argument);
  EXPECT_THROW(sen4pb_F(0.61), std::invalid_argument);
}

// ASTM E399's DC(T) polynomial: at a/W = 0.5 by hand 2.5 (0.76 + 2.4 - 2.895 + 1.42875 - 0.255) / 0.5^1.5
// = 10.1735, above the C(T)'s 9.66 at the same a/W (the disk has less material beside the crack);
// no value below a/W = 0.2.
TEST(Handbook, DiskCompactTension) {
  EXPECT_NEAR(dct_f(0.5), 2.5 * 1.43875 / std::pow(0.5, 1.5), 1e-12);
  EXPECT_NEAR(dct_f(0.5), 10.1735, 1e-4);
  EXPECT_GT(dct_f(0.5), ct_f(0.5));
  EXPECT_THROW(dct_f(0.19), std::invalid_argument);
  StandardParameters p;
  p.type = StandardType::dct;
  p.width = 2.0;
  p.thickness = 0.5;
  EXPECT_NEAR(handbook_k_per_load(p, 1.0), dct_f(0.5) / (0.5 * std::sqrt(2.0)), 1e-12);
  EXPECT_TRUE(std::isnan(handbook_k_per_load(p, 0.3)));
}

// Williams's root-rotation length of an orthotropic DCB. Isotropic, nu = 0.3 (G = E / 2.6): by hand
// Gamma = 3.068, chi = sqrt(2.6 / 11 (3 - 2 (Gamma / (1 + Gamma))^2)) = 0.6635, within 4 % of the
// beam-on-elastic-foundation value (1/6)^(1/4) = 0.639 (a peer model without shear). A shear-compliant
// arm (E / G = 1e4) tends to the Timoshenko shear term sqrt(E / (11 G)), to O(1 / Gamma).
TEST(Handbook, DcbRootRotationCorrection) {
  EXPECT_NEAR(dcb_root_rotation_chi(1.0, 1.0, 1.0 / 2.6), 0.6635, 1e-4);
  EXPECT_NEAR(dcb_root_rotation_chi(1.0, 1.0, 1.0 / 2.6) / std::pow(1.0 / 6.0, 0.25), 1.0, 0.04);
  EXPECT_NEAR(dcb_root_rotation_chi(1e4, 1e4, 1.0) / std::sqrt(1e4 / 11.0), 1.0, 1e-3);
  EXPECT_THROW(dcb_root_rotation_chi(1.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(dcb_root_rotation_chi(-1.0, 1.0, 1.0), std::invalid_argument);
}
