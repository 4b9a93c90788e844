#include "peridynamics/forces.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace toughness::peridynamics {

// The structured fast path. On a regular grid, a point whose family is the complete stencil finds its k-th
// neighbour at index i + delta_k, the same for all such points. A tile of kPdTile consecutive such points
// is then evaluated stencil entry by stencil entry, with the points as the inner loop: the loads are
// contiguous and the square roots and divisions vectorise. Each point still sums its bonds in stencil
// order, through the per-bond kernels of the per-point gather (pmb_bond_weight, lps_dilatation_bond,
// lps_bond_weight, break_limit), and the library is compiled without floating-point contraction, so the two
// paths give bitwise the same forces (tested). Tiles touching a broken bond, a removed point or a no-fail
// point take the per-point gather. The per-point kernels remain the reference and the body a GPU runs.

namespace {

constexpr int T = kPdTile;

/// Lanes of the innermost loops: a compile-time trip count, so that they vectorise without runtime checks.
constexpr int W = 8;

/// The current bond vector of slot (t, d) of a tile and its squared length (the gather's bond_vector,
/// over contiguous arrays).
template <int D>
inline double tile_bond(const StencilBond& sb, const double* __restrict ux, const double* __restrict uy,
                        const double* __restrict uz, int t, std::int64_t d, double& ex, double& ey, double& ez) {
  ex = sb.xi[0] + (ux[t + d] - ux[t]);
  ey = sb.xi[1] + (uy[t + d] - uy[t]);
  ez = D == 3 ? sb.xi[2] + (uz[t + d] - uz[t]) : 0.0;
  return ex * ex + ey * ey + ez * ez;
}

/// Runs lane(t, on) over t in [0, nt) in blocks of W with compile-time trip counts; a last partial block
/// is the last W points again with `on` false for those already done (nt >= W). Returns the sum. The
/// lane is copied in, with every pointer it uses by value, so that the vectoriser sees invariant bases.
template <class Lane>
int blocked(int nt, const Lane lane) {
  int count = 0;
  const int full = nt - nt % W;
  for (int base = 0; base < nt; base += W) {
    const int b = base + W <= nt ? base : nt - W;
    const int first = base + W <= nt ? base : full;
    int oc = 0;
#pragma omp simd reduction(+ : oc)
    for (int l = 0; l < W; ++l) oc += lane(b + l, b + l >= first);
    count += oc;
  }
  return count;
}

/// After the lanes of a slot found bonds over l2: marks that slot broken in each point of the tile whose
/// bond there is over l2 (the lanes' own test, redone per point) and counts it in newly; returns the count.
template <int D>
int mark_tile_breaks(const FamilyView& fam, const StencilBond& sb, const double* __restrict ux,
                     const double* __restrict uy, const double* __restrict uz, std::int64_t d, double l2,
                     std::size_t i0, int nt, int slot, int* newly) {
  int total = 0;
  for (int t = 0; t < nt; ++t) {
    double ex, ey, ez;
    if (!over_stretched(tile_bond<D>(sb, ux, uy, uz, t, d, ex, ey, ez), l2)) continue;
    fam.broken[fam.row[i0 + static_cast<std::size_t>(t)] + slot] = 1;
    ++newly[i0 + static_cast<std::size_t>(t)];
    ++total;
  }
  return total;
}

template <int D>
int pmb_tile(const PmbLaw& law, const FamilyView& fam, const DisplacementView& u, const double* lim2,
             const std::int64_t* deltas, const std::uint16_t* pattern, int K, std::size_t i0, int nt, bool fracture,
             double* fx, double* fy, double* fz, int* newly) {
  alignas(64) double ax[T] = {}, ay[T] = {}, az[T] = {};
  const double* __restrict ux = u.ux + i0;
  const double* __restrict uy = u.uy + i0;
  const double* __restrict uz = u.uz + i0;
  const double* __restrict V = fam.volume + i0;
  const double* __restrict S = fam.scale + i0;
  int total = 0;
  for (int slot = 0; slot < K; ++slot) {
    const int k = pattern[slot];  // this slot of every point of the tile is stencil entry k ...
    const StencilBond sb = fam.stencil[k];
    const std::int64_t d = deltas[slot];  // ... with its neighbour d points further on
    const double l2 = break_limit(fracture, lim2, k);
    int over_count = 0;
    // Adding 0.0 for a broken or masked lane leaves the sum bitwise as skipping it does.
    double* __restrict axp = ax;
    double* __restrict ayp = ay;
    double* __restrict azp = az;
    const PmbLaw lw = law;
    auto lane = [=](int t, bool on) {
      double ex, ey, ez;
      const double r2 = tile_bond<D>(sb, ux, uy, uz, t, d, ex, ey, ez);
      const bool over = over_stretched(r2, l2);
      const double w = (over || !on) ? 0.0 : pmb_bond_weight(lw, std::sqrt(r2), sb, V[t + d], S[t], S[t + d]);
      axp[t] += w * ex;
      ayp[t] += w * ey;
      azp[t] += w * ez;
      return over && on ? 1 : 0;
    };
    over_count = blocked(nt, lane);
    if (over_count > 0) total += mark_tile_breaks<D>(fam, sb, ux, uy, uz, d, l2, i0, nt, slot, newly);
  }
  for (int t = 0; t < nt; ++t) {
    fx[i0 + static_cast<std::size_t>(t)] = ax[t];
    fy[i0 + static_cast<std::size_t>(t)] = ay[t];
    fz[i0 + static_cast<std::size_t>(t)] = az[t];
  }
  return total;
}

template <int D>
int lps_tile_dilatation(const LpsLaw& law, const FamilyView& fam, const DisplacementView& u, const LpsPointView& p,
                        const double* lim2, const std::int64_t* deltas, const std::uint16_t* pattern, int K,
                        std::size_t i0, int nt, bool fracture, int* newly) {
  alignas(64) double sum[T] = {}, mi[T] = {};
  const double* __restrict ux = u.ux + i0;
  const double* __restrict uy = u.uy + i0;
  const double* __restrict uz = u.uz + i0;
  const double* __restrict V = fam.volume + i0;
  int total = 0;
  for (int slot = 0; slot < K; ++slot) {
    const int k = pattern[slot];  // this slot of every point of the tile is stencil entry k ...
    const StencilBond sb = fam.stencil[k];
    const std::int64_t d = deltas[slot];  // ... with its neighbour d points further on
    const double l2 = break_limit(fracture, lim2, k);
    const double om = law.omega(sb.length);
    double* __restrict sp = sum;
    double* __restrict mp = mi;
    const int over_count = blocked(nt, [=](int t, bool on) {
      double ex, ey, ez;
      const double r2 = tile_bond<D>(sb, ux, uy, uz, t, d, ex, ey, ez);
      const bool over = lps_dilatation_bond(sb, om, V[t + d], r2, l2, on, sp[t], mp[t]);
      return over && on ? 1 : 0;
    });
    if (over_count > 0) total += mark_tile_breaks<D>(fam, sb, ux, uy, uz, d, l2, i0, nt, slot, newly);
  }
  for (int t = 0; t < nt; ++t) lps_finish_point<D>(law, p, static_cast<int>(i0) + t, sum[t], mi[t]);
  return total;
}

template <int D>
void lps_tile_force(const LpsLaw& law, const FamilyView& fam, const DisplacementView& u, const LpsPointView& p,
                    const std::int64_t* deltas, const std::uint16_t* pattern, int K, std::size_t i0, int nt, double* fx,
                    double* fy, double* fz) {
  alignas(64) double ax[T] = {}, ay[T] = {}, az[T] = {};
  const double* __restrict ux = u.ux + i0;
  const double* __restrict uy = u.uy + i0;
  const double* __restrict uz = u.uz + i0;
  const double* __restrict V = fam.volume + i0;
  const double* __restrict q = p.q + i0;
  const double* __restrict th = p.theta + i0;
  const double* __restrict bm = p.bm + i0;
  for (int slot = 0; slot < K; ++slot) {
    const int k = pattern[slot];  // this slot of every point of the tile is stencil entry k ...
    const StencilBond sb = fam.stencil[k];
    const std::int64_t d = deltas[slot];  // ... with its neighbour d points further on
    double* __restrict axp = ax;
    double* __restrict ayp = ay;
    double* __restrict azp = az;
    const LpsLaw lw = law;
    blocked(nt, [=](int t, bool on) {
      double ex, ey, ez;
      const double r = std::sqrt(tile_bond<D>(sb, ux, uy, uz, t, d, ex, ey, ez));
      const double w =
          on ? lps_bond_weight<D>(lw, r, sb, V[t + d], q[t], q[t + d], bm[t], bm[t + d], th[t], th[t + d]) : 0.0;
      axp[t] += w * ex;
      ayp[t] += w * ey;
      azp[t] += w * ez;
      return 0;
    });
  }
  for (int t = 0; t < nt; ++t) {
    fx[i0 + static_cast<std::size_t>(t)] = ax[t];
    fy[i0 + static_cast<std::size_t>(t)] = ay[t];
    fz[i0 + static_cast<std::size_t>(t)] = az[t];
  }
}

}  // namespace

ForceModel::ForceModel(PdModel& model, PdLaw law) : model_(model), law_(law) {
  const std::size_t n = model_.size();
  newly_.assign(n, 0);
  bound_.assign(n, 0.0);
  FamilyView fam = view_of(model_);
  if (const auto* lps = std::get_if<LpsLaw>(&law_)) {
    if (lps->d != model_.spatial_dim()) throw std::invalid_argument("LPS law and grid differ in dimension");
    lim2_ = stretch_limits(model_.stencil, lps->s0);
    m_.assign(n, 0.0);
    bm_.assign(n, 0.0);
    theta_.assign(n, 0.0);
    q_.assign(n, 0.0);
    std::vector<double> g(n, 0.0);
    const int d = lps->d;
    for (std::size_t i = 0; i < n; ++i) {
      m_[i] = lps_weighted_volume(*lps, fam, static_cast<int>(i), false);
      bm_[i] = m_[i] > 0.0 ? lps->B / m_[i] : 0.0;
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
    lim2_ = stretch_limits(model_.stencil, pmb.s0);
    for (std::size_t i = 0; i < n; ++i) bound_[i] = pmb_point_stiffness_bound(pmb, fam, static_cast<int>(i));
  }
  refresh();
}

void ForceModel::refresh() {
  const PdModel& m = model_;
  const std::size_t n = m.size();
  // A point is regular when its bonds are intact and neither end is a no-fail point. Points whose rows
  // have the same stencil entries at the same index offsets share a pattern: a tile of such consecutive
  // points loads its k-th neighbours from one contiguous range.
  pattern_begin_.assign(1, 0);
  pattern_k_.clear();
  pattern_d_.clear();
  std::vector<std::int64_t> pattern_of(n, -1);
  std::int64_t last = -1;
  for (std::size_t i = 0; i < n; ++i) {
    if (m.no_fail[i] || m.row[i + 1] == m.row[i]) continue;
    bool ok = true;
    for (auto s = m.row[i]; s < m.row[i + 1] && ok; ++s) {
      const auto slot = static_cast<std::size_t>(s);
      ok = !m.broken[slot] && !m.no_fail[static_cast<std::size_t>(m.neighbor[slot])];
    }
    if (!ok) continue;
    const auto r0 = static_cast<std::size_t>(m.row[i]);
    const auto len = static_cast<std::size_t>(m.row[i + 1] - m.row[i]);
    auto same = [&](std::int64_t p) {
      const auto pb = pattern_begin_[static_cast<std::size_t>(p)], pe = pattern_begin_[static_cast<std::size_t>(p) + 1];
      if (pe - pb != len) return false;
      for (std::size_t q = 0; q < len; ++q)
        if (pattern_k_[pb + q] != m.bond[r0 + q] ||
            pattern_d_[pb + q] != static_cast<std::int64_t>(m.neighbor[r0 + q]) - static_cast<std::int64_t>(i))
          return false;
      return true;
    };
    if (last < 0 || !same(last)) {
      // Patterns recur row after row: look back over the few most recent ones.
      last = -1;
      const auto np = static_cast<std::int64_t>(pattern_begin_.size()) - 1;
      for (std::int64_t p = np - 1; p >= 0 && p >= np - 64 && last < 0; --p)
        if (same(p)) last = p;
      if (last < 0) {
        for (std::size_t q = 0; q < len; ++q) {
          pattern_k_.push_back(m.bond[r0 + q]);
          pattern_d_.push_back(static_cast<std::int64_t>(m.neighbor[r0 + q]) - static_cast<std::int64_t>(i));
        }
        pattern_begin_.push_back(static_cast<std::uint32_t>(pattern_k_.size()));
        last = static_cast<std::int64_t>(pattern_begin_.size()) - 2;
      }
    }
    pattern_of[i] = last;
  }
  // Runs of consecutive points with one pattern, at most kPdTile per chunk; a run shorter than the
  // vector width W is left to the gather, and no chunk leaves a remainder shorter than W.
  chunks_.clear();
  for (std::size_t i = 0; i < n;) {
    std::size_t e = i + 1;
    while (e < n && pattern_of[e] == pattern_of[i]) ++e;
    const bool fast = pattern_of[i] >= 0 && e - i >= static_cast<std::size_t>(W);
    for (std::size_t b = i; b < e;) {
      std::size_t size = std::min<std::size_t>(fast ? static_cast<std::size_t>(T) : static_cast<std::size_t>(T), e - b);
      if (fast && e - (b + size) > 0 && e - (b + size) < static_cast<std::size_t>(W))
        size -= static_cast<std::size_t>(W);
      chunks_.push_back({static_cast<std::uint32_t>(b), static_cast<std::uint16_t>(size),
                         static_cast<std::uint8_t>(fast), fast ? static_cast<std::uint32_t>(pattern_of[i]) : 0u});
      b += size;
    }
    i = e;
  }
}

std::size_t ForceModel::fast_tiles() const {
  std::size_t c = 0;
  for (const auto& ch : chunks_) c += ch.fast ? ch.size : 0;
  return c;
}

double ForceModel::stable_time_step(double rho) const {
  double dt = std::numeric_limits<double>::infinity();
  for (double b : bound_)
    if (b > 0.0) dt = std::min(dt, 2.0 / std::sqrt(b / rho));
  return dt;
}

template <int D>
std::size_t ForceModel::forces_d(const core::Exec& exec, const Field3& u, Field3& f, bool fracture) {
  const FamilyView fam = view_of(model_);
  const DisplacementView uv = view_of(u);
  double* fx = f.x.data();
  double* fy = f.y.data();
  double* fz = f.z.data();
  int* newly = newly_.data();
  Chunk* chunks = chunks_.data();
  const bool use_fast = fast_path_;
  const std::int64_t* pd = pattern_d_.data();
  const std::uint32_t* pbegin = pattern_begin_.data();
  const std::uint16_t* pk = pattern_k_.data();
  const double* lim2 = lim2_.data();
  if (const auto* pmb = std::get_if<PmbLaw>(&law_)) {
    const PmbLaw law = *pmb;
    core::forall(exec, chunks_.size(), [=](std::size_t c) {
      Chunk& ch = chunks[c];
      const std::size_t i0 = ch.begin, i1 = i0 + ch.size;
      for (std::size_t i = i0; i < i1; ++i) newly[i] = 0;
      if (use_fast && ch.fast) {
        const auto K = static_cast<int>(pbegin[ch.pattern + 1] - pbegin[ch.pattern]);
        if (pmb_tile<D>(law, fam, uv, lim2, pd + pbegin[ch.pattern], pk + pbegin[ch.pattern], K, i0, ch.size, fracture,
                        fx, fy, fz, newly) > 0)
          ch.fast = 0;
        return;
      }
      for (std::size_t i = i0; i < i1; ++i) {
        double a, b, cc;
        newly[i] = pmb_point_force<D>(law, fam, uv, lim2, static_cast<int>(i), fracture, a, b, cc);
        fx[i] = a;
        fy[i] = b;
        fz[i] = cc;
        if (newly[i] > 0) ch.fast = 0;
      }
    });
  } else {
    const LpsLaw law = std::get<LpsLaw>(law_);
    const LpsPointView pv{m_.data(), bm_.data(), theta_.data(), q_.data()};
    core::forall(exec, chunks_.size(), [=](std::size_t c) {
      Chunk& ch = chunks[c];
      const std::size_t i0 = ch.begin, i1 = i0 + ch.size;
      for (std::size_t i = i0; i < i1; ++i) newly[i] = 0;
      if (use_fast && ch.fast) {
        const auto K = static_cast<int>(pbegin[ch.pattern + 1] - pbegin[ch.pattern]);
        if (lps_tile_dilatation<D>(law, fam, uv, pv, lim2, pd + pbegin[ch.pattern], pk + pbegin[ch.pattern], K, i0,
                                   ch.size, fracture, newly) > 0)
          ch.fast = 0;
        return;
      }
      for (std::size_t i = i0; i < i1; ++i) {
        newly[i] = lps_point_dilatation<D>(law, fam, uv, pv, lim2, static_cast<int>(i), fracture);
        if (newly[i] > 0) ch.fast = 0;
      }
    });
    core::forall(exec, chunks_.size(), [=](std::size_t c) {
      const Chunk& ch = chunks[c];
      const std::size_t i0 = ch.begin, i1 = i0 + ch.size;
      if (use_fast && ch.fast) {
        const auto K = static_cast<int>(pbegin[ch.pattern + 1] - pbegin[ch.pattern]);
        lps_tile_force<D>(law, fam, uv, pv, pd + pbegin[ch.pattern], pk + pbegin[ch.pattern], K, i0, ch.size, fx, fy,
                          fz);
        return;
      }
      for (std::size_t i = i0; i < i1; ++i) {
        double a, b, cc;
        lps_point_force<D>(law, fam, uv, pv, static_cast<int>(i), a, b, cc);
        fx[i] = a;
        fy[i] = b;
        fz[i] = cc;
      }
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
    const LpsPointView pv{m_.data(), bm_.data(), theta_.data(), q_.data()};
    const double* lim2 = lim2_.data();
    // Dilatation without breaking: the energy of the current bond states.
    core::forall(exec, n,
                 [=](std::size_t i) { lps_point_dilatation<D>(law, fam, uv, pv, lim2, static_cast<int>(i), false); });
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
