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

CohesiveLigament cohesive_ligament(const PdStandardSpecimen& s) {
  const pd::PdModel& m = s.model;
  if (m.spatial_dim() != 2) throw std::invalid_argument("a cohesive ligament needs a 2D grid");
  CohesiveLigament out;
  out.model = m;
  const double y = s.outline.crack_y, dx = m.dx, reach = m.delta + dx;
  pd::cut_segment(out.model, {-reach, y}, {s.outline.width + reach, y});
  const double tol = 1e-6 * dx;
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (std::fabs(m.y[i] - (y - 0.5 * dx)) > tol) continue;
    for (auto k = m.row[i]; k < m.row[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(m.neighbor[static_cast<std::size_t>(k)]);
      if (std::fabs(m.x[j] - m.x[i]) > tol || std::fabs(m.y[j] - (y + 0.5 * dx)) > tol) continue;
      if (m.broken[static_cast<std::size_t>(k)]) continue;  // behind the tip: the pre-crack's
      out.pairs.push_back({static_cast<int>(i), static_cast<int>(j), 0.0, 1.0});
      out.pair_x.push_back(m.x[i]);
    }
  }
  return out;
}

core::CohesiveLaw cohesive_pair_law(const sph::SolidLaw& law, double dx, double thickness, double sigma_c, double G0) {
  return core::CohesiveLaw::from_strength(sigma_c, G0, dx * thickness, (law.lambda + 2.0 * law.mu) * thickness,
                                          law.mu * thickness);
}

}  // namespace toughness::specimens
