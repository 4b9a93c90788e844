#include "specimens/sph_grid.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

namespace toughness::specimens {

namespace pd = toughness::peridynamics;

sph::Body sph_body_on_grid(const pd::PdModel& m, double h) {
  std::vector<std::int64_t> row{0};
  std::vector<std::int32_t> nb;
  nb.reserve(m.bond_slots());
  for (std::size_t i = 0; i < m.size(); ++i) {
    for (auto k = m.row[i]; k < m.row[i + 1]; ++k)
      if (!m.broken[static_cast<std::size_t>(k)]) nb.push_back(m.neighbor[static_cast<std::size_t>(k)]);
    row.push_back(static_cast<std::int64_t>(nb.size()));
  }
  const int dim = m.spatial_dim();
  std::vector<double> z = dim == 3 ? m.z : std::vector<double>(m.size(), 0.0);
  return sph::build_body(dim, h, m.x, m.y, std::move(z), m.volume, std::move(row), std::move(nb));
}

sph::SolidLaw SphOptions::law(double E, pd::Dimension dim) const {
  auto l = sph::SolidLaw::from_moduli(E, poisson_ratio, kind, pd::spatial_dimension(dim),
                                      dim == pd::Dimension::plane_stress ? sph::Plane::stress : sph::Plane::strain);
  l.hourglass = hourglass;
  return l;
}

CohesiveLigament cohesive_lines(const pd::PdModel& m, const std::vector<std::array<double, 4>>& segments) {
  if (m.spatial_dim() != 2) throw std::invalid_argument("cohesive lines need a 2D grid");
  CohesiveLigament out;
  out.model = m;
  for (const auto& g : segments) {
    if (g[0] != g[2] && g[1] != g[3]) throw std::invalid_argument("a cohesive line runs along x or along y");
    pd::cut_segment(out.model, {g[0], g[1]}, {g[2], g[3]});
  }
  const double dx = m.dx, tol = 1e-6 * dx;
  for (std::size_t i = 0; i < m.size(); ++i)
    for (auto k = m.row[i]; k < m.row[i + 1]; ++k) {
      const auto slot = static_cast<std::size_t>(k);
      const auto j = static_cast<std::size_t>(m.neighbor[slot]);
      const double ex = m.x[j] - m.x[i], ey = m.y[j] - m.y[i];
      // once per pair, i on the side the normal (+x or +y) leaves; nearest neighbours the lines cut
      if (ex + ey <= 0.0 || std::fabs(std::hypot(ex, ey) - dx) > tol) continue;
      if (m.broken[slot] || !out.model.broken[slot]) continue;
      out.pairs.push_back({static_cast<int>(i), static_cast<int>(j), ex / dx, ey / dx});
      out.pair_x.push_back(m.x[i]);
      out.pair_y.push_back(m.y[i]);
    }
  return out;
}

CohesiveLigament cohesive_ligament(const PdStandardSpecimen& s) {
  const double y = s.outline.crack_y, reach = s.model.delta + s.model.dx;
  return cohesive_lines(s.model, {{-reach, y, s.outline.width + reach, y}});
}

core::CohesiveLaw cohesive_pair_law(const sph::SolidLaw& law, double dx, double thickness, double sigma_c, double G0) {
  return core::CohesiveLaw::from_strength(sigma_c, G0, dx * thickness, (law.lambda + 2.0 * law.mu) * thickness,
                                          law.mu * thickness);
}

}  // namespace toughness::specimens
