#include "peridynamics/linear_stiffness.hpp"

namespace toughness::peridynamics {

Eigen::SparseMatrix<double> pmb_stiffness(const PdModel& m, const PmbLaw& law) {
  const int d = m.spatial_dim();
  const auto n = static_cast<Eigen::Index>(m.size()) * d;
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(m.bond_slots() * static_cast<std::size_t>(2 * d * d));
  for (std::size_t i = 0; i < m.size(); ++i) {
    for (auto k = m.row[i]; k < m.row[i + 1]; ++k) {
      if (m.broken[static_cast<std::size_t>(k)]) continue;
      const auto j = static_cast<std::size_t>(m.neighbor[static_cast<std::size_t>(k)]);
      const StencilBond& sb = m.stencil[m.bond[static_cast<std::size_t>(k)]];
      const double kb = pmb_bond_stiffness(m, law, i, static_cast<std::size_t>(k));
      // slot i -> j adds the i rows; the slot j -> i adds the j rows
      for (int a = 0; a < d; ++a)
        for (int b = 0; b < d; ++b) {
          const double v = kb * sb.xi[static_cast<std::size_t>(a)] * sb.xi[static_cast<std::size_t>(b)] *
                           sb.inv_length * sb.inv_length;
          const auto r = static_cast<Eigen::Index>(i) * d + a;
          t.emplace_back(r, static_cast<Eigen::Index>(i) * d + b, v);
          t.emplace_back(r, static_cast<Eigen::Index>(j) * d + b, -v);
        }
    }
  }
  Eigen::SparseMatrix<double> K(n, n);
  K.setFromTriplets(t.begin(), t.end());
  return K;
}

std::vector<double> linear_bond_stretch(const PdModel& m, const std::vector<double>& u) {
  const int d = m.spatial_dim();
  std::vector<double> s(m.bond_slots(), 0.0);
  for (std::size_t i = 0; i < m.size(); ++i)
    for (auto k = m.row[i]; k < m.row[i + 1]; ++k) {
      const auto slot = static_cast<std::size_t>(k);
      if (m.broken[slot]) continue;
      const auto j = static_cast<std::size_t>(m.neighbor[slot]);
      const StencilBond& sb = m.stencil[m.bond[slot]];
      double e = 0.0;
      for (int a = 0; a < d; ++a)
        e += sb.xi[static_cast<std::size_t>(a)] * (u[j * static_cast<std::size_t>(d) + static_cast<std::size_t>(a)] -
                                                   u[i * static_cast<std::size_t>(d) + static_cast<std::size_t>(a)]);
      s[slot] = e * sb.inv_length * sb.inv_length;
    }
  return s;
}

std::vector<double> pmb_point_energy(const PdModel& m, const PmbLaw& law, const std::vector<double>& stretch,
                                     double factor) {
  std::vector<double> e(m.size(), 0.0);
  for (std::size_t i = 0; i < m.size(); ++i)
    for (auto k = m.row[i]; k < m.row[i + 1]; ++k) {
      const auto slot = static_cast<std::size_t>(k);
      if (m.broken[slot]) continue;
      const double ext = factor * stretch[slot] * m.stencil[m.bond[slot]].length;
      e[i] += 0.25 * pmb_bond_stiffness(m, law, i, slot) * ext * ext;  // the slot j -> i adds the other half
    }
  return e;
}

}  // namespace toughness::peridynamics
