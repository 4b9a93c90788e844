#include "brick_mortar/homogenize.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/voigt.hpp"

namespace toughness::brick_mortar {

namespace {

/// Compliances and engineering constants from the stiffness C.
void fill_from_stiffness(Homogenized& h) {
  h.compliance = h.stiffness.inverse();
  const auto& S = h.compliance;
  h.a11 = S(0, 0);
  h.a22 = S(1, 1);
  h.a12 = S(0, 1);
  h.a66 = S(2, 2);
  h.a16 = S(0, 2);
  h.a26 = S(1, 2);
  h.E1 = 1.0 / h.a11;
  h.E2 = 1.0 / h.a22;
  h.G12 = 1.0 / h.a66;
  h.nu12 = -h.a12 / h.a11;
}

struct CellInterface {
  int a, b;
  bool link;
  const LinearElasticMortar* law;
  InterfaceGeometry geo;
};

}  // namespace

Homogenized homogenize(const Architecture& arch, const LinearElasticMortar& bed, const LinearElasticMortar& head,
                       BrickElasticity brick, int gauss_points) {
  if (const auto msg = arch.check(); !msg.empty()) throw std::invalid_argument(msg);
  const core::GaussRule rule = core::gauss_legendre(gauss_points), link_rule = core::gauss_legendre(2);
  if (rule.n == 0) throw std::invalid_argument("unsupported Gauss order (1 to 5 points are supported)");
  if (arch.elastic() && !(brick.axial_modulus > 0.0 && brick.shear_modulus > 0.0))
    throw std::invalid_argument("elastic bricks (more than one segment) need the brick's Young's modulus");
  const double L = arch.brick_length, t = arch.brick_thickness;
  const double P = arch.period(), pitch = arch.row_pitch(), ht = 0.5 * t;
  // particles: the segments of row 0 (x from 0) and row 1 (x from s P), lattice.hpp segment_edges
  std::vector<double> X, len;
  std::vector<int> first(3, 0);
  for (int r = 0; r < 2; ++r) {
    const std::vector<double> e = segment_edges(arch, r == 1);
    for (std::size_t m = 0; m + 1 < e.size(); ++m) {
      X.push_back(r * arch.overlap * P + 0.5 * (e[m] + e[m + 1]));
      len.push_back(e[m + 1] - e[m]);
    }
    first[static_cast<std::size_t>(r + 1)] = static_cast<int>(X.size());
  }
  const int N = static_cast<int>(X.size());
  auto at = [](const std::vector<double>& v, int i) { return v[static_cast<std::size_t>(i)]; };
  const LinearElasticMortar link_law{brick.axial_modulus, brick.shear_modulus};
  std::vector<CellInterface> F;
  for (int r = 0; r < 2; ++r) {
    const int i0 = first[static_cast<std::size_t>(r)], i1 = first[static_cast<std::size_t>(r + 1)];
    for (int a = i0; a + 1 < i1; ++a) {  // links: section at the common face
      const double la = at(len, a), lb = at(len, a + 1), d = at(X, a + 1) - at(X, a);
      const double span = link_span(d, a == i0, la, a + 2 == i1, lb);
      InterfaceGeometry g{{d, 0.0},        {0.5 * la, -ht}, {0.5 * la, ht}, {-0.5 * lb, -ht},
                          {-0.5 * lb, ht}, {1.0, 0.0},      0.5 * t / span};
      F.push_back({a, a + 1, true, &link_law, g});
    }
    // head joint: last segment to the first segment of the next brick (image shifted by P)
    const int a = i1 - 1, b = i0;
    const double dx = at(X, b) + P - at(X, a);
    InterfaceGeometry g{{dx, 0.0},
                        {0.5 * at(len, a), -ht},
                        {0.5 * at(len, a), ht},
                        {-0.5 * at(len, b), -ht},
                        {-0.5 * at(len, b), ht},
                        {1.0, 0.0},
                        0.5 * t};
    F.push_back({a, b, false, &head, g});
  }
  // bed joints: row 0 segments against row 1 segments above (dy = pitch) and row 1 against row 0's
  // image one cell up (dy = pitch as well), over x shifts of whole periods
  for (int a = 0; a < N; ++a) {
    const bool row1 = a >= first[1];
    for (int b = row1 ? 0 : first[1]; b < (row1 ? first[1] : N); ++b) {
      const double xa = at(X, a), xb0 = at(X, b), ha = 0.5 * at(len, a), hb = 0.5 * at(len, b);
      for (int k = -3; k <= 3; ++k) {
        const double xb = xb0 + k * P;
        const double x0 = std::max(xa - ha, xb - hb), x1 = std::min(xa + ha, xb + hb);
        if (x1 - x0 <= 1e-9 * L) continue;
        InterfaceGeometry g{{xb - xa, pitch}, {x0 - xa, ht}, {x1 - xa, ht},  {x0 - xb, -ht},
                            {x1 - xb, -ht},   {0.0, 1.0},    0.5 * (x1 - x0)};
        F.push_back({a, b, false, &bed, g});
      }
    }
  }
  // assemble [w (3N); e (3)]
  const int nw = 3 * N, nt = nw + 3;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nt, nt);
  const double zero[3] = {0.0, 0.0, 0.0};
  for (const auto& f : F) {
    double H[36];
    interface_hessian(*f.law, f.geo, f.link ? link_rule : rule, zero, zero, H);
    // element dofs -> global: rows 0..2 -> w_a, rows 3..5 -> w_b + A e, each a short list of (dof, factor)
    const double dx = f.geo.d0.x, dy = f.geo.d0.y;
    struct Entry {
      int dof;
      double factor;
    };
    const std::vector<Entry> maps[6] = {
        {{3 * f.a, 1.0}},
        {{3 * f.a + 1, 1.0}},
        {{3 * f.a + 2, 1.0}},
        {{3 * f.b, 1.0}, {nw + 0, dx}, {nw + 2, 0.5 * dy}},      // u_b += e11 dx + (gamma/2) dy
        {{3 * f.b + 1, 1.0}, {nw + 1, dy}, {nw + 2, 0.5 * dx}},  // v_b += (gamma/2) dx + e22 dy
        {{3 * f.b + 2, 1.0}}};
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        for (const Entry& p : maps[i])
          for (const Entry& q : maps[j]) K(p.dof, q.dof) += p.factor * H[6 * i + j] * q.factor;
  }
  // pin the translation of particle 0 (the only zero-energy modes of the periodic cell)
  std::vector<int> keep;
  for (int i = 0; i < nw; ++i)
    if (i != 0 && i != 1) keep.push_back(i);
  const int nk = static_cast<int>(keep.size());
  Eigen::MatrixXd Kww(nk, nk), Kwe(nk, 3);
  for (int i = 0; i < nk; ++i) {
    for (int j = 0; j < nk; ++j) Kww(i, j) = K(keep[static_cast<std::size_t>(i)], keep[static_cast<std::size_t>(j)]);
    for (int j = 0; j < 3; ++j) Kwe(i, j) = K(keep[static_cast<std::size_t>(i)], nw + j);
  }
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(Kww);
  if (ldlt.info() != Eigen::Success) throw std::runtime_error("periodic cell stiffness is singular");
  const Eigen::Matrix3d C = (K.block(nw, nw, 3, 3) - Kwe.transpose() * ldlt.solve(Kwe)) / (P * 2.0 * pitch);
  Homogenized out;
  out.stiffness = 0.5 * (C + C.transpose());
  fill_from_stiffness(out);
  out.particles = N;
  out.interfaces = static_cast<int>(F.size());
  return out;
}

Homogenized rotate(const Homogenized& h, double angle) {
  // energy invariance: C' = T^-T C T^-1 with the strain transformation T
  const Eigen::Matrix3d Ti = core::strain_rotation(angle).inverse();
  Homogenized r = h;
  r.stiffness = Ti.transpose() * h.stiffness * Ti;
  fill_from_stiffness(r);
  return r;
}

double shear_lag_modulus(const Architecture& a, double E_n, double G_m, double E_b) {
  const double L = a.brick_length, t = a.brick_thickness, h = a.bed_thickness, t1 = a.head_thickness, s = a.overlap;
  const double phi = t / (t + h), k1 = E_n * L / (E_b * t1), k2 = L * std::sqrt(G_m / (E_b * t * h));
  const double D = std::cosh(k2) - std::cosh((2.0 * s - 1.0) * k2);
  return phi * E_b * (2.0 * k1 * std::sinh(k2) + k2 * D) / (2.0 * (1.0 + k1) * std::sinh(k2) + k2 * D);
}

double shear_lag_decay_length(const Architecture& a, double G_m, double E_b) {
  return std::sqrt(E_b * a.brick_thickness * a.bed_thickness / G_m);
}

double shear_lag_rigid_modulus(const Architecture& a, double E_n, double G_m) {
  const double L = a.brick_length, t = a.brick_thickness, h = a.bed_thickness, t1 = a.head_thickness, s = a.overlap;
  return t / (t + h) * (E_n * L / t1 + G_m * L * L * s * (1.0 - s) / (t * h));
}

}  // namespace toughness::brick_mortar
