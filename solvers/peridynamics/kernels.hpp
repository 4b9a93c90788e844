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

/// Current bond vector xi + eta = xi + (u_j - u_i) from both ends' displacements; returns its squared
/// length. R is double, or a SIMD vector of doubles for the host's tiles (the same operations in each lane,
/// so both give bitwise the same values). D = 2 ignores z.
template <int D, class R>
TOUGH_HD inline R bond_vector_of(const StencilBond& sb, R uxi, R uyi, R uzi, R uxj, R uyj, R uzj, R& ex, R& ey, R& ez) {
  ex = sb.xi[0] + (uxj - uxi);
  ey = sb.xi[1] + (uyj - uyi);
  ez = D == 3 ? sb.xi[2] + (uzj - uzi) : R(0.0);
  return ex * ex + ey * ey + ez * ez;
}

/// Current bond vector of the bond from point i to point j; returns its squared length.
template <int D>
TOUGH_HD inline double bond_vector(const StencilBond& sb, const DisplacementView& u, int i, int j, double& ex,
                                   double& ey, double& ez) {
  return bond_vector_of<D>(sb, u.ux[i], u.uy[i], D == 3 ? u.uz[i] : 0.0, u.ux[j], u.uy[j], D == 3 ? u.uz[j] : 0.0, ex,
                           ey, ez);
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
/// One expression for every loop that evaluates it (R: a double or a SIMD vector of them), so all give
/// bitwise the same sums.
template <class R>
TOUGH_HD inline R pmb_bond_weight(const PmbLaw& law, R r, const StencilBond& sb, R Vj, R si, R sj) {
  const R s = (r - sb.length) * sb.inv_length;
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
    if (over_stretched(r2, break_limit(fail_i && !fam.no_fail[j], lim2, fam.bond[k]))) {
      fam.broken[k] = 1;
      ++newly;
      continue;
    }
    const double w = pmb_bond_weight<double>(law, std::sqrt(r2), sb, fam.volume[j], scale_i, fam.scale[j]);
    ax += w * ex;
    ay += w * ey;
    az += w * ez;
  }
  fx = ax;
  fy = ay;
  fz = az;
  return newly;
}

/// The micropotential of an intact bond weighted for point i's sum, w(s, L) beta V_j lambda_ij (R: a double
/// or a SIMD vector of them).
template <class R>
TOUGH_HD inline R pmb_bond_energy(const PmbLaw& law, R r, const StencilBond& sb, R Vj, R si, R sj) {
  const R s = (r - sb.length) * sb.inv_length;
  return law.micropotential(s, sb.length) * sb.beta * Vj * 0.5 * (si + sj);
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
    const double r = std::sqrt(bond_vector<D>(sb, u, i, j, ex, ey, ez));
    W += pmb_bond_energy<double>(law, r, sb, fam.volume[j], fam.scale[i], fam.scale[j]);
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

/// Per point: weighted volume m (reference, all bonds), b = B / m (0 for an empty family), dilatation
/// theta, and a = q - b theta / d, where q = (d kappa theta - B S / m) / m is the coefficient of the force
/// state, S = sum_intact omega L e^d v = theta (m - m~) / d and m~ is the intact weighted volume. The
/// force pass reads a and b: t_ij + t_ji = omega ((a_i + a_j) L + (b_i + b_j) e).
struct LpsPointView {
  const double* m;
  const double* bm;
  double* theta;
  double* a;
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

/// theta and a of a point from its sums sum_intact omega L e v and sum_intact omega L^2 v.
template <int D>
TOUGH_HD inline void lps_finish_point(const LpsLaw& law, const LpsPointView& p, int i, double sum, double m_intact) {
  const double m = p.m[i];
  const double theta = m > 0.0 ? D * sum / m : 0.0;
  const double S = theta * (m - m_intact) / D;
  const double q = m > 0.0 ? (D * law.kappa * theta - law.B * S / m) / m : 0.0;
  p.theta[i] = theta;
  p.a[i] = q - p.bm[i] * theta / D;
}

/// The weights of a stencil entry's bond in the two passes: omega L beta in the dilatation and omega beta
/// in the force (beta is the partial-volume factor). The tiles read them precomputed per entry.
TOUGH_HD inline double lps_extension_coefficient(const LpsLaw& law, const StencilBond& sb) {
  return law.omega(sb.length) * sb.length * sb.beta;
}
TOUGH_HD inline double lps_force_coefficient(const LpsLaw& law, const StencilBond& sb) {
  return law.omega(sb.length) * sb.beta;
}

/// What one intact bond of point i adds in pass 1, for the per-point gather and the structured tile path
/// alike (R: a double or a SIMD vector of them): its weighted extension omega L beta V_j e, from its
/// current length r, c = lps_extension_coefficient and the neighbour's volume Vj.
template <class R>
TOUGH_HD inline R lps_extension_term(double c, R Vj, R r, double L) {
  return c * Vj * (r - L);
}

/// Its weighted length omega L beta V_j L (m~ sums it over the intact bonds).
TOUGH_HD inline double lps_length_term(double c, double Vj, double L) { return c * Vj * L; }

/// One bond of point i in pass 1: returns whether it breaks now (r2 over the limit lim2 of break_limit);
/// otherwise adds its terms to sum and m_intact.
TOUGH_HD inline bool lps_dilatation_bond(const LpsLaw& law, const StencilBond& sb, double Vj, double r2, double lim2,
                                         double& sum, double& m_intact) {
  if (over_stretched(r2, lim2)) return true;
  const double c = lps_extension_coefficient(law, sb);
  sum += lps_extension_term(c, Vj, std::sqrt(r2), sb.length);
  m_intact += lps_length_term(c, Vj, sb.length);
  return false;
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
    if (lps_dilatation_bond(law, sb, fam.volume[j], r2, l2, sum, m_intact)) {
      fam.broken[k] = 1;
      ++newly;
    }
  }
  lps_finish_point<D>(law, p, i, sum, m_intact);
  return newly;
}

/// Weight w of an intact LPS bond, f_i += w (xi + eta): (t_ij + t_ji) beta V_j / r with
/// t_ij = q_i omega L + (B / m_i) omega (e - theta_i L / d), summed over both ends as
/// omega ((a_i + a_j) L + (b_i + b_j) e) (LpsPointView); c = lps_force_coefficient. R: a double or a SIMD
/// vector of them.
template <class R>
TOUGH_HD inline R lps_bond_weight(double c, double L, R r, R Vj, R ai, R aj, R bi, R bj) {
  const R e = r - L;
  const R t = (ai + aj) * L + (bi + bj) * e;
  return t * c * Vj / r;
}

/// Pass 2: f_i = sum_j (t_ij + t_ji) beta V_j M_ij.
template <int D>
TOUGH_HD inline void lps_point_force(const LpsLaw& law, const FamilyView& fam, const DisplacementView& u,
                                     const LpsPointView& p, int i, double& fx, double& fy, double& fz) {
  double ax = 0.0, ay = 0.0, az = 0.0;
  const double ai = p.a[i], bi = p.bm[i];
  for (std::int64_t k = fam.row[i]; k < fam.row[i + 1]; ++k) {
    if (fam.broken[k]) continue;
    const int j = fam.neighbor[k];
    const StencilBond& sb = fam.stencil[fam.bond[k]];
    double ex, ey, ez;
    const double r = std::sqrt(bond_vector<D>(sb, u, i, j, ex, ey, ez));
    const double w =
        lps_bond_weight<double>(lps_force_coefficient(law, sb), sb.length, r, fam.volume[j], ai, p.a[j], bi, p.bm[j]);
    ax += w * ex;
    ay += w * ey;
    az += w * ez;
  }
  fx = ax;
  fy = ay;
  fz = az;
}

/// One intact bond's omega (e^d)^2 beta V_j, e^d = e - theta_i L / d (R: a double or a SIMD vector).
template <int D, class R>
TOUGH_HD inline R lps_deviatoric_term(const LpsLaw& law, const StencilBond& sb, R r, R ti, R Vj) {
  const R ed = (r - sb.length) - ti * sb.length / static_cast<double>(D);
  return law.omega(sb.length) * ed * ed * sb.beta * Vj;
}

/// W_i from theta_i and the sum of lps_deviatoric_term.
TOUGH_HD inline double lps_energy_density(const LpsLaw& law, double m, double theta, double dev) {
  return 0.5 * law.kappa * theta * theta + (m > 0.0 ? 0.5 * law.B / m * dev : 0.0);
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
    const double r = std::sqrt(bond_vector<D>(sb, u, i, j, ex, ey, ez));
    dev += lps_deviatoric_term<D, double>(law, sb, r, ti, fam.volume[j]);
  }
  return lps_energy_density(law, p.m[i], ti, dev);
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
