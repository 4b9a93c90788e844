#include "peridynamics/forces.hpp"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <experimental/simd>
#include <limits>
#include <stdexcept>

namespace toughness::peridynamics {

// The structured fast path. On a regular grid the k-th bond of a point is to the point delta_k further on,
// the same for every point whose family has that stencil entry. A tile of up to kPdTile consecutive points
// is evaluated in blocks of W points, each as one SIMD vector: a block goes through the union of its
// tile's families slot by slot, with its sums in registers, so that every load is contiguous and the
// square roots and divisions are vector instructions. A lane whose point lacks the slot (near a face, a
// notch or the end of a row) is masked off and adds 0.0. Each point still sums its bonds in its own row's
// order (the union is sorted by offset, as every row is), through the per-bond kernels of the per-point
// gather (bond_vector_of, pmb_bond_weight, lps_extension_term, lps_bond_weight) instantiated for SIMD
// vectors (std::experimental::simd), and the library is compiled without floating-point contraction, so
// the two paths give bitwise the same forces (tested). A tile in which a bond breaks is done again by the
// gather, which marks the bonds; tiles touching a broken bond, a removed point or a no-fail point take
// the gather from then on. The per-point kernels remain the reference and the body a GPU runs.

namespace {

namespace stdx = std::experimental;

constexpr int T = kPdTile;

/// Points per block: one SIMD vector of doubles (a 512-bit register with AVX-512). The tile loops are
/// flattened (every call inlined): GCC's inlining budget for this file otherwise leaves std::experimental's
/// operators out of line, with their vectors passed through memory (three times slower).
constexpr int W = 8;
using Vd = stdx::fixed_size_simd<double, W>;
using Vm = Vd::mask_type;

inline Vd load(const double* p) { return Vd(p, stdx::element_aligned); }

/// Square roots of the lanes, which GCC turns into one vector square root (stdx::sqrt does the same but
/// draws a false -Wmaybe-uninitialized from GCC 12's AVX-512 header).
inline Vd sqrt_lanes(const Vd& x) {
  return Vd([&](auto l) { return std::sqrt(static_cast<double>(x[l])); });
}

/// The lanes set in `bits` (bit l for lane l), as a mask: libstdc++'s bitset constructor of simd_mask,
/// one mask-register move with AVX-512.
inline Vm lanes_of(std::uint32_t bits) { return Vm::__from_bitset(std::bitset<W>(bits)); }

/// One block of a tile: points i0 + b .. i0 + b + W - 1, of which the first `skip` are done by the
/// previous block (a last partial block is the last W points of the tile again; nt >= W).
struct Block {
  int b;
  int skip;
};

template <class Body>
void for_blocks(int nt, const Body& body) {
  for (int base = 0; base < nt; base += W) {
    const int b = base + W <= nt ? base : nt - W;
    body(Block{b, base - b});
  }
}

/// The lanes of a tile slot whose lanes are `mask`, within block bl.
inline Vm block_lanes(std::uint32_t mask, const Block& bl) {
  return lanes_of((mask >> static_cast<unsigned>(bl.b)) & ~((1u << static_cast<unsigned>(bl.skip)) - 1u));
}

/// Stores v to p[skip .. W - 1] (the block's own lanes).
inline void store_block(const Vd& v, double* p, int skip) {
  static const Vd lane([](auto l) { return static_cast<double>(l); });
  stdx::where(lane >= static_cast<double>(skip), v).copy_to(p, stdx::element_aligned);
}

/// A block's points: their displacement arrays from the block's first point on, and their own
/// displacements.
template <int D>
struct BlockPoints {
  const double *ux, *uy, *uz;
  Vd ui[3];
  BlockPoints(const DisplacementView& u, std::size_t i0) : ux(u.ux + i0), uy(u.uy + i0), uz(u.uz + i0) {
    ui[0] = load(ux);
    ui[1] = load(uy);
    ui[2] = D == 3 ? load(uz) : Vd(0.0);
  }
};

/// One slot of a block: its stencil entry k, index offset d, the lanes that have it, and the current bond
/// vectors of those bonds (bond_vector_of over the lanes) with their squared lengths.
struct SlotBonds {
  const StencilBond& sb;
  std::uint32_t k;
  std::int64_t d;
  Vm on;
  Vd ex, ey, ez, r2;
  template <int D>
  SlotBonds(const FamilyView& fam, const TileSlot& sl, const Block& bl, const BlockPoints<D>& pt)
      : sb(fam.stencil[sl.k]), k(sl.k), d(sl.d), on(block_lanes(sl.mask, bl)) {
    r2 = bond_vector_of<D>(sb, pt.ui[0], pt.ui[1], pt.ui[2], load(pt.ux + d), load(pt.uy + d),
                           D == 3 ? load(pt.uz + d) : Vd(0.0), ex, ey, ez);
  }
};

/// The slots of a tile and its points.
struct TileView {
  const TileSlot* slots;
  int K;
  std::size_t i0;
  int nt;
};

/// The tile of pattern p (its slots are slots[begin[p], begin[p + 1])) on points i0 .. i0 + nt - 1.
inline TileView tile_view(const TileSlot* slots, const std::uint32_t* begin, std::uint32_t p, std::size_t i0, int nt) {
  return {slots + begin[p], static_cast<int>(begin[p + 1] - begin[p]), i0, nt};
}

/// Per stencil entry, what the tiles read instead of computing per slot: the limit of break_limit for
/// this call (lim2, or +infinity without fracture) and, for LPS, lps_extension_coefficient and
/// lps_force_coefficient; per point, LPS's m~ of the intact family.
struct TileLaw {
  const double* limit;
  const double* c_ext;
  const double* c_force;
  const double* m_full;
};

/// PMB forces of a tile's points. When a lane finds a bond over its limit the tile is done again by the
/// per-point gather, which breaks the bonds and gives the same forces; returns the bonds it broke.
template <int D>
[[gnu::flatten]] int pmb_tile(const PmbLaw& law, const FamilyView& fam, const DisplacementView& u, const double* lim2,
                              const TileLaw& tl, const TileView& tv, bool fracture, double* fx, double* fy, double* fz,
                              int* newly) {
  Vm over(false);
  for_blocks(tv.nt, [&](const Block& bl) {
    Vm ov(false);
    const std::size_t i0 = tv.i0 + static_cast<std::size_t>(bl.b);
    const double *V = fam.volume + i0, *S = fam.scale + i0;
    const BlockPoints<D> pt(u, i0);
    const Vd si = load(S);
    Vd ax(0.0), ay(0.0), az(0.0);
    for (int slot = 0; slot < tv.K; ++slot) {
      // this slot of every point of the tile is stencil entry k, with its neighbour d points further on,
      // in the lanes whose points have it
      const SlotBonds b(fam, tv.slots[slot], bl, pt);
      ov = ov || (b.on && b.r2 > Vd(tl.limit[b.k]));
      // Evaluated in every lane, then selected. Adding 0.0 for a masked lane leaves the sum bitwise as
      // skipping it does.
      Vd w = pmb_bond_weight<Vd>(law, sqrt_lanes(b.r2), b.sb, load(V + b.d), si, load(S + b.d));
      stdx::where(!b.on, w) = 0.0;
      ax += w * b.ex;
      ay += w * b.ey;
      az += w * b.ez;
    }
    over = over || ov;
    store_block(ax, fx + i0, bl.skip);
    store_block(ay, fy + i0, bl.skip);
    store_block(az, fz + i0, bl.skip);
  });
  if (!stdx::any_of(over)) return 0;
  int total = 0;
  for (std::size_t i = tv.i0; i < tv.i0 + static_cast<std::size_t>(tv.nt); ++i) {
    newly[i] = pmb_point_force<D>(law, fam, u, lim2, static_cast<int>(i), fracture, fx[i], fy[i], fz[i]);
    total += newly[i];
  }
  return total;
}

/// LPS pass 1 of a tile's points: the dilatation from the extensions, with the intact weighted volume
/// m_full (every bond of a tile's point is intact). When a lane finds a bond over its limit the tile is
/// done again by the per-point gather, which breaks the bonds; returns the bonds it broke.
template <int D>
[[gnu::flatten]] int lps_tile_dilatation(const LpsLaw& law, const FamilyView& fam, const DisplacementView& u,
                                         const LpsPointView& p, const double* lim2, const TileLaw& tl,
                                         const TileView& tv, bool fracture, int* newly) {
  alignas(64) double sum[T];
  Vm over(false);
  for_blocks(tv.nt, [&](const Block& bl) {
    Vm ov(false);
    const std::size_t i0 = tv.i0 + static_cast<std::size_t>(bl.b);
    const double* V = fam.volume + i0;
    const BlockPoints<D> pt(u, i0);
    Vd s(0.0);
    for (int slot = 0; slot < tv.K; ++slot) {
      const SlotBonds b(fam, tv.slots[slot], bl, pt);
      ov = ov || (b.on && b.r2 > Vd(tl.limit[b.k]));
      Vd we = lps_extension_term<Vd>(tl.c_ext[b.k], load(V + b.d), sqrt_lanes(b.r2), b.sb.length);
      stdx::where(!b.on, we) = 0.0;
      s += we;
    }
    over = over || ov;
    store_block(s, sum + bl.b, bl.skip);
  });
  if (!stdx::any_of(over)) {
    for (int t = 0; t < tv.nt; ++t) {
      const auto i = tv.i0 + static_cast<std::size_t>(t);
      lps_finish_point<D>(law, p, static_cast<int>(i), sum[t], tl.m_full[i]);
    }
    return 0;
  }
  int total = 0;  // newly may be null where nothing can break (the energies' pass)
  for (std::size_t i = tv.i0; i < tv.i0 + static_cast<std::size_t>(tv.nt); ++i) {
    const int k = lps_point_dilatation<D>(law, fam, u, p, lim2, static_cast<int>(i), fracture);
    if (newly) newly[i] = k;
    total += k;
  }
  return total;
}

template <int D>
[[gnu::flatten]] void lps_tile_force(const FamilyView& fam, const DisplacementView& u, const LpsPointView& p,
                                     const TileLaw& tl, const TileView& tv, double* fx, double* fy, double* fz) {
  for_blocks(tv.nt, [&](const Block& bl) {
    const std::size_t i0 = tv.i0 + static_cast<std::size_t>(bl.b);
    const double *V = fam.volume + i0, *a = p.a + i0, *bm = p.bm + i0;
    const BlockPoints<D> pt(u, i0);
    const Vd ai = load(a), bmi = load(bm);
    Vd ax(0.0), ay(0.0), az(0.0);
    for (int slot = 0; slot < tv.K; ++slot) {
      const SlotBonds b(fam, tv.slots[slot], bl, pt);
      const Vd r = sqrt_lanes(b.r2);
      Vd w =
          lps_bond_weight<Vd>(tl.c_force[b.k], b.sb.length, r, load(V + b.d), ai, load(a + b.d), bmi, load(bm + b.d));
      stdx::where(!b.on, w) = 0.0;
      ax += w * b.ex;
      ay += w * b.ey;
      az += w * b.ez;
    }
    store_block(ax, fx + i0, bl.skip);
    store_block(ay, fy + i0, bl.skip);
    store_block(az, fz + i0, bl.skip);
  });
}

/// PMB energy densities of a tile's points (pmb_point_energy over the lanes).
template <int D>
[[gnu::flatten]] void pmb_tile_energy(const PmbLaw& law, const FamilyView& fam, const DisplacementView& u,
                                      const TileView& tv, double* w) {
  for_blocks(tv.nt, [&](const Block& bl) {
    const std::size_t i0 = tv.i0 + static_cast<std::size_t>(bl.b);
    const double *V = fam.volume + i0, *S = fam.scale + i0;
    const BlockPoints<D> pt(u, i0);
    const Vd si = load(S);
    Vd acc(0.0);
    for (int slot = 0; slot < tv.K; ++slot) {
      const SlotBonds b(fam, tv.slots[slot], bl, pt);
      Vd e = pmb_bond_energy<Vd>(law, sqrt_lanes(b.r2), b.sb, load(V + b.d), si, load(S + b.d));
      stdx::where(!b.on, e) = 0.0;
      acc += e;
    }
    store_block(0.5 * acc, w + i0, bl.skip);
  });
}

/// LPS energy densities of a tile's points (lps_point_energy over the lanes; needs pass 1's theta).
template <int D>
[[gnu::flatten]] void lps_tile_energy(const LpsLaw& law, const FamilyView& fam, const DisplacementView& u,
                                      const LpsPointView& p, const TileView& tv, double* w) {
  alignas(64) double dev[T];
  for_blocks(tv.nt, [&](const Block& bl) {
    const std::size_t i0 = tv.i0 + static_cast<std::size_t>(bl.b);
    const double* V = fam.volume + i0;
    const BlockPoints<D> pt(u, i0);
    const Vd ti = load(p.theta + i0);
    Vd sum(0.0);
    for (int slot = 0; slot < tv.K; ++slot) {
      const SlotBonds b(fam, tv.slots[slot], bl, pt);
      Vd e = lps_deviatoric_term<D, Vd>(law, b.sb, sqrt_lanes(b.r2), ti, load(V + b.d));
      stdx::where(!b.on, e) = 0.0;
      sum += e;
    }
    store_block(sum, dev + bl.b, bl.skip);
  });
  for (int t = 0; t < tv.nt; ++t) {
    const auto i = tv.i0 + static_cast<std::size_t>(t);
    w[i] = lps_energy_density(law, p.m[i], p.theta[i], dev[t]);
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
    for (const StencilBond& sb : model_.stencil) {
      c_ext_.push_back(lps_extension_coefficient(*lps, sb));
      c_force_.push_back(lps_force_coefficient(*lps, sb));
    }
    m_.assign(n, 0.0);
    bm_.assign(n, 0.0);
    theta_.assign(n, 0.0);
    a_.assign(n, 0.0);
    m_full_.assign(n, 0.0);
    std::vector<double> g(n, 0.0);
    const int d = lps->d;
    for (std::size_t i = 0; i < n; ++i) {
      m_[i] = lps_weighted_volume(*lps, fam, static_cast<int>(i), false);
      bm_[i] = m_[i] > 0.0 ? lps->B / m_[i] : 0.0;
      double s = 0.0;
      for (auto k = model_.row[i]; k < model_.row[i + 1]; ++k) {
        const auto& sb = model_.stencil[model_.bond[static_cast<std::size_t>(k)]];
        const double Vj = model_.volume[static_cast<std::size_t>(model_.neighbor[static_cast<std::size_t>(k)])];
        s += lps->omega(sb.length) * sb.length * sb.beta * Vj;
        m_full_[i] += lps_length_term(lps_extension_coefficient(*lps, sb), Vj, sb.length);  // the gather's m~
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
  unbreakable_.assign(model_.stencil.size(), INFINITY);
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
      const TileSlot t{static_cast<std::int64_t>(m_.neighbor[q]) - static_cast<std::int64_t>(i), 1u << lane,
                       m_.bond[q]};
      while (a < slots_.size() && (slots_[a].d < t.d || (slots_[a].d == t.d && slots_[a].k < t.k)))
        merged.push_back(slots_[a++]);
      if (a < slots_.size() && slots_[a].d == t.d && slots_[a].k == t.k)
        merged.push_back({t.d, slots_[a++].mask | t.mask, t.k});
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
  pattern_slots_.clear();
  chunks_.clear();
  auto same = [&](std::size_t p, const std::vector<TileSlot>& t) {
    const auto pb = pattern_begin_[p], pe = pattern_begin_[p + 1];
    return pe - pb == t.size() && std::equal(t.begin(), t.end(), pattern_slots_.begin() + pb);
  };
  auto pattern_of = [&](const std::vector<TileSlot>& t) {
    // Tiles recur row after row: look back over the most recent patterns.
    const std::size_t np = pattern_begin_.size() - 1;
    for (std::size_t p = np; p-- > 0 && p + 64 >= np;)
      if (same(p, t)) return static_cast<std::uint32_t>(p);
    pattern_slots_.insert(pattern_slots_.end(), t.begin(), t.end());
    pattern_begin_.push_back(static_cast<std::uint32_t>(pattern_slots_.size()));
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
  const TileSlot* ps = pattern_slots_.data();
  const std::uint32_t* pbegin = pattern_begin_.data();
  const double* lim2 = lim2_.data();
  const TileLaw tl{fracture ? lim2 : unbreakable_.data(), c_ext_.data(), c_force_.data(), m_full_.data()};
  if (const auto* pmb = std::get_if<PmbLaw>(&law_)) {
    const PmbLaw law = *pmb;
    core::forall(exec, chunks_.size(), [=](std::size_t c) {
      Chunk& ch = chunks[c];
      const std::size_t i0 = ch.begin, i1 = i0 + ch.size;
      for (std::size_t i = i0; i < i1; ++i) newly[i] = 0;
      if (use_fast && ch.fast) {
        const TileView tv = tile_view(ps, pbegin, ch.pattern, i0, ch.size);
        if (pmb_tile<D>(law, fam, uv, lim2, tl, tv, fracture, fx, fy, fz, newly) > 0) ch.fast = 0;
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
    const LpsPointView pv{m_.data(), bm_.data(), theta_.data(), a_.data()};
    core::forall(exec, chunks_.size(), [=](std::size_t c) {
      Chunk& ch = chunks[c];
      const std::size_t i0 = ch.begin, i1 = i0 + ch.size;
      for (std::size_t i = i0; i < i1; ++i) newly[i] = 0;
      if (use_fast && ch.fast) {
        const TileView tv = tile_view(ps, pbegin, ch.pattern, i0, ch.size);
        if (lps_tile_dilatation<D>(law, fam, uv, pv, lim2, tl, tv, fracture, newly) > 0) ch.fast = 0;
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
        const TileView tv = tile_view(ps, pbegin, ch.pattern, i0, ch.size);
        lps_tile_force<D>(fam, uv, pv, tl, tv, fx, fy, fz);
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
  const FamilyView fam = view_of(model_);
  const DisplacementView uv = view_of(u);
  double* w = W.data();
  const Chunk* chunks = chunks_.data();
  const bool use_fast = fast_path_;
  const TileSlot* ps = pattern_slots_.data();
  const std::uint32_t* pbegin = pattern_begin_.data();
  // The chunks of the force loop: a tile's bonds are intact, so its energy takes the tile path too.
  auto tile = [=](const Chunk& ch) { return tile_view(ps, pbegin, ch.pattern, ch.begin, ch.size); };
  if (const auto* pmb = std::get_if<PmbLaw>(&law_)) {
    const PmbLaw law = *pmb;
    core::forall(exec, chunks_.size(), [=](std::size_t c) {
      const Chunk& ch = chunks[c];
      if (use_fast && ch.fast) return pmb_tile_energy<D>(law, fam, uv, tile(ch), w);
      for (std::size_t i = ch.begin; i < ch.begin + ch.size; ++i)
        w[i] = pmb_point_energy<D>(law, fam, uv, static_cast<int>(i));
    });
  } else {
    const LpsLaw law = std::get<LpsLaw>(law_);
    const LpsPointView pv{m_.data(), bm_.data(), theta_.data(), a_.data()};
    const double* lim2 = lim2_.data();
    const TileLaw tl{unbreakable_.data(), c_ext_.data(), c_force_.data(), m_full_.data()};
    // Dilatation without breaking: the energy of the current bond states.
    core::forall(exec, chunks_.size(), [=](std::size_t c) {
      const Chunk& ch = chunks[c];
      if (use_fast && ch.fast) {
        lps_tile_dilatation<D>(law, fam, uv, pv, lim2, tl, tile(ch), false, nullptr);
        return;
      }
      for (std::size_t i = ch.begin; i < ch.begin + ch.size; ++i)
        lps_point_dilatation<D>(law, fam, uv, pv, lim2, static_cast<int>(i), false);
    });
    core::forall(exec, chunks_.size(), [=](std::size_t c) {
      const Chunk& ch = chunks[c];
      if (use_fast && ch.fast) return lps_tile_energy<D>(law, fam, uv, pv, tile(ch), w);
      for (std::size_t i = ch.begin; i < ch.begin + ch.size; ++i)
        w[i] = lps_point_energy<D>(law, fam, uv, pv, static_cast<int>(i));
    });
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
