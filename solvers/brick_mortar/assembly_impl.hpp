#pragma once
// Template definitions of assembly.hpp; included by the .cpp files that instantiate a law.
#include <stdexcept>

#include "brick_mortar/assembly.hpp"

namespace toughness::brick_mortar {

template <class Law>
RigidBrickSystem<Law>::RigidBrickSystem(const BrickLattice& lattice, MortarLaws<Law> laws, int gauss_points,
                                        double thickness, core::Exec exec)
    : num_bricks_(lattice.bricks.size()), laws_(laws), rule_(core::gauss_legendre(gauss_points)), exec_(exec) {
  if (rule_.n == 0) throw std::invalid_argument("unsupported Gauss order (1 to 5 points are supported)");
  if (!(thickness > 0.0)) throw std::invalid_argument("out-of-plane thickness must be positive");
  const Interfaces& F = lattice.interfaces;
  const Bricks& B = lattice.bricks;
  for (std::size_t k = 0; k < F.size(); ++k) {
    if (!F.intact[k]) continue;
    const int a = F.a[k], b = F.b[k];
    a_.push_back(a);
    b_.push_back(b);
    lattice_index_.push_back(static_cast<int>(k));
    kind_.push_back(F.kind[k]);
    d0x_.push_back(B.cx[b] - B.cx[a]);
    d0y_.push_back(B.cy[b] - B.cy[a]);
    ra0x_.push_back(F.ra0x[k]);
    ra0y_.push_back(F.ra0y[k]);
    ra1x_.push_back(F.ra1x[k]);
    ra1y_.push_back(F.ra1y[k]);
    rb0x_.push_back(F.rb0x[k]);
    rb0y_.push_back(F.rb0y[k]);
    rb1x_.push_back(F.rb1x[k]);
    rb1y_.push_back(F.rb1y[k]);
    nx_.push_back(F.nx[k]);
    ny_.push_back(F.ny[k]);
    scale_.push_back(thickness * 0.5 * F.length[k]);  // Gauss weights sum to 2 on [-1, 1]
  }
  // incidence lists, in interface order for a deterministic summation order
  std::vector<int> count(num_bricks_ + 1, 0);
  for (std::size_t k = 0; k < a_.size(); ++k) {
    ++count[static_cast<std::size_t>(a_[k]) + 1];
    ++count[static_cast<std::size_t>(b_[k]) + 1];
  }
  for (std::size_t i = 0; i < num_bricks_; ++i) count[i + 1] += count[i];
  incident_offset_ = count;
  incident_interface_.assign(2 * a_.size(), 0);
  incident_side_.assign(2 * a_.size(), 0);
  std::vector<int> fill(count.begin(), count.end() - 1);
  for (std::size_t k = 0; k < a_.size(); ++k) {
    for (int side = 0; side < 2; ++side) {
      const auto brick = static_cast<std::size_t>(side == 0 ? a_[k] : b_[k]);
      const auto slot = static_cast<std::size_t>(fill[brick]++);
      incident_interface_[slot] = static_cast<int>(k);
      incident_side_[slot] = static_cast<std::uint8_t>(side);
    }
  }
}

template <class Law>
double RigidBrickSystem<Law>::energy(const double* q) const {
  return core::reduce_sum(exec_, a_.size(), [&](std::size_t k) {
    return interface_energy(laws_.of(kind_[k]), geometry(k), rule_, q + 3 * a_[k], q + 3 * b_[k]);
  });
}

template <class Law>
double RigidBrickSystem<Law>::gradient(const double* q, double* grad) const {
  std::vector<double> per_interface(6 * a_.size());
  std::vector<double> e(a_.size());
  core::forall(exec_, a_.size(), [&](std::size_t k) {
    e[k] = interface_gradient(laws_.of(kind_[k]), geometry(k), rule_, q + 3 * a_[k], q + 3 * b_[k],
                              per_interface.data() + 6 * k);
  });
  core::forall(exec_, num_bricks_, [&](std::size_t i) {
    double g[3] = {0.0, 0.0, 0.0};
    for (int s = incident_offset_[i]; s < incident_offset_[i + 1]; ++s) {
      const double* f = per_interface.data() + 6 * incident_interface_[static_cast<std::size_t>(s)] +
                        3 * incident_side_[static_cast<std::size_t>(s)];
      g[0] += f[0];
      g[1] += f[1];
      g[2] += f[2];
    }
    grad[3 * i] = g[0];
    grad[3 * i + 1] = g[1];
    grad[3 * i + 2] = g[2];
  });
  return core::reduce_sum(exec_, e.size(), [&](std::size_t k) { return e[k]; });
}

template <class Law>
Eigen::SparseMatrix<double> RigidBrickSystem<Law>::hessian(const double* q) const {
  using Triplet = Eigen::Triplet<double, int>;
  std::vector<Triplet> trip(36 * a_.size());
  core::forall(exec_, a_.size(), [&](std::size_t k) {
    double H[36];
    interface_hessian(laws_.of(kind_[k]), geometry(k), rule_, q + 3 * a_[k], q + 3 * b_[k], H);
    const int dof[6] = {3 * a_[k], 3 * a_[k] + 1, 3 * a_[k] + 2, 3 * b_[k], 3 * b_[k] + 1, 3 * b_[k] + 2};
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) trip[36 * k + static_cast<std::size_t>(6 * i + j)] = Triplet(dof[i], dof[j], H[6 * i + j]);
  });
  const auto n = static_cast<Eigen::Index>(num_dofs());
  Eigen::SparseMatrix<double> K(n, n);
  K.setFromTriplets(trip.begin(), trip.end());
  return K;
}

template <class Law>
std::vector<double> RigidBrickSystem<Law>::interface_energies(const double* q) const {
  std::vector<double> e(a_.size());
  core::forall(exec_, a_.size(), [&](std::size_t k) {
    e[k] = interface_energy(laws_.of(kind_[k]), geometry(k), rule_, q + 3 * a_[k], q + 3 * b_[k]);
  });
  return e;
}

template <class Law>
std::vector<double> RigidBrickSystem<Law>::linearized_interface_energies(const double* q) const {
  std::vector<double> e(a_.size());
  core::forall(exec_, a_.size(), [&](std::size_t k) {
    const double zero[3] = {0.0, 0.0, 0.0};
    double H[36], qe[6];
    interface_hessian(laws_.of(kind_[k]), geometry(k), rule_, zero, zero, H);
    for (int i = 0; i < 3; ++i) {
      qe[i] = q[3 * a_[k] + i];
      qe[3 + i] = q[3 * b_[k] + i];
    }
    double s = 0.0;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) s += qe[i] * H[6 * i + j] * qe[j];
    e[k] = 0.5 * s;
  });
  return e;
}

}  // namespace toughness::brick_mortar
