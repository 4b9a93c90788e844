#include "specimens/geometry_load.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace toughness::specimens {

namespace {

/// The crack-tip displacements of K_I = K cos(psi), K_II = K sin(psi) on the ring's points; returns the
/// largest displacement component.
double prescribe_crack_tip_field(core::LoadPattern& L, const std::vector<int>& ring, const StandardParameters& p,
                                 const StandardLoad& load, const DiscreteBoundary& d, double tip_x) {
  const double KI = load.stress_intensity * std::cos(p.phase_angle),
               KII = load.stress_intensity * std::sin(p.phase_angle);
  double largest = 0.0;
  for (int i : ring) {
    const auto k = static_cast<std::size_t>(i);
    const double dx = (*d.x)[k] - tip_x, dy = (*d.y)[k] - d.crack_y;
    double u = 0.0, v = 0.0;
    crack_tip_displacement(load.compliance, KI, KII, std::hypot(dx, dy), std::atan2(dy, dx), u, v);
    L.dofs.push_back(d.dofs_per_point * i);
    L.unit_values.push_back(u);
    L.dofs.push_back(d.dofs_per_point * i + 1);
    L.unit_values.push_back(v);
    largest = std::max({largest, std::fabs(u), std::fabs(v)});
  }
  return largest;
}

}  // namespace

core::LoadPattern geometry_load_pattern(const SpecimenGeometry& g, const StandardParameters& p,
                                        const StandardLoad& load, const DiscreteBoundary& d, const std::string& what) {
  core::LoadPattern L;
  auto prescribe = [&](int point, int component, double value) {
    L.dofs.push_back(d.dofs_per_point * point + component);
    L.unit_values.push_back(value);
  };
  const double opening = load.opening;
  L.unit_displacement = opening;
  for (std::size_t b = 0; b < g.bands.size(); ++b) {
    if (g.bands[b].crack_tip_field) {
      L.unit_displacement = prescribe_crack_tip_field(L, *d.bands[b], p, load, d, g.outline.cut_to);
      if (!(L.unit_displacement > 0.0)) throw std::invalid_argument(what + ": the applied K moves no boundary point");
      continue;
    }
    for (int i : *d.bands[b])
      for (int component = 0; component < d.dofs_per_point; ++component)
        prescribe(i, component, component == 1 ? g.bands[b].v_per_opening * opening : 0.0);
  }
  for (std::size_t k = 0; k < g.contacts.size(); ++k) {
    const Contact& c = g.contacts[k];
    for (int i : *d.contacts[k])
      for (int component = 0; component < 2; ++component)
        if (component == c.along)
          prescribe(i, component, c.per_opening * opening);
        else if (c.hold && i == d.hinges[k])
          prescribe(i, component, 0.0);
  }
  L.reaction_weights.resize(L.dofs.size());
  for (std::size_t i = 0; i < L.dofs.size(); ++i) L.reaction_weights[i] = L.unit_values[i] / L.unit_displacement;
  return L;
}

}  // namespace toughness::specimens
