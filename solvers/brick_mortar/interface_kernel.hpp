#pragma once
// Energy, gradient and Hessian of one mortar interface between two rigid bricks, for any law with the
// interface of laws/linear_elastic.hpp. No loops over interfaces here: the loops are in assembly.hpp.
//
// Kinematics with exact rigid rotation. For a material point pair at Gauss coordinate xi, brick a's point
// sits at arm r_a(xi) from its centre and brick b's at r_b(xi). With DOFs q = (u_a, v_a, th_a, u_b, v_b, th_b)
//   D(q) = (c_b - c_a) + (u_b - u_a) + R(th_b) r_b - R(th_a) r_a        (deformed vector across the joint)
//   g(q) = R(phi) D - D0,   phi = -(th_a + th_b) / 2,   D0 = D(0)  (evaluated as (R - I) D0 + R (D - D0))
// g is the joint's gap measured in the frame co-rotated with the mean rotation, so any rigid motion of the
// pair gives g = 0 exactly (D = R(th) D0 when th_a = th_b = th). Opening dn = n.g, sliding dt = t.g with
// the reference normal n and tangent t = (n_y, -n_x).
//
// Derivatives (J is the quarter turn, dR/dth = R J; D_i = dD/dq_i; phi_i = dphi/dq_i = -1/2 for rotations):
//   g_i  = R J D phi_i + R D_i
//   g_ij = -R D phi_i phi_j + R J (phi_i D_j + phi_j D_i) + R D_ij,
//   D_ij nonzero only for th_a th_a: +R(th_a) r_a, and th_b th_b: -R(th_b) r_b.
#include "brick_mortar/laws/law_state.hpp"
#include "core/exec.hpp"
#include "core/gauss.hpp"
#include "core/vec2.hpp"

namespace toughness::brick_mortar {

using core::Rot2;
using core::Vec2;

/// Geometry of one interface as a kernel sees it.
struct InterfaceGeometry {
  Vec2 d0;        ///< c_b - c_a, reference centre difference
  Vec2 ra0, ra1;  ///< arms on brick a at xi = -1, +1
  Vec2 rb0, rb1;  ///< arms on brick b at xi = -1, +1
  Vec2 n;         ///< reference unit normal a -> b
  double scale;   ///< out-of-plane thickness B times half the interface length: Gauss weight factor
};

/// Gap at one Gauss point with everything its first and second derivatives need.
struct GapJet {
  Vec2 g;         ///< gap in the co-rotated frame
  Vec2 dg[6];     ///< dg/dq
  Vec2 D;         ///< deformed vector across the joint
  Vec2 Rra, Rrb;  ///< rotated arms R(th_a) r_a, R(th_b) r_b
  Rot2 R;         ///< R(phi), phi = -(th_a + th_b)/2
};

TOUGH_HD inline Vec2 lerp_arm(Vec2 r0, Vec2 r1, double xi) { return 0.5 * (1.0 - xi) * r0 + 0.5 * (1.0 + xi) * r1; }

/// The rotations of one interface: of brick a, of brick b and the mean -(th_a + th_b)/2. They do not
/// depend on the Gauss point, so a kernel computes them once per interface.
struct JointRotations {
  core::Rotation a, b, phi;
  TOUGH_HD static JointRotations of(const double* qa, const double* qb) {
    return {core::Rotation::of(qa[2]), core::Rotation::of(qb[2]), core::Rotation::of(-0.5 * (qa[2] + qb[2]))};
  }
};

/// Gap g and dg/dq at Gauss coordinate xi. qa, qb: (u, v, theta) of bricks a and b; jr their rotations.
TOUGH_HD inline GapJet gap_jet(const InterfaceGeometry& ig, double xi, const double* qa, const double* qb,
                               const JointRotations& jr) {
  const Vec2 ra = lerp_arm(ig.ra0, ig.ra1, xi), rb = lerp_arm(ig.rb0, ig.rb1, xi);
  GapJet k;
  k.Rra = jr.a.R * ra;
  k.Rrb = jr.b.R * rb;
  // D = D0 + inner with the reference gap D0 = d0 + rb - ra; g = R D - D0 = (R - I) D0 + R inner. Each
  // term is small and computed without cancelling against the (much longer) centre distance d0, so the
  // gap, and with it the out-of-balance force, has full relative precision.
  const Vec2 D0 = ig.d0 + rb - ra;
  const Vec2 inner = Vec2{qb[0] - qa[0], qb[1] - qa[1]} + jr.b.RmI * rb - jr.a.RmI * ra;
  k.D = D0 + inner;
  k.R = jr.phi.R;
  k.g = jr.phi.RmI * D0 + k.R * inner;
  const Vec2 half_RJD = 0.5 * (k.R * core::perp(k.D));
  k.dg[0] = k.R * Vec2{-1.0, 0.0};
  k.dg[1] = k.R * Vec2{0.0, -1.0};
  k.dg[2] = -1.0 * (k.R * core::perp(k.Rra)) - half_RJD;
  k.dg[3] = k.R * Vec2{1.0, 0.0};
  k.dg[4] = k.R * Vec2{0.0, 1.0};
  k.dg[5] = k.R * core::perp(k.Rrb) - half_RJD;
  return k;
}

/// dD/dq_i (constant for translations, arm-dependent for rotations).
TOUGH_HD inline Vec2 dD(const GapJet& k, int i) {
  switch (i) {
    case 0:
      return {-1.0, 0.0};
    case 1:
      return {0.0, -1.0};
    case 2:
      return -1.0 * core::perp(k.Rra);
    case 3:
      return {1.0, 0.0};
    case 4:
      return {0.0, 1.0};
    default:
      return core::perp(k.Rrb);
  }
}

/// History of Gauss point p; `st` may be null for a law without history.
TOUGH_HD inline LawState state_at(const LawState* st, int p) { return st ? st[p] : LawState{}; }

template <class Law>
TOUGH_HD double interface_energy(const Law& law, const InterfaceGeometry& ig, const core::GaussRule& rule,
                                 const double* qa, const double* qb, const LawState* st = nullptr) {
  const Vec2 t{ig.n.y, -ig.n.x};
  double e = 0.0;
  const JointRotations jr = JointRotations::of(qa, qb);
  for (int p = 0; p < rule.n; ++p) {
    const GapJet jet = gap_jet(ig, rule.xi[p], qa, qb, jr);
    e += rule.w[p] * law.energy(dot(ig.n, jet.g), dot(t, jet.g), state_at(st, p));
  }
  return ig.scale * e;
}

/// Energy and its gradient with respect to (q_a, q_b), written to grad[6].
template <class Law>
TOUGH_HD double interface_gradient(const Law& law, const InterfaceGeometry& ig, const core::GaussRule& rule,
                                   const double* qa, const double* qb, double* grad, const LawState* st = nullptr) {
  const Vec2 t{ig.n.y, -ig.n.x};
  double e = 0.0;
  for (int i = 0; i < 6; ++i) grad[i] = 0.0;
  const JointRotations jr = JointRotations::of(qa, qb);
  for (int p = 0; p < rule.n; ++p) {
    const GapJet jet = gap_jet(ig, rule.xi[p], qa, qb, jr);
    const double dn = dot(ig.n, jet.g), dt = dot(t, jet.g);
    double tn = 0.0, tt = 0.0;
    const LawState sp = state_at(st, p);
    law.traction(dn, dt, sp, tn, tt);
    const Vec2 T = tn * ig.n + tt * t;
    const double w = rule.w[p] * ig.scale;
    e += w * law.energy(dn, dt, sp);
    for (int i = 0; i < 6; ++i) grad[i] += w * dot(T, jet.dg[i]);
  }
  return e;
}

/// Hessian with respect to (q_a, q_b), row-major into H[36]: the law's tangent term plus the traction
/// times the curvature of the rotation kinematics (zero in the reference state). With `secant` the law's
/// secant_tangent replaces its tangent (a positive semi-definite approximation for softening points).
template <class Law>
TOUGH_HD void interface_hessian(const Law& law, const InterfaceGeometry& ig, const core::GaussRule& rule,
                                const double* qa, const double* qb, double* H, const LawState* st = nullptr,
                                bool secant = false) {
  const Vec2 t{ig.n.y, -ig.n.x};
  for (int i = 0; i < 36; ++i) H[i] = 0.0;
  const JointRotations jr = JointRotations::of(qa, qb);
  for (int p = 0; p < rule.n; ++p) {
    const GapJet k = gap_jet(ig, rule.xi[p], qa, qb, jr);
    const double dn = dot(ig.n, k.g), dt = dot(t, k.g);
    double tn, tt, cnn, cnt, ctt;
    const LawState sp = state_at(st, p);
    law.traction(dn, dt, sp, tn, tt);
    if (secant)
      law.secant_tangent(dn, dt, sp, cnn, cnt, ctt);
    else
      law.tangent(dn, dt, sp, cnn, cnt, ctt);
    const double w = rule.w[p] * ig.scale;
    double gn[6], gt[6];
    for (int i = 0; i < 6; ++i) {
      gn[i] = dot(ig.n, k.dg[i]);
      gt[i] = dot(t, k.dg[i]);
    }
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        H[6 * i + j] += w * (cnn * gn[i] * gn[j] + cnt * (gn[i] * gt[j] + gt[i] * gn[j]) + ctt * gt[i] * gt[j]);
    if (tn == 0.0 && tt == 0.0) continue;
    // Curvature term T . g_ij (see file comment); g is affine in the translations, so only pairs that
    // involve a rotation contribute.
    const Vec2 T = tn * ig.n + tt * t;
    const Vec2 RD = k.R * k.D;
    const double phi[6] = {0.0, 0.0, -0.5, 0.0, 0.0, -0.5};
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j) {
        if (phi[i] == 0.0 && phi[j] == 0.0) continue;
        Vec2 gij = (-phi[i] * phi[j]) * RD + k.R * core::perp(phi[i] * dD(k, j) + phi[j] * dD(k, i));
        if (i == 2 && j == 2) gij = gij + k.R * k.Rra;
        if (i == 5 && j == 5) gij = gij - k.R * k.Rrb;
        H[6 * i + j] += w * dot(T, gij);
      }
    }
  }
}

/// Opening and sliding (dn, dt) at every Gauss point, written to dn[rule.n], dt[rule.n].
TOUGH_HD inline void interface_gaps(const InterfaceGeometry& ig, const core::GaussRule& rule, const double* qa,
                                    const double* qb, double* dn, double* dt) {
  const Vec2 t{ig.n.y, -ig.n.x};
  const JointRotations jr = JointRotations::of(qa, qb);
  for (int p = 0; p < rule.n; ++p) {
    const GapJet jet = gap_jet(ig, rule.xi[p], qa, qb, jr);
    dn[p] = dot(ig.n, jet.g);
    dt[p] = dot(t, jet.g);
  }
}

}  // namespace toughness::brick_mortar
