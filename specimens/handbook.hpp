#pragma once
// Handbook stress intensity factors of the standard specimens (docs/physics.md section 3), x = a / W.
// Each throws std::invalid_argument outside its range of validity, with the range in the message.
namespace toughness::specimens {

/// SE(B) three-point bend, S/W = 4: K = P S / (B W^1.5) f(x) (ASTM E399), 0 < x < 1.
double senb_f(double x);
/// Single edge crack in pure bending, moment M: K = sigma sqrt(pi a) F(x) with sigma = 6 M / (B W^2),
/// 0 < x <= 0.6. Tada, Paris and Irwin, The Stress Analysis of Cracks Handbook (single edge crack, pure
/// bending): Brown and Srawley's polynomial, accurate to 0.2 % for x <= 0.6. The SEN(4PB) between its load
/// points.
double sen4pb_F(double x);
/// C(T) compact tension: K = P / (B sqrt(W)) f(x) (ASTM E399), 0.2 <= x < 1.
double ct_f(double x);
/// DC(T) disk-shaped compact tension, D = 1.35 W: K = P / (B sqrt(W)) f(x) (ASTM E399), 0.2 <= x < 1.
double dct_f(double x);
/// SENT under uniform remote tension (Tada): K = sigma sqrt(pi a) F(x), 0 < x < 1.
double sent_F(double x);
/// Centre crack of half length a in a panel of half width b (Feddersen): K = sigma sqrt(pi a) sqrt(sec(pi a / 2 b)),
/// 0 < a / b < 1; returns the factor sqrt(sec(pi a / (2 b))).
double centre_crack_F(double a_over_b);
/// DCB by beam theory: G = 12 P^2 a^2 / (E B^2 h^3) for arm thickness h, crack length a (from the load
/// line); with a + chi h for a (dcb_root_rotation_chi) the corrected beam theory.
double dcb_beam_G(double P, double a, double E, double B, double h);
/// Root-rotation correction of an orthotropic DCB, J. G. Williams, "End corrections for orthotropic DCB
/// specimens", Composites Science and Technology 35 (1989) 367-376: the arms bend as cantilevers built in
/// at a + chi h, with
///   chi = sqrt( E11 / (11 G13) [3 - 2 (Gamma / (1 + Gamma))^2] ),  Gamma = 1.18 sqrt(E11 E22) / G13,
/// E11 along the arms, E22 across them, G13 the shear modulus of the plane of bending. Isotropic
/// (nu = 0.3): chi = 0.66, near the beam-on-elastic-foundation value (1/6)^(1/4) = 0.64 of Kanninen; a
/// compliant shear modulus dominates it, chi -> sqrt(E11 / (11 G13)) (a Timoshenko arm's shear term).
double dcb_root_rotation_chi(double E11, double E22, double G13);

}  // namespace toughness::specimens
