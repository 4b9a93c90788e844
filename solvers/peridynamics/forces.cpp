#include "peridynamics/forces.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace toughness::peridynamics {

ForceModel::ForceModel(PdModel& model, PdLaw law) : model_(model), law_(law) {
  const std::size_t n = model_.size();
  newly_.assign(n, 0);
  bound_.assign(n, 0.0);
  FamilyView fam = view_of(model_);
  if (const auto* lps = std::get_if<LpsLaw>(&law_)) {
    if (lps->d != model_.spatial_dim()) throw std::invalid_argument("LPS law and grid differ in dimension");
    m_.assign(n, 0.0);
    theta_.assign(n, 0.0);
    q_.assign(n, 0.0);
    std::vector<double> g(n, 0.0);
    const int d = lps->d;
    for (std::size_t i = 0; i < n; ++i) {
      m_[i] = lps_weighted_volume(*lps, fam, static_cast<int>(i), false);
      double s = 0.0;
      for (auto k = model_.row[i]; k < model_.row[i + 1]; ++k) {
        const auto& sb = model_.stencil[model_.bond[static_cast<std::size_t>(k)]];
        s += lps->omega(sb.length) * sb.length * sb.beta *
             model_.volume[static_cast<std::size_t>(model_.neighbor[static_cast<std::size_t>(k)])];
      }
      g[i] = m_[i] > 0.0 ? d * s / m_[i] : 0.0;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!(m_[i] > 0.0)) continue;  // an isolated point has no stiffness
      bound_[i] = d == 3 ? lps_point_stiffness_bound<3>(*lps, fam, m_.data(), g.data(), static_cast<int>(i))
                         : lps_point_stiffness_bound<2>(*lps, fam, m_.data(), g.data(), static_cast<int>(i));
    }
  } else {
    const auto& pmb = std::get<PmbLaw>(law_);
    for (std::size_t i = 0; i < n; ++i) bound_[i] = pmb_point_stiffness_bound(pmb, fam, static_cast<int>(i));
  }
}

double ForceModel::stable_time_step(double rho) const {
  double dt = std::numeric_limits<double>::infinity();
  for (double b : bound_)
    if (b > 0.0) dt = std::min(dt, 2.0 / std::sqrt(b / rho));
  return dt;
}

template <int D>
std::size_t ForceModel::forces_d(const core::Exec& exec, const Field3& u, Field3& f, bool fracture) {
  const std::size_t n = model_.size();
  const FamilyView fam = view_of(model_);
  const DisplacementView uv = view_of(u);
  double* fx = f.x.data();
  double* fy = f.y.data();
  double* fz = f.z.data();
  int* newly = newly_.data();
  if (const auto* pmb = std::get_if<PmbLaw>(&law_)) {
    const PmbLaw law = *pmb;
    core::forall(exec, n, [=](std::size_t i) {
      double a, b, c;
      newly[i] = pmb_point_force<D>(law, fam, uv, static_cast<int>(i), fracture, a, b, c);
      fx[i] = a;
      fy[i] = b;
      fz[i] = c;
    });
  } else {
    const LpsLaw law = std::get<LpsLaw>(law_);
    const LpsPointView pv{m_.data(), theta_.data(), q_.data()};
    core::forall(exec, n, [=](std::size_t i) {
      newly[i] = lps_point_dilatation<D>(law, fam, uv, pv, static_cast<int>(i), fracture);
    });
    core::forall(exec, n, [=](std::size_t i) {
      double a, b, c;
      lps_point_force<D>(law, fam, uv, pv, static_cast<int>(i), a, b, c);
      fx[i] = a;
      fy[i] = b;
      fz[i] = c;
    });
  }
  std::size_t total = 0;
  if (fracture)
    for (int k : newly_) total += static_cast<std::size_t>(k);
  return total / 2;  // each bond broke from both ends
}

std::size_t ForceModel::forces(const core::Exec& exec, const Field3& u, Field3& f, bool fracture) {
  if (f.size() != model_.size()) f = Field3(model_.size());
  return model_.spatial_dim() == 3 ? forces_d<3>(exec, u, f, fracture) : forces_d<2>(exec, u, f, fracture);
}

template <int D>
void ForceModel::energy_d(const core::Exec& exec, const Field3& u, std::vector<double>& W) {
  const std::size_t n = model_.size();
  const FamilyView fam = view_of(model_);
  const DisplacementView uv = view_of(u);
  double* w = W.data();
  if (const auto* pmb = std::get_if<PmbLaw>(&law_)) {
    const PmbLaw law = *pmb;
    core::forall(exec, n, [=](std::size_t i) { w[i] = pmb_point_energy<D>(law, fam, uv, static_cast<int>(i)); });
  } else {
    const LpsLaw law = std::get<LpsLaw>(law_);
    const LpsPointView pv{m_.data(), theta_.data(), q_.data()};
    // Dilatation without breaking: the energy of the current bond states.
    core::forall(exec, n, [=](std::size_t i) { lps_point_dilatation<D>(law, fam, uv, pv, static_cast<int>(i), false); });
    core::forall(exec, n, [=](std::size_t i) { w[i] = lps_point_energy<D>(law, fam, uv, pv, static_cast<int>(i)); });
  }
}

std::vector<double> ForceModel::energy_density(const core::Exec& exec, const Field3& u) {
  std::vector<double> W(model_.size(), 0.0);
  if (model_.spatial_dim() == 3)
    energy_d<3>(exec, u, W);
  else
    energy_d<2>(exec, u, W);
  return W;
}

double ForceModel::strain_energy(const core::Exec& exec, const Field3& u) {
  const std::vector<double> W = energy_density(exec, u);
  const double* v = model_.volume.data();
  return core::reduce_sum(exec, W.size(), [&](std::size_t i) { return W[i] * v[i]; });
}

}  // namespace toughness::peridynamics
