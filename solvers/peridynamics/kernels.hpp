#pragma once
// Point kernels of the peridynamic laws: one TOUGH_HD body per point, a gather over the point's own row
// of the CSR family, called by the host loops (forall) and by the CUDA instantiations alike.
//
// Each kernel writes its loop over the row out in full. A shared visitor (a lambda per kernel) reads
// better but made GCC 12 take 4 minutes and 15 GB to compile forces.cpp with -march=native.
//
// Views hold raw pointers only, so they copy to a device unchanged. Breaking is part of the kernel: a
// bond whose stretch exceeds s0 is marked broken in the point's own slot. The stretch of bond (i, j)
// is computed bitwise identically from both ends (xi and eta only change sign), so both slots of a
// bond break in the same pass, without any communication between the two points.
#include <cmath>
#include <cstdint>

#include "core/exec.hpp"
#include "peridynamics/laws/lps.hpp"
#include "peridynamics/laws/pmb.hpp"
#include "peridynamics/model.hpp"

namespace toughness::peridynamics {

struct FamilyView {
  const std::int64_t* row;
  const std::int32_t* neighbor;
  const std::uint16_t* bond;
  std::uint8_t* broken;
  const StencilBond* stencil;
  const double* volume;
  const double* scale;
  const std::uint8_t* no_fail;
};

inline FamilyView view_of(PdModel& m) {
  return {m.row.data(),     m.neighbor.data(), m.bond.data(),  m.broken.data(),
          m.stencil.data(), m.volume.data(),   m.scale.data(), m.no_fail.data()};
}

struct DisplacementView {
  const double* ux;
  const double* uy;
  const double* uz;  ///< unused in 2D
};

/// Current bond vector xi + eta of slot k of point i; returns its squared length. D = 2 ignores z.
template <int D>
TOUGH_HD inline double bond_vector(const StencilBond& sb, const DisplacementView& u, int i, int j, double& ex,
                                   double& ey, double& ez) {
  ex = sb.xi[0] + (u.ux[j] - u.ux[i]);
  ey = sb.xi[1] + (u.uy[j] - u.uy[i]);
  ez = D == 3 ? sb.xi[2] + (u.uz[j] - u.uz[i]) : 0.0;
  return ex * ex + ey * ey + ez * ez;
}

/// Breaking test without a square root: s > s0  <=>  r^2 > ((1 + s0) L)^2 = lim2 (per stencil entry).
/// Both ends of a bond compute the same r^2 bitwise, so they agree.
TOUGH_HD inline bool over_stretched(double r2, double lim2) { return r2 > lim2; }

/// The limit a bond with stencil entry k is tested against: lim2[k] where the bond may break (fracture on,
/// neither end a no-fail point), else +infinity, which no r^2 exceeds. lim2 is read only where used.
TOUGH_HD inline double break_limit(bool may_break, const double* lim2, int k) { return may_break ? lim2[k] : INFINITY; }

/// ((1 + s0) L)^2 per stencil entry (+infinity when s0 is).
inline std::vector<double> stretch_limits(const std::vector<StencilBond>& st, double s0) {
  std::vector<double> out(st.size());
  for (std::size_t k = 0; k < st.size(); ++k) {
    const double l = (1.0 + s0) * st[k].length;
    out[k] = std::isfinite(s0) ? l * l : INFINITY;
  }
  return out;
}

// ------------------------------------------------------------------------------------------------ PMB

/// Force density weight of an intact PMB bond, w, with f_i += w (xi + eta): c s beta V_j lambda_ij / r.
/// One expression for every loop that evaluates it, so all give bitwise the same sums.
TOUGH_HD inline double pmb_bond_weight(const PmbLaw& law, double r, const StencilBond& sb, double Vj, double si,
                                       double sj) {
  const double s = (r - sb.length) * sb.inv_length;
  return law.force(s) * sb.beta * Vj * (0.5 * (si + sj)) / r;
}

/// Force density on point i (fx, fy, fz) from its intact bonds; breaks over-stretched bonds when
/// `fracture`. Returns the number of slots of i broken by this call.
template <int D>
TOUGH_HD inline int pmb_point_force(const PmbLaw& law, const FamilyView& fam, const DisplacementView& u,
                                    const double* lim2, int i, bool fracture, double& fx, double& fy, double& fz) {
  double ax = 0.0, ay = 0.0, az = 0.0;
  int newly = 0;
  const bool fail_i = fracture && !fam.no_fail[i];
  const double scale_i = fam.scale[i];
  for (std::int64_t k = fam.row[i]; k < fam.row[i + 1]; ++k) {
    if (fam.broken[k]) continue;
    const int j = fam.neighbor[k];
    const StencilBond& sb = fam.stencil[fam.bond[k]];
    double ex, ey, ez;
    const double r2 = bond_vector<D>(sb, u, i, j, ex, ey, ez);
    const double r = std::sqrt(r2);
    if (over_stretched(r2, break_limit(fail_i && !fam.no_fail[j], lim2, fam.bond[k]))) {
      fam.broken[k] = 1;
      ++newly;
      continue;
    }
    const double w = pmb_bond_weight(law, r, sb, fam.volume[j], scale_i, fam.scale[j]);
    ax += w * ex;
    ay += w * ey;
    az += w * ez;
  }
  fx = ax;
  fy = ay;
  fz = az;
  return newly;
}

/// Energy density W_i = (1/2) sum_j w(s, L) beta V_j (intact bonds only).
template <int D>
TOUGH_HD inline double pmb_point_energy(const PmbLaw& law, const FamilyView& fam, const DisplacementView& u, int i) {
  double W = 0.0;
  for (std::int64_t k = fam.row[i]; k < fam.row[i + 1]; ++k) {
    if (fam.broken[k]) continue;
    const int j = fam.neighbor[k];
    const StencilBond& sb = fam.stencil[fam.bond[k]];
    double ex, ey, ez;
    const double r2 = bond_vector<D>(sb, u, i, j, ex, ey, ez);
    const double r = std::sqrt(r2);
    const double s = (r - sb.length) * sb.inv_length;
    W += law.micropotential(s, sb.length) * sb.beta * fam.volume[j] * 0.5 * (fam.scale[i] + fam.scale[j]);
  }
  return 0.5 * W;
}

/// Gershgorin bound of point i's row of the stiffness per unit volume: 2 sum_j c beta V_j / L. The
/// Silling-Askari stable step is 2 / sqrt(bound / rho).
TOUGH_HD inline double pmb_point_stiffness_bound(const PmbLaw& law, const FamilyView& fam, int i) {
  double k = 0.0;
  for (std::int64_t q = fam.row[i]; q < fam.row[i + 1]; ++q) {
    const int j = fam.neighbor[q];
    const StencilBond& sb = fam.stencil[fam.bond[q]];
    k += law.axial_stiffness(sb.length) * sb.beta * fam.volume[j] * 0.5 * (fam.scale[i] + fam.scale[j]);
  }
  return 2.0 * k;
}

// ------------------------------------------------------------------------------------------------ LPS

/// Per point: weighted volume m (reference, all bonds), B / m (0 for an empty family), dilatation theta,
/// the coefficient q = (d kappa theta - B S / m) / m of the force state, where
/// S = sum_intact omega L e^d v = theta (m - m~) / d and m~ is the intact weighted volume, and
/// bt = (B / m) theta / d, which the force pass reads instead of dividing by d per bond.
struct LpsPointView {
  const double* m;
  const double* bm;
  double* theta;
  double* q;
  double* bt;
};

TOUGH_HD inline double lps_weighted_volume(const LpsLaw& law, const FamilyView& fam, int i, bool intact_only) {
  double m = 0.0;
  for (std::int64_t k = fam.row[i]; k < fam.row[i + 1]; ++k) {
    if (intact_only && fam.broken[k]) continue;
    const StencilBond& sb = fam.stencil[fam.bond[k]];
    m += law.omega(sb.length) * sb.length * sb.length * sb.beta * fam.volume[fam.neighbor[k]];
  }
  return m;
}

/// theta and q of a point from its sums sum_intact omega L e v and sum_intact omega L^2 v.
template <int D>
TOUGH_HD inline void lps_finish_point(const LpsLaw& law, const LpsPointView& p, int i, double sum, double m_intact) {
  const double m = p.m[i];
  const double theta = m > 0.0 ? D * sum / m : 0.0;
  const double S = theta * (m - m_intact) / D;
  p.theta[i] = theta;
  p.q[i] = m > 0.0 ? (D * law.kappa * theta - law.B * S / m) / m : 0.0;
  p.bt[i] = p.bm[i] * theta / D;
}

/// One bond of point i in pass 1, for the per-point gather and the structured tile path alike: r2 is its
/// current squared length, om = omega(L) (the caller hoists it), Vj the neighbour's volume and lim2 the
/// limit of break_limit. Returns whether the bond breaks now; otherwise adds its weighted extension
/// omega L beta V_j e to sum and omega L beta V_j L to m_intact, beta being the partial-volume factor.
/// A bond that breaks, or a tile lane that is off (`on` false), adds 0.0: the sums start at +0.0 and so
/// stay bitwise as skipping it leaves them, and the tile's lanes need no branch.
TOUGH_HD inline bool lps_dilatation_bond(const StencilBond& sb, double om, double Vj, double r2, double lim2, bool on,
                                         double& sum, double& m_intact) {
  const bool over = over_stretched(r2, lim2);
  const double wv = om * sb.length * sb.beta * Vj;
  const double e = std::sqrt(r2) - sb.length;
  sum += (over || !on) ? 0.0 : wv * e;
  m_intact += (over || !on) ? 0.0 : wv * sb.length;
  return over;
}

/// Pass 1: breaks over-stretched bonds of i, then its dilatation and force-state coefficient.
template <int D>
TOUGH_HD inline int lps_point_dilatation(const LpsLaw& law, const FamilyView& fam, const DisplacementView& u,
                                         const LpsPointView& p, const double* lim2, int i, bool fracture) {
  int newly = 0;
  const bool fail_i = fracture && !fam.no_fail[i];
  double sum = 0.0, m_intact = 0.0;
  for (std::int64_t k = fam.row[i]; k < fam.row[i + 1]; ++k) {
    if (fam.broken[k]) continue;
    const int j = fam.neighbor[k];
    const StencilBond& sb = fam.stencil[fam.bond[k]];
    double ex, ey, ez;
    const double r2 = bond_vector<D>(sb, u, i, j, ex, ey, ez);
    const double l2 = break_limit(fail_i && !fam.no_fail[j], lim2, fam.bond[k]);
    if (lps_dilatation_bond(sb, law.omega(sb.length), fam.volume[j], r2, l2, true, sum, m_intact)) {
      fam.broken[k] = 1;
      ++newly;
    }
  }
  lps_finish_point<D>(law, p, i, sum, m_intact);
  return newly;
}

/// Weight w of an intact LPS bond, f_i += w (xi + eta): (t_ij + t_ji) beta V_j / r with
/// t_ij = q_i omega L + (B / m_i) omega (e - theta_i L / d), summed over both ends as
/// omega ((q_i + q_j) L + (b_i + b_j) e - (bt_i + bt_j) L), b = B / m, bt = b theta / d.
TOUGH_HD inline double lps_bond_weight(const LpsLaw& law, double r, const StencilBond& sb, double Vj, double qi,
                                       double qj, double bi, double bj, double bti, double btj) {
  const double e = r - sb.length;
  const double t = law.omega(sb.length) * ((qi + qj) * sb.length + (bi + bj) * e - (bti + btj) * sb.length);
  return t * sb.beta * Vj / r;
}

/// Pass 2: f_i = sum_j (t_ij + t_ji) beta V_j M_ij.
template <int D>
TOUGH_HD inline void lps_point_force(const LpsLaw& law, const FamilyView& fam, const DisplacementView& u,
                                     const LpsPointView& p, int i, double& fx, double& fy, double& fz) {
  double ax = 0.0, ay = 0.0, az = 0.0;
  const double qi = p.q[i], ti = p.bt[i], bi = p.bm[i];
  for (std::int64_t k = fam.row[i]; k < fam.row[i + 1]; ++k) {
    if (fam.broken[k]) continue;
    const int j = fam.neighbor[k];
    const StencilBond& sb = fam.stencil[fam.bond[k]];
    double ex, ey, ez;
    const double r = std::sqrt(bond_vector<D>(sb, u, i, j, ex, ey, ez));
    const double w = lps_bond_weight(law, r, sb, fam.volume[j], qi, p.q[j], bi, p.bm[j], ti, p.bt[j]);
    ax += w * ex;
    ay += w * ey;
    az += w * ez;
  }
  fx = ax;
  fy = ay;
  fz = az;
}

/// W_i = kappa theta_i^2 / 2 + (B / (2 m_i)) sum_intact omega (e^d)^2 beta V_j (needs pass 1's theta).
template <int D>
TOUGH_HD inline double lps_point_energy(const LpsLaw& law, const FamilyView& fam, const DisplacementView& u,
                                        const LpsPointView& p, int i) {
  const double ti = p.theta[i];
  double dev = 0.0;
  for (std::int64_t k = fam.row[i]; k < fam.row[i + 1]; ++k) {
    if (fam.broken[k]) continue;
    const int j = fam.neighbor[k];
    const StencilBond& sb = fam.stencil[fam.bond[k]];
    double ex, ey, ez;
    const double r2 = bond_vector<D>(sb, u, i, j, ex, ey, ez);
    const double r = std::sqrt(r2);
    const double ed = (r - sb.length) - ti * sb.length / D;
    dev += law.omega(sb.length) * ed * ed * sb.beta * fam.volume[j];
  }
  const double m = p.m[i];
  return 0.5 * law.kappa * ti * ti + (m > 0.0 ? 0.5 * law.B / m * dev : 0.0);
}

/// Gershgorin bound of the linearised LPS stiffness row of point i (per unit volume):
///   2 sum_j B omega (1/m_i + 1/m_j) v_j + 2 |A| g_i^2 / d + 2 |A| sum_j omega L v_j g_j / m_j,
/// A = d kappa - B / d, g_i = (d / m_i) sum_j omega L v_j (the dilatation's sensitivity). g must hold g_j.
template <int D>
TOUGH_HD inline double lps_point_stiffness_bound(const LpsLaw& law, const FamilyView& fam, const double* m,
                                                 const double* g, int i) {
  const double A = std::fabs(D * law.kappa - law.B / D);
  double direct = 0.0, cross = 0.0;
  for (std::int64_t k = fam.row[i]; k < fam.row[i + 1]; ++k) {
    const int j = fam.neighbor[k];
    const StencilBond& sb = fam.stencil[fam.bond[k]];
    const double om = law.omega(sb.length), v = sb.beta * fam.volume[j];
    direct += law.B * om * (1.0 / m[i] + 1.0 / m[j]) * v;  // d t / d e of the deviatoric part
    cross += om * sb.length * v * g[j] / m[j];
  }
  return 2.0 * direct + 2.0 * A * g[i] * g[i] / D + 2.0 * A * cross;
}

}  // namespace toughness::peridynamics
