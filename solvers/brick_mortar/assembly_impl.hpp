#pragma once
// Template definitions of assembly.hpp; included by the .cpp files that instantiate a law.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "brick_mortar/assembly.hpp"

namespace toughness::brick_mortar {

template <class Law>
BrickSystem<Law>::BrickSystem(const BrickLattice& lattice, MortarLaws<Law> laws, int gauss_points, double thickness,
                              core::Exec exec, BrickElasticity brick)
    : num_bricks_(lattice.particles.size()),
      laws_(laws),
      rule_(core::gauss_legendre(gauss_points)),
      link_rule_(core::gauss_legendre(2)),
      exec_(exec) {
  if (rule_.n == 0) throw std::invalid_argument("unsupported Gauss order (1 to 5 points are supported)");
  if (!(thickness > 0.0)) throw std::invalid_argument("out-of-plane thickness must be positive");
  link_law_ = {brick.axial_modulus, brick.shear_modulus};
  const Interfaces& F = lattice.interfaces;
  const Particles& B = lattice.particles;
  for (std::size_t k = 0; k < F.size(); ++k) {
    if (!F.intact[k]) continue;
    const int a = F.a[k], b = F.b[k];
    a_.push_back(a);
    b_.push_back(b);
    lattice_index_.push_back(static_cast<int>(k));
    kind_.push_back(F.kind[k]);
    law_.push_back(F.law[k]);
    double s = thickness * 0.5 * F.length[k];  // Gauss weights sum to 2 on [-1, 1]
    if (F.kind[k] == JointKind::link) {
      if (!(brick.axial_modulus > 0.0 && brick.shear_modulus > 0.0))
        throw std::invalid_argument("elastic bricks (more than one segment) need the brick's Young's modulus");
      if (!(F.span[k] > 0.0)) throw std::invalid_argument("a link between brick segments needs a positive span");
      s /= F.span[k];  // the link law's stiffness per unit area is modulus / span (lattice.hpp: link_span)
    }
    geometry_.push_back({{B.cx[b] - B.cx[a], B.cy[b] - B.cy[a]},
                         {F.ra0x[k], F.ra0y[k]},
                         {F.ra1x[k], F.ra1y[k]},
                         {F.rb0x[k], F.rb0y[k]},
                         {F.rb1x[k], F.rb1y[k]},
                         {F.nx[k], F.ny[k]},
                         s});
  }
  state_.assign(static_cast<std::size_t>(rule_.n) * a_.size(), LawState{});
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
      const auto brick_index = static_cast<std::size_t>(side == 0 ? a_[k] : b_[k]);
      const auto slot = static_cast<std::size_t>(fill[brick_index]++);
      incident_interface_[slot] = static_cast<int>(k);
      incident_side_[slot] = static_cast<std::uint8_t>(side);
    }
  }
  build_pattern();
}

template <class Law>
void BrickSystem<Law>::build_pattern() {
  // neighbour lists (sorted, including the particle itself)
  std::vector<std::vector<int>> nb(num_bricks_);
  for (std::size_t i = 0; i < num_bricks_; ++i) {
    nb[i].push_back(static_cast<int>(i));
    for (int s = incident_offset_[i]; s < incident_offset_[i + 1]; ++s) {
      const auto k = static_cast<std::size_t>(incident_interface_[static_cast<std::size_t>(s)]);
      nb[i].push_back(incident_side_[static_cast<std::size_t>(s)] == 0 ? b_[k] : a_[k]);
    }
    std::sort(nb[i].begin(), nb[i].end());
    nb[i].erase(std::unique(nb[i].begin(), nb[i].end()), nb[i].end());
  }
  const auto n = static_cast<Eigen::Index>(num_dofs());
  pattern_.resize(n, n);
  std::size_t nnz = 0;
  for (const auto& v : nb) nnz += 9 * v.size();
  pattern_.resizeNonZeros(static_cast<Eigen::Index>(nnz));
  int* outer = pattern_.outerIndexPtr();
  int* inner = pattern_.innerIndexPtr();
  double* val = pattern_.valuePtr();
  row_block_offset_.assign(num_bricks_ + 1, 0);
  int pos = 0;
  for (std::size_t i = 0; i < num_bricks_; ++i) {
    row_block_offset_[i] = pos;
    for (int c = 0; c < 3; ++c) {
      outer[3 * i + static_cast<std::size_t>(c)] = pos;
      for (const int j : nb[i])
        for (int r = 0; r < 3; ++r) {
          inner[pos] = 3 * j + r;
          val[pos] = 0.0;
          ++pos;
        }
    }
  }
  outer[3 * num_bricks_] = pos;
  row_block_offset_[num_bricks_] = pos;
  auto where = [&](int i, int j) {
    const auto& v = nb[static_cast<std::size_t>(i)];
    return static_cast<int>(std::lower_bound(v.begin(), v.end(), j) - v.begin());
  };
  block_pos_.assign(4 * a_.size(), 0);
  for (std::size_t k = 0; k < a_.size(); ++k) {
    block_pos_[4 * k + 0] = where(a_[k], a_[k]);
    block_pos_[4 * k + 1] = where(a_[k], b_[k]);
    block_pos_[4 * k + 2] = where(b_[k], a_[k]);
    block_pos_[4 * k + 3] = where(b_[k], b_[k]);
  }
}

template <class Law>
double BrickSystem<Law>::local_energy(std::size_t i, const double* q, const double* qi) const {
  return view().local_energy(static_cast<int>(i), q, qi);
}

template <class Law>
double BrickSystem<Law>::energy(const double* q) const {
  const auto v = view();
  return core::reduce_sum(exec_, a_.size(), [&](std::size_t k) {
    const auto kk = static_cast<int>(k);
    return v.energy_of(kk, q + 3 * a_[k], q + 3 * b_[k]);
  });
}

template <class Law>
double BrickSystem<Law>::gradient(const double* q, double* grad) const {
  thread_local std::vector<double> per_interface, e;
  per_interface.resize(6 * a_.size());
  e.resize(a_.size());
  double* pi = per_interface.data();
  double* pe = e.data();
  const auto v = view();
  core::forall(exec_, a_.size(), [&](std::size_t k) { pe[k] = v.gradient_of(static_cast<int>(k), q, pi + 6 * k); });
  core::forall(exec_, num_bricks_, [&](std::size_t i) { v.gather(static_cast<int>(i), pi, grad); });
  return core::reduce_sum(exec_, a_.size(), [&](std::size_t k) { return pe[k]; });
}

template <class Law>
Eigen::SparseMatrix<double> BrickSystem<Law>::hessian(const double* q) const {
  Eigen::SparseMatrix<double> K = pattern_;
  hessian_values(q, K);
  return K;
}

template <class Law>
void BrickSystem<Law>::element_hessians(const double* q, double* h, bool secant) const {
  core::forall(exec_, a_.size(), [&](std::size_t k) {
    with_law(k, [&](const auto& law, const core::GaussRule& rule, const LawState* st) {
      interface_hessian(law, geometry(k), rule, q + 3 * a_[k], q + 3 * b_[k], h + 36 * k, st, secant);
    });
  });
}

template <class Law>
double BrickSystem<Law>::element_gradient(std::size_t k, const double* q, double* g) const {
  return with_law(k, [&](const auto& law, const core::GaussRule& rule, const LawState* st) {
    return interface_gradient(law, geometry(k), rule, q + 3 * a_[k], q + 3 * b_[k], g, st);
  });
}

template <class Law>
void BrickSystem<Law>::element_hessian(std::size_t k, const double* q, double* h) const {
  with_law(k, [&](const auto& law, const core::GaussRule& rule, const LawState* st) {
    interface_hessian(law, geometry(k), rule, q + 3 * a_[k], q + 3 * b_[k], h, st, false);
  });
}

template <class Law>
void BrickSystem<Law>::initial_hessian_values(Eigen::SparseMatrix<double>& K) const {
  thread_local std::vector<double> h;
  h.resize(36 * a_.size());
  double* ph = h.data();
  core::forall(exec_, a_.size(), [&](std::size_t k) { initial_element_hessian(k, ph + 36 * k); });
  scatter_hessian(ph, K);
}

template <class Law>
void BrickSystem<Law>::initial_element_hessian(std::size_t k, double* h) const {
  const double zero[3] = {0.0, 0.0, 0.0};
  const LawState fresh[core::kMaxGaussPoints]{};
  with_law(k, [&](const auto& law, const core::GaussRule& rule, const LawState* st) {
    interface_hessian(law, geometry(k), rule, zero, zero, h, st ? fresh : nullptr, false);
  });
}

template <class Law>
std::vector<double> BrickSystem<Law>::element_softening(const double* q) const {
  std::vector<double> out(a_.size(), 0.0);
  const int n = rule_.n;
  // each law slot's tangent at rest, once per call instead of once per interface
  std::array<std::array<double, 3>, kMaxLaws> c0{};
  for (int slot = 0; slot < kMaxLaws; ++slot) {
    auto& c = c0[static_cast<std::size_t>(slot)];
    laws_.of(slot).tangent(0.0, 0.0, LawState{}, c[0], c[1], c[2]);
  }
  for_each_mortar_gaps(q, [&](std::size_t k, const Law& law, const double* dn, const double* dt) {
    const LawState* st = state_of(k);
    const auto& c = c0[law_[k]];
    const double c0nn = c[0], c0nt = c[1], c0tt = c[2];
    const double scale = std::max(std::max(std::fabs(c0nn), std::fabs(c0tt)), 1e-300);
    double worst = 0.0;
    for (int p = 0; p < n; ++p) {
      double cnn, cnt, ctt;
      law.tangent(dn[p], dt[p], st[p], cnn, cnt, ctt);
      worst = std::max(
          {worst, std::fabs(cnn - c0nn) / scale, std::fabs(cnt - c0nt) / scale, std::fabs(ctt - c0tt) / scale});
    }
    out[k] = worst;
  });
  return out;
}

template <class Law>
std::vector<double> BrickSystem<Law>::element_failure_progress(const double* q) const {
  std::vector<double> out(a_.size(), 0.0);
  core::forall(exec_, a_.size(), [&](std::size_t k) { out[k] = element_progress(k, q); });
  return out;
}

template <class Law>
double BrickSystem<Law>::element_progress(std::size_t k, const double* q) const {
  if (is_link(k)) return 0.0;
  const Law& law = laws_.of(law_[k]);
  double dn[core::kMaxGaussPoints], dt[core::kMaxGaussPoints];
  gaps_of(k, q, dn, dt);
  const LawState* st = state_of(k);
  bool all_failed = true;
  double m = 1e300;
  for (int g = 0; g < rule_.n; ++g) {
    all_failed = all_failed && law.damage(st[g]) >= 1.0;
    m = std::min(m, law.failure_progress(dn[g], dt[g], st[g]));
  }
  return all_failed ? 0.0 : m;
}

template <class Law>
void BrickSystem<Law>::hessian_values(const double* q, Eigen::SparseMatrix<double>& K, bool secant) const {
  thread_local std::vector<double> h;
  h.resize(36 * a_.size());
  double* ph = h.data();
  element_hessians(q, ph, secant);
  scatter_hessian(ph, K);
}

template <class Law>
void BrickSystem<Law>::scatter_hessian(const double* ph, Eigen::SparseMatrix<double>& K) const {
  double* val = K.valuePtr();
  // Each particle owns its three columns; it gathers its incident interfaces' blocks in incidence order.
  core::forall(exec_, num_bricks_, [&](std::size_t i) {
    const int begin = row_block_offset_[i], end = row_block_offset_[i + 1];
    for (int p = begin; p < end; ++p) val[p] = 0.0;
    const int col_len = (end - begin) / 3;  // entries per column of this particle
    for (int s = incident_offset_[i]; s < incident_offset_[i + 1]; ++s) {
      const auto k = static_cast<std::size_t>(incident_interface_[static_cast<std::size_t>(s)]);
      const int side = incident_side_[static_cast<std::size_t>(s)];
      const double* H = ph + 36 * k;
      // column dofs of this particle within the element: 3 side .. 3 side + 2
      const int pos_a = block_pos_[4 * k + (side == 0 ? 0 : 2)];  // block of brick a in this column
      const int pos_b = block_pos_[4 * k + (side == 0 ? 1 : 3)];  // block of brick b
      for (int c = 0; c < 3; ++c) {
        double* column = val + begin + c * col_len;
        const int jc = 3 * side + c;
        for (int r = 0; r < 3; ++r) {
          column[3 * pos_a + r] += H[6 * r + jc];
          column[3 * pos_b + r] += H[6 * (3 + r) + jc];
        }
      }
    }
  });
}

template <class Law>
std::vector<double> BrickSystem<Law>::interface_energies(const double* q) const {
  std::vector<double> e(a_.size());
  const auto v = view();
  core::forall(exec_, a_.size(), [&](std::size_t k) {
    const auto kk = static_cast<int>(k);
    e[k] = v.energy_of(kk, q + 3 * a_[k], q + 3 * b_[k]);
  });
  return e;
}

template <class Law>
std::vector<double> BrickSystem<Law>::linearized_interface_energies(const double* q) const {
  std::vector<double> e(a_.size());
  core::forall(exec_, a_.size(), [&](std::size_t k) {
    const double zero[3] = {0.0, 0.0, 0.0};
    double H[36], qe[6];
    with_law(k, [&](const auto& law, const core::GaussRule& rule, const LawState* st) {
      interface_hessian(law, geometry(k), rule, zero, zero, H, st);
    });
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

template <class Law>
std::vector<int> BrickSystem<Law>::commit(const double* q) {
  std::vector<std::uint8_t> newly(a_.size(), 0);
  const int n = rule_.n;
  for_each_mortar_gaps(q, [&](std::size_t k, const Law& law, const double* dn, const double* dt) {
    LawState* st = state_.data() + static_cast<std::size_t>(n) * k;
    bool before = true, after = true;
    for (int p = 0; p < n; ++p) {
      before = before && law.damage(st[p]) >= 1.0;
      st[p] = law.updated(dn[p], dt[p], st[p]);
      after = after && law.damage(st[p]) >= 1.0;
    }
    newly[k] = static_cast<std::uint8_t>(after && !before);
  });
  std::vector<int> events;
  for (std::size_t k = 0; k < a_.size(); ++k)
    if (newly[k]) events.push_back(static_cast<int>(k));
  return events;
}

template <class Law>
template <class F>
std::vector<double> BrickSystem<Law>::per_mortar_interface(F&& f) const {
  std::vector<double> d(a_.size(), 0.0);
  for (std::size_t k = 0; k < a_.size(); ++k)
    if (!is_link(k)) d[k] = f(k, laws_.of(law_[k]), state_of(k));
  return d;
}

template <class Law>
std::vector<double> BrickSystem<Law>::damage() const {
  return per_mortar_interface([&](std::size_t, const Law& law, const LawState* st) {
    double s = 0.0;
    for (int p = 0; p < rule_.n; ++p) s += law.damage(st[p]);
    return s / rule_.n;
  });
}

template <class Law>
double BrickSystem<Law>::max_failure_progress(const double* q) const {
  const std::vector<double> p = element_failure_progress(q);
  double best = 0.0;
  for (double v : p) best = v > best ? v : best;
  return best;
}

template <class Law>
double BrickSystem<Law>::onset_progress() const {
  std::array<bool, kMaxLaws> used{};
  for (std::size_t k = 0; k < a_.size(); ++k)
    if (!is_link(k)) used[law_[k]] = true;
  double p = 1.0;
  for (int slot = 0; slot < kMaxLaws; ++slot)
    if (used[static_cast<std::size_t>(slot)]) p = std::min(p, laws_.of(slot).onset_progress());
  return p;
}

template <class Law>
bool BrickSystem<Law>::failed(std::size_t k) const {
  if (is_link(k)) return false;
  for (int p = 0; p < rule_.n; ++p)
    if (laws_.of(law_[k]).damage(state_of(k)[p]) < 1.0) return false;
  return true;
}

template <class Law>
std::vector<double> BrickSystem<Law>::interface_dissipation() const {
  return per_mortar_interface([&](std::size_t k, const Law& law, const LawState* st) {
    double s = 0.0;
    for (int p = 0; p < rule_.n; ++p) s += rule_.w[p] * law.dissipated(st[p]);
    return geometry_[k].scale * s;
  });
}

template <class Law>
EnergySplit BrickSystem<Law>::energy_split(const double* q) const {
  EnergySplit s;
  const auto diss = interface_dissipation();
  s.dissipated = core::reduce_sum(exec_, diss.size(), [&](std::size_t k) { return diss[k]; });
  s.stored = energy(q) - s.dissipated;
  return s;
}

}  // namespace toughness::brick_mortar
