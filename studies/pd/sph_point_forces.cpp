#include "pd/sph_point_forces.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "specimens/sph_grid.hpp"
#include "sph/linear_stiffness.hpp"

namespace toughness::studies {

namespace pd = toughness::peridynamics;

namespace {

/// The body on the grid, or on the grid with the cohesive lines cut and their pairs.
specimens::CohesiveLigament body_grid(const pd::PdModel& grid, const std::optional<SphCohesive>& c) {
  if (!c) return {grid, {}, {}, {}};
  auto lig = specimens::cohesive_lines(grid, c->lines);
  if (lig.pairs.empty())
    throw std::invalid_argument(
        "the cohesive lines cross no pair of neighbouring particles (a line between two rows of points "
        "crosses the bonds straight across it)");
  return lig;
}

/// The grid's bonds the lines cut (broken in `cut`, intact in `grid`), each given to the pair whose
/// midpoint is nearest its own: CSR rows by pair in `row`, slots in `slots`.
void line_bonds(const pd::PdModel& grid, const pd::PdModel& cut, const std::vector<core::CohesivePair>& pairs,
                std::vector<std::size_t>& row, std::vector<std::int64_t>& slots) {
  std::vector<std::vector<std::int64_t>> by_pair(pairs.size());
  std::vector<std::array<double, 2>> mid;
  for (const auto& p : pairs) {
    const auto i = static_cast<std::size_t>(p.i), j = static_cast<std::size_t>(p.j);
    mid.push_back({0.5 * (grid.x[i] + grid.x[j]), 0.5 * (grid.y[i] + grid.y[j])});
  }
  for (std::size_t i = 0; i < grid.size(); ++i)
    for (auto k = grid.row[i]; k < grid.row[i + 1]; ++k) {
      const auto slot = static_cast<std::size_t>(k);
      if (grid.broken[slot] || !cut.broken[slot]) continue;
      const auto j = static_cast<std::size_t>(grid.neighbor[slot]);
      const double xm = 0.5 * (grid.x[i] + grid.x[j]), ym = 0.5 * (grid.y[i] + grid.y[j]);
      std::size_t best = 0;
      double d2 = INFINITY;
      for (std::size_t q = 0; q < mid.size(); ++q) {
        const double e = (mid[q][0] - xm) * (mid[q][0] - xm) + (mid[q][1] - ym) * (mid[q][1] - ym);
        if (e < d2) {
          d2 = e;
          best = q;
        }
      }
      by_pair[best].push_back(k);
    }
  row.assign(1, 0);
  for (const auto& b : by_pair) {
    slots.insert(slots.end(), b.begin(), b.end());
    row.push_back(slots.size());
  }
}

}  // namespace

SphPointForces::SphPointForces(pd::PdModel& grid, const sph::SolidLaw& law, double h,
                               const std::optional<SphCohesive>& cohesive)
    : grid_(grid), law_(law) {
  specimens::CohesiveLigament lig = body_grid(grid, cohesive);
  body_ = specimens::sph_body_on_grid(lig.model, h);
  pairs_ = std::move(lig.pairs);
  sph::SolidLaw linear = law_;
  linear.kind = sph::SolidLaw::Kind::linear;
  Eigen::SparseMatrix<double> K = sph::solid_stiffness(body_, linear);
  if (cohesive) {
    pair_law_ = specimens::cohesive_pair_law(law_, grid.dx, grid.thickness, cohesive->strength, cohesive->G0);
    K = core::add_pair_stiffness(K, pairs_, pair_law_);
    kappa_.assign(pairs_.size(), 0.0);
    line_bonds(grid, lig.model, pairs_, slot_row_, slots_);
  }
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

std::size_t SphPointForces::forces(const core::Exec& exec, const pd::Field3& u, pd::Field3& f, bool fracture) {
  const sph::Forces F = sph::internal_forces(exec, body_, law_, u.x, u.y, u.z);
  if (f.size() != body_.size()) f = pd::Field3(body_.size());
  core::forall(exec, body_.size(), [&](std::size_t i) {
    const double inv = 1.0 / body_.volume[i];
    f.x[i] = F.fx[i] * inv;
    f.y[i] = F.fy[i] * inv;
    f.z[i] = body_.dim == 3 ? F.fz[i] * inv : 0.0;
  });
  return add_pair_forces(u, f, fracture);
}

std::size_t SphPointForces::add_pair_forces(const pd::Field3& u, pd::Field3& f, bool fracture) {
  std::size_t separated = 0;
  const double kt = pair_law_.shear_stiffness;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const auto& p = pairs_[k];
    const auto i = static_cast<std::size_t>(p.i), j = static_cast<std::size_t>(p.j);
    const auto [wn, wt] = p.opening(u.x[j] - u.x[i], u.y[j] - u.y[i]);
    if (fracture && wn > kappa_[k] && !grid_.no_fail[i] && !grid_.no_fail[j]) {
      const double d0 = pair_law_.damage(kappa_[k]);
      kappa_[k] = wn;
      const double d1 = pair_law_.damage(wn);
      shear_dissipated_ += 0.5 * kt * wt * wt * (d1 - d0);
      if (d1 >= 1.0 && d0 < 1.0) {
        for (std::size_t s = slot_row_[k]; s < slot_row_[k + 1]; ++s)
          grid_.broken[static_cast<std::size_t>(slots_[s])] = 1;
        ++separated;
      }
    }
    const auto [tn, tt] = pair_law_.traction(kappa_[k], wn, wt);
    const double fx = tn * p.nx - tt * p.ny, fy = tn * p.ny + tt * p.nx;  // on i, pulling it towards j
    f.x[i] += fx / body_.volume[i];
    f.y[i] += fy / body_.volume[i];
    f.x[j] -= fx / body_.volume[j];
    f.y[j] -= fy / body_.volume[j];
  }
  return separated;
}

double SphPointForces::strain_energy(const core::Exec& exec, const pd::Field3& u) {
  double U = sph::internal_forces(exec, body_, law_, u.x, u.y, u.z).strain_energy;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const auto& p = pairs_[k];
    const auto i = static_cast<std::size_t>(p.i), j = static_cast<std::size_t>(p.j);
    const auto [wn, wt] = p.opening(u.x[j] - u.x[i], u.y[j] - u.y[i]);
    U += pair_law_.stored(kappa_[k], wn, wt);
  }
  return U;
}

double SphPointForces::dissipated_energy() const {
  if (pairs_.empty()) return std::nan("");
  double D = shear_dissipated_;
  for (double kappa : kappa_) D += pair_law_.dissipated(kappa);
  return D;
}

std::vector<double> SphPointForces::energy_density(const core::Exec& exec, const pd::Field3& u) {
  const std::vector<sph::Tensor> F = sph::deformation_gradients(exec, body_, u.x, u.y, u.z);
  std::vector<double> W(F.size());
  core::forall(exec, F.size(), [&](std::size_t i) { W[i] = sph::energy_density(law_, F[i]); });
  return W;
}

}  // namespace toughness::studies
