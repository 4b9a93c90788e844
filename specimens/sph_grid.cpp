#include "specimens/sph_grid.hpp"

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

}  // namespace toughness::specimens
