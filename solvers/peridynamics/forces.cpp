#include "peridynamics/forces.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace toughness::peridynamics {

// The structured fast path. On a regular grid the k-th bond of a point is to the point delta_k further on,
// the same for every point whose family has that stencil entry. A tile of up to kPdTile consecutive points
// is evaluated slot by slot over the union of its points' families, with the points as the inner loop:
// the loads are contiguous and the square roots and divisions vectorise. A lane whose point lacks the
// slot (near a face, a notch or the end of a row) is masked off and adds 0.0. Each point still sums its
// bonds in its own row's order (the union is sorted by offset, as every row is), through the per-bond
// kernels of the per-point gather (pmb_bond_weight, lps_dilatation_bond, lps_bond_weight, break_limit),
// and the library is compiled without floating-point contraction, so the two paths give bitwise the same
// forces (tested). Tiles touching a broken bond, a removed point or a no-fail point take the per-point
// gather. The per-point kernels remain the reference and the body a GPU runs.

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

/// Runs lane(t, mask) over t in [0, nt) in blocks of W with compile-time trip counts, mask holding the
/// lanes that are real bonds (bit t for point t); a last partial block is the last W points again, with
/// the bits of those already done cleared (nt >= W). Returns the sum. The lane is copied in, with every
/// pointer it uses by value, so that the vectoriser sees invariant bases.
template <class Lane>
int blocked(int nt, std::uint32_t mask, const Lane lane) {
  int count = 0;
  const int full = nt - nt % W;
  for (int base = 0; base < nt; base += W) {
    const int b = base + W <= nt ? base : nt - W;
    const std::uint32_t m = base + W <= nt ? mask : mask & ~((1u << full) - 1u);
    int oc = 0;
#pragma omp simd reduction(+ : oc)
    for (int l = 0; l < W; ++l) oc += lane(b + l, m);
    count += oc;
  }
  return count;
}

/// Whether lane t of a tile slot with lane mask `mask` is a real bond. Written as the sign of the mask
/// shifted to put bit t on top, in 64 bits like the lanes' doubles: GCC vectorises that comparison, but
/// not a bit extracted as a bool.
inline bool lane_on(std::uint32_t mask, int t) {
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(mask) << static_cast<std::uint64_t>(63 - t)) < 0;
}

/// After the lanes of a slot found bonds over l2: marks that bond broken in each point of the tile whose
/// bond there is over l2 (the lanes' own test, redone per point) and counts it in newly; returns the count.
template <int D>
int mark_tile_breaks(const FamilyView& fam, const StencilBond& sb, const double* __restrict ux,
                     const double* __restrict uy, const double* __restrict uz, std::int64_t d, std::uint32_t mask,
                     double l2, std::size_t i0, int nt, int* newly) {
  int total = 0;
  for (int t = 0; t < nt; ++t) {
    double ex, ey, ez;
    if (!lane_on(mask, t) || !over_stretched(tile_bond<D>(sb, ux, uy, uz, t, d, ex, ey, ez), l2)) continue;
    const std::size_t i = i0 + static_cast<std::size_t>(t);
    const auto j = static_cast<std::int32_t>(static_cast<std::int64_t>(i) + d);
    const std::int32_t* slot = std::lower_bound(fam.neighbor + fam.row[i], fam.neighbor + fam.row[i + 1], j);
    fam.broken[slot - fam.neighbor] = 1;
    ++newly[i0 + static_cast<std::size_t>(t)];
    ++total;
  }
  return total;
}

template <int D>
int pmb_tile(const PmbLaw& law, const FamilyView& fam, const DisplacementView& u, const double* lim2,
             const std::int64_t* deltas, const std::uint16_t* pattern, const std::uint32_t* masks, int K,
             std::size_t i0, int nt, bool fracture, double* fx, double* fy, double* fz, int* newly) {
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
    const std::int64_t d = deltas[slot];     // ... with its neighbour d points further on
    const std::uint32_t mask = masks[slot];  // ... in the lanes whose points have it
    const double l2 = break_limit(fracture, lim2, k);
    int over_count = 0;
    // Adding 0.0 for a broken or masked lane leaves the sum bitwise as skipping it does.
    double* __restrict axp = ax;
    double* __restrict ayp = ay;
    double* __restrict azp = az;
    const PmbLaw lw = law;
    auto lane = [=](int t, std::uint32_t m) {
      const bool on = lane_on(m, t);
      double ex, ey, ez;
      const double r2 = tile_bond<D>(sb, ux, uy, uz, t, d, ex, ey, ez);
      const bool over = over_stretched(r2, l2);
      // Evaluated in every lane, then selected: loads under a condition would not vectorise.
      const double wb = pmb_bond_weight(lw, std::sqrt(r2), sb, V[t + d], S[t], S[t + d]);
      const double w = (over || !on) ? 0.0 : wb;
      axp[t] += w * ex;
      ayp[t] += w * ey;
      azp[t] += w * ez;
      return over && on ? 1 : 0;
    };
    over_count = blocked(nt, mask, lane);
    if (over_count > 0) total += mark_tile_breaks<D>(fam, sb, ux, uy, uz, d, mask, l2, i0, nt, newly);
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
                        const double* lim2, const std::int64_t* deltas, const std::uint16_t* pattern,
                        const std::uint32_t* masks, int K, std::size_t i0, int nt, bool fracture, int* newly) {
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
    const std::uint32_t mask = masks[slot];
    const double l2 = break_limit(fracture, lim2, k);
    const double om = law.omega(sb.length);
    double* __restrict sp = sum;
    double* __restrict mp = mi;
    const int over_count = blocked(nt, mask, [=](int t, std::uint32_t m) {
      const bool on = lane_on(m, t);
      double ex, ey, ez;
      const double r2 = tile_bond<D>(sb, ux, uy, uz, t, d, ex, ey, ez);
      const bool over = lps_dilatation_bond(sb, om, V[t + d], r2, l2, on, sp[t], mp[t]);
      return over && on ? 1 : 0;
    });
    if (over_count > 0) total += mark_tile_breaks<D>(fam, sb, ux, uy, uz, d, mask, l2, i0, nt, newly);
  }
  for (int t = 0; t < nt; ++t) lps_finish_point<D>(law, p, static_cast<int>(i0) + t, sum[t], mi[t]);
  return total;
}

template <int D>
void lps_tile_force(const LpsLaw& law, const FamilyView& fam, const DisplacementView& u, const LpsPointView& p,
                    const std::int64_t* deltas, const std::uint16_t* pattern, const std::uint32_t* masks, int K,
                    std::size_t i0, int nt, double* fx, double* fy, double* fz) {
  alignas(64) double ax[T] = {}, ay[T] = {}, az[T] = {};
  const double* __restrict ux = u.ux + i0;
  const double* __restrict uy = u.uy + i0;
  const double* __restrict uz = u.uz + i0;
  const double* __restrict V = fam.volume + i0;
  const double* __restrict q = p.q + i0;
  const double* __restrict bt = p.bt + i0;
  const double* __restrict bm = p.bm + i0;
  for (int slot = 0; slot < K; ++slot) {
    const int k = pattern[slot];  // this slot of every point of the tile is stencil entry k ...
    const StencilBond sb = fam.stencil[k];
    const std::int64_t d = deltas[slot];  // ... with its neighbour d points further on
    const std::uint32_t mask = masks[slot];
    double* __restrict axp = ax;
    double* __restrict ayp = ay;
    double* __restrict azp = az;
    const LpsLaw lw = law;
    blocked(nt, mask, [=](int t, std::uint32_t m) {
      const bool on = lane_on(m, t);
      double ex, ey, ez;
      const double r = std::sqrt(tile_bond<D>(sb, ux, uy, uz, t, d, ex, ey, ez));
      const double wb = lps_bond_weight(lw, r, sb, V[t + d], q[t], q[t + d], bm[t], bm[t + d], bt[t], bt[t + d]);
      const double w = on ? wb : 0.0;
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
    bt_.assign(n, 0.0);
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

namespace {

/// A regular point: intact bonds, neither end a no-fail point, a non-empty family.
bool regular_point(const PdModel& m, std::size_t i) {
  if (m.no_fail[i] || m.row[i + 1] == m.row[i]) return false;
  for (auto s = m.row[i]; s < m.row[i + 1]; ++s) {
    const auto slot = static_cast<std::size_t>(s);
    if (m.broken[slot] || m.no_fail[static_cast<std::size_t>(m.neighbor[slot])]) return false;
  }
  return true;
}

/// One slot of a tile: stencil entry k at index offset d, present in the lanes set in mask.
struct TileSlot {
  std::int64_t d;
  std::uint16_t k;
  std::uint32_t mask;
  bool operator==(const TileSlot&) const = default;
};

/// The union of the families of a run of points, slots ordered by offset (each row is sorted by
/// neighbour, so every point's own slots are a subsequence of it, in its own order).
class TileBuilder {
 public:
  TileBuilder(const PdModel& m, std::size_t i0) : m_(m), i0_(i0) {}
  /// Adds point i0 + size() when the tile stays at least `fill` full and reads in bounds; else false.
  bool add(double fill) {
    const std::size_t i = i0_ + count_;
    const auto lane = static_cast<std::uint32_t>(count_);
    std::vector<TileSlot> merged;
    merged.reserve(slots_.size() + static_cast<std::size_t>(m_.row[i + 1] - m_.row[i]));
    std::size_t a = 0;
    for (auto s = m_.row[i]; s < m_.row[i + 1]; ++s) {
      const auto q = static_cast<std::size_t>(s);
      const TileSlot t{static_cast<std::int64_t>(m_.neighbor[q]) - static_cast<std::int64_t>(i), m_.bond[q],
                       1u << lane};
      while (a < slots_.size() && (slots_[a].d < t.d || (slots_[a].d == t.d && slots_[a].k < t.k)))
        merged.push_back(slots_[a++]);
      if (a < slots_.size() && slots_[a].d == t.d && slots_[a].k == t.k)
        merged.push_back({t.d, t.k, slots_[a++].mask | t.mask});
      else
        merged.push_back(t);
    }
    while (a < slots_.size()) merged.push_back(slots_[a++]);
    const std::size_t visits = visits_ + static_cast<std::size_t>(m_.row[i + 1] - m_.row[i]);
    const auto lanes = static_cast<std::int64_t>(count_ + 1);
    // Every lane of every slot loads its neighbour, present or not: those loads must stay in the arrays.
    const auto n = static_cast<std::int64_t>(m_.size());
    const auto first = static_cast<std::int64_t>(i0_);
    const bool inside = merged.front().d + first >= 0 && merged.back().d + first + lanes - 1 < n;
    if (!inside || static_cast<double>(visits) < fill * static_cast<double>(merged.size() * (count_ + 1))) return false;
    slots_ = std::move(merged);
    visits_ = visits;
    ++count_;
    return true;
  }
  std::size_t size() const { return count_; }
  const std::vector<TileSlot>& slots() const { return slots_; }

 private:
  const PdModel& m_;
  std::size_t i0_;
  std::size_t count_ = 0;
  std::size_t visits_ = 0;
  std::vector<TileSlot> slots_;
};

}  // namespace

void ForceModel::refresh() {
  const PdModel& m = model_;
  const std::size_t n = m.size();
  // Runs of consecutive regular points are cut into tiles of at most kPdTile points. A tile's slots are
  // the union of its points' families; a lane whose point lacks a slot is masked off. A tile is kept
  // while at least kMinFill of its lane-slots are real bonds (a masked lane costs about a third of a
  // gathered bond); points left out take the per-point gather.
  constexpr double kMinFill = 0.6;
  pattern_begin_.assign(1, 0);
  pattern_k_.clear();
  pattern_d_.clear();
  pattern_m_.clear();
  chunks_.clear();
  auto same = [&](std::size_t p, const std::vector<TileSlot>& t) {
    const auto pb = pattern_begin_[p], pe = pattern_begin_[p + 1];
    if (pe - pb != t.size()) return false;
    for (std::size_t q = 0; q < t.size(); ++q)
      if (pattern_k_[pb + q] != t[q].k || pattern_d_[pb + q] != t[q].d || pattern_m_[pb + q] != t[q].mask) return false;
    return true;
  };
  auto pattern_of = [&](const std::vector<TileSlot>& t) {
    // Tiles recur row after row: look back over the most recent patterns.
    const std::size_t np = pattern_begin_.size() - 1;
    for (std::size_t p = np; p-- > 0 && p + 64 >= np;)
      if (same(p, t)) return static_cast<std::uint32_t>(p);
    for (const auto& e : t) {
      pattern_k_.push_back(e.k);
      pattern_d_.push_back(e.d);
      pattern_m_.push_back(e.mask);
    }
    pattern_begin_.push_back(static_cast<std::uint32_t>(pattern_k_.size()));
    return static_cast<std::uint32_t>(np);
  };
  auto gather = [&](std::size_t i, std::size_t k) {  // consecutive gathered points share a chunk
    Chunk* last = chunks_.empty() ? nullptr : &chunks_.back();
    if (last && !last->fast && last->begin + last->size == i && last->size + k <= static_cast<std::size_t>(T))
      last->size = static_cast<std::uint16_t>(last->size + k);
    else
      chunks_.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint16_t>(k), 0, 0});
  };
  for (std::size_t i = 0; i < n;) {
    if (!regular_point(m, i)) {
      gather(i, 1);
      ++i;
      continue;
    }
    TileBuilder tile(m, i);
    while (tile.size() < static_cast<std::size_t>(T) && i + tile.size() < n && regular_point(m, i + tile.size()) &&
           tile.add(kMinFill)) {
    }
    if (tile.size() < static_cast<std::size_t>(W)) {
      // Too short for the lanes: these points take the gather.
      const std::size_t k = std::max<std::size_t>(tile.size(), 1);
      gather(i, k);
      i += k;
      continue;
    }
    chunks_.push_back(
        {static_cast<std::uint32_t>(i), static_cast<std::uint16_t>(tile.size()), 1, pattern_of(tile.slots())});
    i += tile.size();
  }
}

std::size_t ForceModel::fast_tiles() const {
  std::size_t c = 0;
  for (const auto& ch : chunks_) c += ch.fast ? ch.size : 0;
  return c;
}

double ForceModel::tile_fill() const {
  double bonds = 0.0, lanes = 0.0;
  for (const auto& ch : chunks_) {
    if (!ch.fast) continue;
    bonds += static_cast<double>(model_.row[ch.begin + ch.size] - model_.row[ch.begin]);
    lanes +=
        static_cast<double>(ch.size) * static_cast<double>(pattern_begin_[ch.pattern + 1] - pattern_begin_[ch.pattern]);
  }
  return lanes > 0.0 ? bonds / lanes : 0.0;
}

double PointForces::stable_time_step(double rho) const {
  double dt = std::numeric_limits<double>::infinity();
  for (double b : stiffness_bound())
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
  const std::uint32_t* pm = pattern_m_.data();
  const double* lim2 = lim2_.data();
  if (const auto* pmb = std::get_if<PmbLaw>(&law_)) {
    const PmbLaw law = *pmb;
    core::forall(exec, chunks_.size(), [=](std::size_t c) {
      Chunk& ch = chunks[c];
      const std::size_t i0 = ch.begin, i1 = i0 + ch.size;
      for (std::size_t i = i0; i < i1; ++i) newly[i] = 0;
      if (use_fast && ch.fast) {
        const auto K = static_cast<int>(pbegin[ch.pattern + 1] - pbegin[ch.pattern]);
        if (pmb_tile<D>(law, fam, uv, lim2, pd + pbegin[ch.pattern], pk + pbegin[ch.pattern], pm + pbegin[ch.pattern],
                        K, i0, ch.size, fracture, fx, fy, fz, newly) > 0)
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
    const LpsPointView pv{m_.data(), bm_.data(), theta_.data(), q_.data(), bt_.data()};
    core::forall(exec, chunks_.size(), [=](std::size_t c) {
      Chunk& ch = chunks[c];
      const std::size_t i0 = ch.begin, i1 = i0 + ch.size;
      for (std::size_t i = i0; i < i1; ++i) newly[i] = 0;
      if (use_fast && ch.fast) {
        const auto K = static_cast<int>(pbegin[ch.pattern + 1] - pbegin[ch.pattern]);
        if (lps_tile_dilatation<D>(law, fam, uv, pv, lim2, pd + pbegin[ch.pattern], pk + pbegin[ch.pattern],
                                   pm + pbegin[ch.pattern], K, i0, ch.size, fracture, newly) > 0)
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
        lps_tile_force<D>(law, fam, uv, pv, pd + pbegin[ch.pattern], pk + pbegin[ch.pattern], pm + pbegin[ch.pattern],
                          K, i0, ch.size, fx, fy, fz);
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
    const LpsPointView pv{m_.data(), bm_.data(), theta_.data(), q_.data(), bt_.data()};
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
