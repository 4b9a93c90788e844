#include "pd/sph_point_forces.hpp"

#include <algorithm>
#include <cmath>

#include "specimens/sph_grid.hpp"
#include "sph/linear_stiffness.hpp"

namespace toughness::studies {

namespace pd = toughness::peridynamics;

SphPointForces::SphPointForces(pd::PdModel& grid, const sph::SolidLaw& law, double h)
    : grid_(grid), law_(law), body_(specimens::sph_body_on_grid(grid, h)) {
  sph::SolidLaw linear = law_;
  linear.kind = sph::SolidLaw::Kind::linear;
  const Eigen::SparseMatrix<double> K = sph::solid_stiffness(body_, linear);
  const int d = body_.dim;
  bound_.assign(body_.size(), 0.0);
  std::vector<double> row_sum(static_cast<std::size_t>(K.rows()), 0.0);
  for (Eigen::Index c = 0; c < K.outerSize(); ++c)  // K is symmetric: its column sums are its row sums
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it)
      row_sum[static_cast<std::size_t>(c)] += std::abs(it.value());
  for (std::size_t i = 0; i < body_.size(); ++i)
    for (int r = 0; r < d; ++r)
      bound_[i] =
          std::max(bound_[i], row_sum[static_cast<std::size_t>(d) * i + static_cast<std::size_t>(r)] / body_.volume[i]);
}

std::size_t SphPointForces::forces(const core::Exec& exec, const pd::Field3& u, pd::Field3& f, bool) {
  const sph::Forces F = sph::internal_forces(exec, body_, law_, u.x, u.y, u.z);
  if (f.size() != body_.size()) f = pd::Field3(body_.size());
  core::forall(exec, body_.size(), [&](std::size_t i) {
    const double inv = 1.0 / body_.volume[i];
    f.x[i] = F.fx[i] * inv;
    f.y[i] = F.fy[i] * inv;
    f.z[i] = body_.dim == 3 ? F.fz[i] * inv : 0.0;
  });
  return 0;
}

double SphPointForces::strain_energy(const core::Exec& exec, const pd::Field3& u) {
  return sph::internal_forces(exec, body_, law_, u.x, u.y, u.z).strain_energy;
}

std::vector<double> SphPointForces::energy_density(const core::Exec& exec, const pd::Field3& u) {
  const std::vector<sph::Tensor> F = sph::deformation_gradients(exec, body_, u.x, u.y, u.z);
  std::vector<double> W(F.size());
  core::forall(exec, F.size(), [&](std::size_t i) { W[i] = sph::energy_density(law_, F[i]); });
  return W;
}

}  // namespace toughness::studies
