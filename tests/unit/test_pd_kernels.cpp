// Peridynamic grid, families, pre-cracks and kernels: counts by brute force, forces as finite
// differences of the energy (PMB and LPS, 2D and 3D, with broken bonds), thread independence.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "peridynamics/forces.hpp"
#include "peridynamics/model.hpp"

using namespace toughness;
using namespace toughness::peridynamics;

namespace {

GridSpec box_spec(Dimension dim, int nx, int ny, int nz, double dx, double m, PartialVolume pv) {
  GridSpec s;
  s.dim = dim;
  s.dx = dx;
  s.horizon_factor = m;
  s.thickness = dim == Dimension::three ? 1.0 : 2.0 * dx;
  s.lo = {0.0, 0.0, 0.0};
  s.hi = {nx * dx, ny * dx, dim == Dimension::three ? nz * dx : 1.0};
  s.partial_volume = pv;
  return s;
}

Field3 random_field(std::size_t n, double amp, unsigned seed, bool planar) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> r(-amp, amp);
  Field3 u(n);
  for (std::size_t i = 0; i < n; ++i) {
    u.x[i] = r(gen);
    u.y[i] = r(gen);
    u.z[i] = planar ? 0.0 : r(gen);
  }
  return u;
}

}  // namespace

TEST(PdGrid, FamiliesMatchBruteForceAndAreSymmetric) {
  for (auto pv : {PartialVolume::none, PartialVolume::linear, PartialVolume::lammps}) {
    const PdModel m = build_grid(box_spec(Dimension::three, 9, 8, 7, 1e-3, 3.0, pv));
    const double reach = pv == PartialVolume::linear ? 3.5e-3 : 3e-3;
    for (std::size_t i = 0; i < m.size(); ++i) {
      std::size_t count = 0;
      for (std::size_t j = 0; j < m.size(); ++j) {
        if (j == i) continue;
        const double r = std::hypot(m.x[j] - m.x[i], m.y[j] - m.y[i], m.z[j] - m.z[i]);
        if (r <= reach * (1 + 1e-12)) ++count;
      }
      ASSERT_EQ(static_cast<std::size_t>(m.row[i + 1] - m.row[i]), count) << static_cast<int>(pv) << " point " << i;
      for (auto k = m.row[i]; k < m.row[i + 1]; ++k) {
        const auto back = reverse_slot(m, i, k);
        EXPECT_EQ(static_cast<std::size_t>(m.neighbor[static_cast<std::size_t>(back)]), i);
      }
    }
  }
  // LAMMPS's sc lattice with delta = 3 dx: 122 partners in the interior.
  const PdModel m = build_grid(box_spec(Dimension::three, 9, 9, 9, 1e-3, 3.0, PartialVolume::lammps));
  const std::size_t centre = 4 + 9 * (4 + 9 * 4);
  EXPECT_EQ(m.row[centre + 1] - m.row[centre], 122);
}

TEST(PdGrid, BadSpecsAreClearErrors) {
  auto s = box_spec(Dimension::three, 4, 4, 4, 1e-3, 3.0, PartialVolume::linear);
  s.dx = 0.0;
  EXPECT_THROW(build_grid(s), std::invalid_argument);
  s = box_spec(Dimension::three, 4, 4, 4, 1e-3, 0.5, PartialVolume::linear);
  EXPECT_THROW(build_grid(s), std::invalid_argument);
  s = box_spec(Dimension::three, 4, 4, 4, 1e-3, 3.0, PartialVolume::linear);
  s.hi[0] = 4.5e-3;  // not a whole number of dx
  EXPECT_THROW(build_grid(s), std::invalid_argument);
  s = box_spec(Dimension::three, 4, 4, 4, 1e-3, 3.0, PartialVolume::linear);
  EXPECT_THROW(build_grid(s, [](double, double, double) { return false; }), std::invalid_argument);
}

namespace {

/// The cut rule of cut_segment for a crack along +x on the cell boundary Y = c from far left to the tip
/// X_tip = tn / td cells, written out in integers: points at (i + 1/2, j + 1/2); a bond between rows j1 < c
/// <= j2 crosses Y = c at X* = num / den with num = (2 i1 + 1)(j2 - j1) + (i2 - i1)(2 (c - j1) - 1), den =
/// 2 (j2 - j1); it is cut iff X* <= X_tip.
bool crack_rule_cuts(long long i1, long long j1, long long i2, long long j2, long long c, long long tn, long long td) {
  if (j1 > j2) {
    std::swap(i1, i2);
    std::swap(j1, j2);
  }
  if (!(j1 < c && c <= j2)) return false;
  const long long num = (2 * i1 + 1) * (j2 - j1) + (i2 - i1) * (2 * (c - j1) - 1), den = 2 * (j2 - j1);
  return num * td <= tn * den;
}

/// Cuts y = c dx from x = -dx to x_tip on m and checks every bond against crack_rule_cuts; returns the count.
std::size_t expect_crack_rule(PdModel& m, long long c, double x_tip, long long tn, long long td) {
  const double dx = m.dx;
  const double y = m.origin[1] + static_cast<double>(c) * dx;
  const std::size_t cut = cut_segment(m, {m.origin[0] - dx, y}, {x_tip, y});
  std::size_t expect = 0;
  auto index = [&](double v, int axis) {
    return std::llround((v - m.origin[static_cast<std::size_t>(axis)]) / dx - 0.5);
  };
  for (std::size_t i = 0; i < m.size(); ++i)
    for (auto k = m.row[i]; k < m.row[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(m.neighbor[static_cast<std::size_t>(k)]);
      if (j < i) continue;
      const bool cuts =
          crack_rule_cuts(index(m.x[i], 0), index(m.y[i], 1), index(m.x[j], 0), index(m.y[j], 1), c, tn, td);
      EXPECT_EQ(m.broken[static_cast<std::size_t>(k)] != 0, cuts)
          << "bond " << i << "-" << j << ", tip " << tn << "/" << td;
      EXPECT_EQ(m.broken[static_cast<std::size_t>(reverse_slot(m, i, k))], m.broken[static_cast<std::size_t>(k)]);
      expect += cuts;
    }
  EXPECT_EQ(cut, expect);
  EXPECT_EQ(broken_bonds(m), expect);
  return cut;
}

}  // namespace

// The cut rule in grid coordinates (model.hpp), against its integer form: tips on a cell boundary (8 cells,
// where mirror pairs of bonds pass through the tip), at a cell centre (8.5: vertical bonds through it), at
// quarter cells, and at a third of a cell, whose rounding to 2^-30 cell decides the bonds that cross at
// exactly 25/3 cells; on a grid whose corner is not at the origin. The cut set must be symmetric about the
// crack line (a mode I problem stays symmetric).
TEST(PdGrid, SegmentCutFollowsTheGridRule) {
  constexpr long long kUnit = 1LL << 30;
  for (double lo : {0.0, -7.3e-3}) {
    for (double tip : {8.0, 8.5, 8.25, 7.75, 25.0 / 3.0}) {
      auto spec = box_spec(Dimension::plane_stress, 20, 20, 1, 1e-3, 3.0, PartialVolume::linear);
      spec.lo = {lo, lo, 0.0};
      spec.hi = {lo + 20e-3, lo + 20e-3, 1.0};
      PdModel m = build_grid(spec);
      expect_crack_rule(m, 10, lo + tip * 1e-3, std::llround(tip * kUnit), kUnit);
      // symmetric about the crack line: point (i, j) mirrors to (i, 19 - j)
      for (std::size_t i = 0; i < m.size(); ++i)
        for (auto k = m.row[i]; k < m.row[i + 1]; ++k) {
          const auto j = static_cast<std::size_t>(m.neighbor[static_cast<std::size_t>(k)]);
          const std::size_t mi = i % 20 + 20 * (19 - i / 20), mj = j % 20 + 20 * (19 - j / 20);
          const std::int32_t* first = m.neighbor.data() + m.row[mi];
          const auto mk = std::lower_bound(first, first + (m.row[mi + 1] - m.row[mi]), static_cast<std::int32_t>(mj)) -
                          m.neighbor.data();
          ASSERT_EQ(m.broken[static_cast<std::size_t>(mk)], m.broken[static_cast<std::size_t>(k)]) << "tip " << tip;
        }
    }
  }
  PdModel m = build_grid(box_spec(Dimension::plane_stress, 20, 20, 1, 1e-3, 3.0, PartialVolume::linear));
  cut_segment(m, {-1e-3, 10e-3}, {8e-3, 10e-3});
  const auto phi = damage(m);
  // A point right at the crack faces loses a good part of its family; one far away none.
  const std::size_t near = 3 + 20 * 9, far = 17 + 20 * 2;
  EXPECT_GT(phi[near], 0.2);
  EXPECT_EQ(phi[far], 0.0);
}

// Lengths one ulp apart, and the same length reached by different roundings (0.4 W against 24 um, the
// C(T) tip at W/4 + a), cut the same bonds: the tips lie on cell boundaries, where the bonds of the mirror
// pairs through the tip are decided by the rule, not by the rounding of a sign test.
TEST(PdGrid, SegmentCutIsTheSameForLengthsOneUlpApart) {
  const double dx = 1e-6, W = 60e-6;
  auto spec = box_spec(Dimension::plane_strain, 75, 72, 1, dx, 3.0, PartialVolume::linear);
  const double y = 36 * dx;
  PdModel ref = build_grid(spec);
  cut_segment(ref, {-dx, y}, {0.25 * W + 24e-6, y});
  for (double tip : {0.25 * W + 0.4 * W, 15e-6 + 24e-6, std::nextafter(39e-6, 0.0), std::nextafter(39e-6, 1.0),
                     39e-6 * (1 + 1e-14), 39e-6 * (1 - 1e-14)}) {
    PdModel m = build_grid(spec);
    cut_segment(m, {std::nextafter(-dx, 0.0), y * (1 + 1e-15)}, {tip, y});
    EXPECT_EQ(m.broken, ref.broken) << "tip at " << tip;
  }
}

// Moving the tip by whole cells moves the cut set by whole cells: at any phase of the tip in its cell
// (ties included), one cell more cuts exactly one more bond of every stencil offset (a, b), b > 0, per row
// pair it spans, i.e. sum over offsets of b bonds; the offsets are counted here by brute force (|xi| <
// delta + dx/2 for the linear partial volume).
TEST(PdGrid, SegmentCutMovesByWholeCells) {
  int per_cell = 0;
  for (int a = -4; a <= 4; ++a)
    for (int b = 1; b <= 4; ++b) per_cell += a * a + b * b < 3.5 * 3.5 ? b : 0;
  for (double phase : {0.0, 0.25, 0.5, 0.75, 1.0 / 3.0, 0.1}) {
    std::size_t previous = 0;
    for (int k = 0; k < 4; ++k) {
      PdModel m = build_grid(box_spec(Dimension::plane_stress, 30, 20, 1, 1e-3, 3.0, PartialVolume::linear));
      const std::size_t cut = cut_segment(m, {-1e-3, 10e-3}, {(8 + k + phase) * 1e-3, 10e-3});
      if (k > 0) {
        EXPECT_EQ(cut - previous, static_cast<std::size_t>(per_cell)) << "phase " << phase << ", cell " << k;
      }
      previous = cut;
    }
  }
}

// Hostile segments: not finite (an error), far outside the grid or of zero length (nothing cut), crossing
// the whole grid at an angle (no crash, a symmetric cut).
TEST(PdGrid, SegmentCutSurvivesHostileSegments) {
  PdModel m = build_grid(box_spec(Dimension::plane_stress, 12, 12, 1, 1e-3, 3.0, PartialVolume::linear));
  EXPECT_THROW(cut_segment(m, {NAN, 0.0}, {1e-3, 0.0}), std::invalid_argument);
  EXPECT_THROW(cut_segment(m, {0.0, 0.0}, {INFINITY, 0.0}), std::invalid_argument);
  EXPECT_EQ(cut_segment(m, {1e300, 1e300}, {-1e300, 1e300}), 0u);
  EXPECT_EQ(cut_segment(m, {5e-3, 5e-3}, {5e-3, 5e-3}), 0u);
  EXPECT_GT(cut_segment(m, {-1e300, -1e300}, {1e300, 1e300}), 0u);
  for (std::size_t i = 0; i < m.size(); ++i)
    for (auto k = m.row[i]; k < m.row[i + 1]; ++k)
      ASSERT_EQ(m.broken[static_cast<std::size_t>(reverse_slot(m, i, k))], m.broken[static_cast<std::size_t>(k)]);
}

TEST(PdGrid, PlaneCutMatchesSegmentCutOnAnExtrudedGrid) {
  PdModel m3 = build_grid(box_spec(Dimension::three, 12, 12, 4, 1e-3, 3.0, PartialVolume::linear));
  const std::size_t cut = cut_parallelogram(m3, {-1e-3, 6e-3, -1e-3}, {6e-3, 0, 0}, {0, 0, 6e-3});
  std::size_t expect = 0;
  for (std::size_t i = 0; i < m3.size(); ++i)
    for (auto k = m3.row[i]; k < m3.row[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(m3.neighbor[static_cast<std::size_t>(k)]);
      if (j < i || (m3.y[i] - 6e-3) * (m3.y[j] - 6e-3) >= 0.0) continue;
      const double t = (6e-3 - m3.y[i]) / (m3.y[j] - m3.y[i]);
      if (m3.x[i] + t * (m3.x[j] - m3.x[i]) <= 5e-3) ++expect;
    }
  EXPECT_EQ(cut, expect);
}

namespace {

/// Central finite difference of the total energy against the force density: dE/du_ic = -V_i f_ic.
void expect_forces_are_energy_gradient(PdModel& m, const PdLaw& law, double amp) {
  ForceModel fm(m, law);
  const core::Exec ex{};
  const bool planar = m.spatial_dim() == 2;
  Field3 u = random_field(m.size(), amp, 7, planar);
  Field3 f;
  fm.forces(ex, u, f, false);
  const double h = amp * 1e-4;
  double worst = 0.0, fmax = 0.0;
  for (std::size_t i = 0; i < m.size(); i += 7)
    for (int c = 0; c < (planar ? 2 : 3); ++c) {
      Field3 up = u, um = u;
      up[c][i] += h;
      um[c][i] -= h;
      const double g = (fm.strain_energy(ex, up) - fm.strain_energy(ex, um)) / (2 * h);
      worst = std::max(worst, std::abs(g + m.volume[i] * f[c][i]));
      fmax = std::max(fmax, std::abs(m.volume[i] * f[c][i]));
    }
  EXPECT_LT(worst, 1e-6 * fmax) << "worst " << worst << " of " << fmax;
}

}  // namespace

TEST(PdKernels, ForcesAreTheEnergyGradientWithBrokenBonds) {
  for (Dimension dim : {Dimension::three, Dimension::plane_stress, Dimension::plane_strain}) {
    const bool three = dim == Dimension::three;
    const int nz = three ? 6 : 1;
    PdModel m = build_grid(box_spec(dim, 10, 9, nz, 1e-3, 3.0, PartialVolume::linear));
    if (three)
      cut_parallelogram(m, {-1e-3, 4.5e-3, -1e-3}, {5e-3, 0, 0}, {0, 0, 9e-3});
    else
      cut_segment(m, {-1e-3, 4.5e-3}, {5e-3, 4.5e-3});
    apply_pmb_surface_correction(m);
    const double E = 70e9, delta = m.delta;
    expect_forces_are_energy_gradient(m, PmbLaw::from_moduli(dim, E, delta, m.thickness, 10.0), 1e-6);
    const double nu = dim == Dimension::plane_stress ? 0.3 : 0.22;
    for (auto w : {Influence::constant, Influence::inverse_length})
      expect_forces_are_energy_gradient(m, LpsLaw::from_moduli(dim, E, nu, delta, 10.0, w), 1e-6);
  }
}

TEST(PdKernels, RigidMotionGivesNoForceAndNoEnergy) {
  PdModel m = build_grid(box_spec(Dimension::three, 8, 8, 8, 1e-3, 3.0, PartialVolume::linear));
  for (const PdLaw law : {PdLaw{PmbLaw::from_moduli(Dimension::three, 70e9, m.delta, 1, 1)},
                          PdLaw{LpsLaw::from_moduli(Dimension::three, 70e9, 0.3, m.delta, 1, Influence::constant)}}) {
    ForceModel fm(m, law);
    Field3 u(m.size()), f;
    const double th = 1e-4;  // small rotation about z plus a translation: exact rigid motion
    for (std::size_t i = 0; i < m.size(); ++i) {
      u.x[i] = 1e-5 + (std::cos(th) - 1) * m.x[i] - std::sin(th) * m.y[i];
      u.y[i] = -2e-5 + std::sin(th) * m.x[i] + (std::cos(th) - 1) * m.y[i];
      u.z[i] = 3e-6;
    }
    fm.forces({}, u, f, false);
    const double scale = 70e9 * 1e-4 / 1e-3;  // E * strain / dx: a force density of a 1e-4 strain gradient
    for (std::size_t i = 0; i < m.size(); ++i) ASSERT_LT(std::hypot(f.x[i], f.y[i], f.z[i]), 1e-7 * scale);
    EXPECT_LT(fm.strain_energy({}, u), 1e-12 * 70e9 * 1e-8 * 512e-9);
  }
}

TEST(PdKernels, ResultsAreIndependentOfThreadCount) {
  for (const bool lps : {false, true}) {
    PdModel m1 = build_grid(box_spec(Dimension::three, 16, 14, 12, 1e-3, 3.0, PartialVolume::linear));
    PdModel m2 = m1;
    const PdLaw law = lps ? PdLaw{LpsLaw::from_moduli(Dimension::three, 70e9, 0.3, m1.delta, 1e-3, Influence::constant)}
                          : PdLaw{PmbLaw::from_moduli(Dimension::three, 70e9, m1.delta, 1, 1e-3)};
    ForceModel a(m1, law), b(m2, law);
    const Field3 u = random_field(m1.size(), 2e-6, 11, false);
    Field3 fa, fb;
    const std::size_t ba = a.forces({core::Backend::host, 1}, u, fa, true);
    const std::size_t bb = b.forces({core::Backend::host, 2}, u, fb, true);
    EXPECT_GT(ba, 0u);  // some bonds broke, from both ends alike
    EXPECT_EQ(ba, bb);
    EXPECT_EQ(m1.broken, m2.broken);
    EXPECT_EQ(fa.x, fb.x);
    EXPECT_EQ(fa.y, fb.y);
    EXPECT_EQ(fa.z, fb.z);
    EXPECT_EQ(a.strain_energy({core::Backend::host, 1}, u), b.strain_energy({core::Backend::host, 2}, u));
    for (std::size_t i = 0; i < m1.size(); ++i)
      for (auto k = m1.row[i]; k < m1.row[i + 1]; ++k)
        ASSERT_EQ(m1.broken[static_cast<std::size_t>(k)], m1.broken[static_cast<std::size_t>(reverse_slot(m1, i, k))]);
  }
}

// The structured fast path (tiles of regular interior points) must give bitwise the per-point gather's
// forces and break the same bonds, also when bonds break inside the call.
TEST(PdKernels, StructuredFastPathEqualsPointGatherBitwise) {
  for (Dimension dim : {Dimension::three, Dimension::plane_strain}) {
    for (const bool lps : {false, true}) {
      const bool three = dim == Dimension::three;
      auto spec = box_spec(dim, 40, 30, three ? 20 : 1, 1e-3, 3.0, PartialVolume::linear);
      PdModel m1 = build_grid(spec, [](double x, double y, double) { return !(x > 30e-3 && y > 20e-3); });
      if (!lps) apply_pmb_surface_correction(m1);
      PdModel m2 = m1;
      const double G0 = 2e-2;  // weak enough that the random field breaks bonds in the first call
      const PdLaw law = lps ? PdLaw{LpsLaw::from_moduli(dim, 70e9, 0.3, m1.delta, G0, Influence::inverse_length)}
                            : PdLaw{PmbLaw::from_moduli(dim, 70e9, m1.delta, m1.thickness, G0)};
      ForceModel fast(m1, law), slow(m2, law);
      slow.set_fast_path(false);
      ASSERT_GT(fast.fast_tiles(), m1.size() / 4) << "most interior points should be on the fast path";
      Field3 u = random_field(m1.size(), 4e-7, 17, !three);
      for (std::size_t i = 0; i < m1.size(); ++i) u.x[i] += 2e-4 * m1.x[i];
      for (int pass = 0; pass < 3; ++pass) {
        Field3 fa, fb;
        const std::size_t ba = fast.forces({core::Backend::host, 2}, u, fa, true);
        const std::size_t bb = slow.forces({core::Backend::host, 1}, u, fb, true);
        EXPECT_EQ(ba, bb) << "pass " << pass;
        ASSERT_EQ(m1.broken, m2.broken);
        for (std::size_t i = 0; i < m1.size(); ++i) {
          ASSERT_EQ(fa.x[i], fb.x[i]) << (lps ? "LPS" : "PMB") << " " << dimension_name(dim) << " point " << i;
          ASSERT_EQ(fa.y[i], fb.y[i]);
          ASSERT_EQ(fa.z[i], fb.z[i]);
        }
        // the energy densities too (the records' strain energy), on the same tiles
        ASSERT_EQ(fast.energy_density({core::Backend::host, 2}, u), slow.energy_density({core::Backend::host, 1}, u))
            << (lps ? "LPS" : "PMB") << " " << dimension_name(dim) << " pass " << pass;
        if (pass == 0) {
          EXPECT_GT(ba, 0u);
        }
        for (std::size_t i = 0; i < m1.size(); ++i) u.y[i] += 1e-5 * m1.y[i];
      }
    }
  }
}

// Tiles whose points have different families (near faces, at the ends of rows shorter than a tile, beside
// no-fail points) evaluate the union of the families with masked lanes; they too must give the gather's
// forces bitwise. Rows of 5 points make two stencil entries share an index offset (+3 and -2 one row on).
TEST(PdKernels, MaskedTilesEqualPointGatherBitwise) {
  struct Shape {
    int nx, ny, nz;
    double m;
  };
  for (const Shape sh : {Shape{5, 9, 12, 3.0}, Shape{7, 8, 30, 3.0}, Shape{30, 7, 6, 3.0}, Shape{11, 6, 9, 2.3}}) {
    for (const bool lps : {false, true}) {
      PdModel m1 = build_grid(box_spec(Dimension::three, sh.nx, sh.ny, sh.nz, 1e-3, sh.m, PartialVolume::lammps));
      mark_no_fail(m1, Box{{0.0, 0.0, 0.0}, {1.2e-3, 1.2e-3, 1e-3 * sh.nz}});  // a column along one edge
      if (!lps) apply_pmb_surface_correction(m1);
      PdModel m2 = m1;
      const double G0 = 2e-2;
      const PdLaw law = lps ? PdLaw{LpsLaw::from_moduli(Dimension::three, 70e9, 0.3, m1.delta, G0, Influence::constant)}
                            : PdLaw{PmbLaw::from_moduli(Dimension::three, 70e9, m1.delta, 1.0, G0)};
      ForceModel fast(m1, law), slow(m2, law);
      slow.set_fast_path(false);
      ASSERT_GT(fast.fast_tiles(), m1.size() / 3) << sh.nx << " x " << sh.ny << " x " << sh.nz;
      ASSERT_LT(fast.tile_fill(), 1.0) << "these tiles must include masked lanes";
      Field3 u = random_field(m1.size(), 4e-7, 5, false);
      for (std::size_t i = 0; i < m1.size(); ++i) u.z[i] += 2e-4 * m1.z[i];
      std::size_t broke = 0;
      for (int pass = 0; pass < 3; ++pass) {
        Field3 fa, fb;
        const std::size_t ba = fast.forces({core::Backend::host, 2}, u, fa, true);
        const std::size_t bb = slow.forces({core::Backend::host, 1}, u, fb, true);
        EXPECT_EQ(ba, bb);
        broke += ba;
        ASSERT_EQ(m1.broken, m2.broken);
        ASSERT_EQ(fa.x, fb.x) << (lps ? "LPS " : "PMB ") << sh.nx << " x " << sh.ny << " x " << sh.nz;
        ASSERT_EQ(fa.y, fb.y);
        ASSERT_EQ(fa.z, fb.z);
        ASSERT_EQ(fast.energy_density({core::Backend::host, 2}, u), slow.energy_density({core::Backend::host, 1}, u));
        for (std::size_t i = 0; i < m1.size(); ++i) u.z[i] += 4e-5 * m1.z[i];
      }
      EXPECT_GT(broke, 0u) << "the stretch must break bonds inside a call";
    }
  }
}

// The records' energy densities take the same tiles as the forces while their bonds are intact, through
// the gather's per-bond formulas: bitwise the gather's. A notched box (masked tiles beside the notch) under
// a stretch with shear, without fracture so that every tile stays on the fast path.
TEST(PdKernels, FastPathEnergyEqualsPointGatherBitwise) {
  for (Dimension dim : {Dimension::three, Dimension::plane_stress}) {
    for (const bool lps : {false, true}) {
      const bool three = dim == Dimension::three;
      PdModel m1 = build_grid(box_spec(dim, 31, 23, three ? 13 : 1, 1e-3, 3.0, PartialVolume::linear),
                              [](double x, double y, double) { return !(x > 20e-3 && y > 10e-3 && y < 13e-3); });
      if (!lps) apply_pmb_surface_correction(m1);
      PdModel m2 = m1;
      const PdLaw law = lps ? PdLaw{LpsLaw::from_moduli(dim, 70e9, 0.3, m1.delta, 0.0, Influence::inverse_length)}
                            : PdLaw{PmbLaw::from_moduli(dim, 70e9, m1.delta, m1.thickness, 0.0)};
      ForceModel fast(m1, law), slow(m2, law);
      slow.set_fast_path(false);
      ASSERT_GT(fast.fast_tiles(), m1.size() / 2);
      Field3 u = random_field(m1.size(), 3e-7, 23, !three);
      for (std::size_t i = 0; i < m1.size(); ++i) u.x[i] += 2e-4 * m1.x[i] + 1e-4 * m1.y[i];
      Field3 fa, fb;
      fast.forces({core::Backend::host, 2}, u, fa, true);
      slow.forces({core::Backend::host, 1}, u, fb, true);
      const auto wa = fast.energy_density({core::Backend::host, 2}, u);
      const auto wb = slow.energy_density({core::Backend::host, 1}, u);
      ASSERT_EQ(wa.size(), wb.size());
      for (std::size_t i = 0; i < wa.size(); ++i)
        ASSERT_EQ(wa[i], wb[i]) << (lps ? "LPS" : "PMB") << " " << dimension_name(dim) << " point " << i;
      EXPECT_GT(fast.strain_energy({core::Backend::host, 1}, u), 0.0);
    }
  }
}

// The fast path against the gather off the grids above: horizons of 1.5, 2.01, 3.7 and 4.5 cells, 3D,
// plane stress and plane strain, both partial-volume rules, with and without fracture, a notch and a
// no-fail strip; forces, broken bonds and energy densities bitwise over three passes of growing stretch.
TEST(PdKernels, FastPathEqualsGatherOffTheTestedGrids) {
  int with_tiles = 0, cases = 0;
  for (const double m : {2.01, 3.7, 4.5, 1.5})
    for (const Dimension dim : {Dimension::three, Dimension::plane_stress, Dimension::plane_strain})
      for (const PartialVolume pv : {PartialVolume::linear, PartialVolume::lammps})
        for (const double G0 : {0.0, 5e-2})
          for (const bool lps : {false, true}) {
            const bool three = dim == Dimension::three;
            PdModel m1 = build_grid(box_spec(dim, three ? 9 : 41, three ? 17 : 13, 11, 1e-3, m, pv),
                                    [](double x, double y, double) { return !(x > 5e-3 && x < 7e-3 && y < 6e-3); });
            mark_no_fail(m1, Box{{0.0, 0.0, 0.0}, {1.2e-3, 20e-3, 20e-3}});
            if (!lps) apply_pmb_surface_correction(m1);
            PdModel m2 = m1;
            const auto influence = m > 3.0 ? Influence::inverse_length : Influence::constant;
            const PdLaw law = lps ? PdLaw{LpsLaw::from_moduli(dim, 70e9, 0.3, m1.delta, G0, influence)}
                                  : PdLaw{PmbLaw::from_moduli(dim, 70e9, m1.delta, m1.thickness, G0)};
            ForceModel fast(m1, law), slow(m2, law);
            slow.set_fast_path(false);
            with_tiles += fast.fast_tiles() > 0 ? 1 : 0;
            ++cases;
            Field3 u = random_field(m1.size(), 3e-7, 31, !three);
            for (std::size_t i = 0; i < m1.size(); ++i) u.y[i] += 3e-4 * m1.y[i] - 1e-4 * m1.x[i];
            for (int pass = 0; pass < 3; ++pass) {
              Field3 fa, fb;
              const auto where = [&] {
                return std::string(lps ? "LPS " : "PMB ") + dimension_name(dim) + " m " + std::to_string(m) + " G0 " +
                       std::to_string(G0) + " pass " + std::to_string(pass);
              };
              ASSERT_EQ(fast.forces({core::Backend::host, 2}, u, fa, true),
                        slow.forces({core::Backend::host, 1}, u, fb, true))
                  << where();
              ASSERT_EQ(m1.broken, m2.broken) << where();
              ASSERT_EQ(fa.x, fb.x) << where();
              ASSERT_EQ(fa.y, fb.y) << where();
              ASSERT_EQ(fa.z, fb.z) << where();
              ASSERT_EQ(fast.energy_density({core::Backend::host, 2}, u),
                        slow.energy_density({core::Backend::host, 1}, u))
                  << where();
              for (std::size_t i = 0; i < m1.size(); ++i) u.y[i] += 1e-4 * m1.y[i];
            }
          }
  EXPECT_GE(with_tiles, cases / 2) << "most of these grids must have fast-path tiles";
}

TEST(PdLaws, BadParametersAreClearErrors) {
  EXPECT_THROW(PmbLaw::from_moduli(Dimension::three, -1.0, 1e-3, 1, 1), std::invalid_argument);
  EXPECT_THROW(PmbLaw::from_moduli(Dimension::plane_stress, 1e9, 1e-3, 0.0, 1), std::invalid_argument);
  EXPECT_THROW(LpsLaw::from_moduli(Dimension::three, 1e9, 0.5, 1e-3, 1, Influence::constant), std::invalid_argument);
  // docs/physics.md table: c = 18 kappa / (pi delta^4) with kappa = 2E/3 (nu = 1/4), s0 = sqrt(5 G0 / (9 kappa delta)).
  const auto p = PmbLaw::from_moduli(Dimension::three, 22.35e9, 1.5e-3, 1, 3.8);
  const double kappa = 2.0 * 22.35e9 / 3.0;
  EXPECT_NEAR(p.c, 18 * kappa / (M_PI * std::pow(1.5e-3, 4)), 1e-9 * p.c);
  EXPECT_NEAR(p.s0, std::sqrt(5 * 3.8 / (9 * kappa * 1.5e-3)), 1e-15);
  EXPECT_TRUE(std::isinf(PmbLaw::from_moduli(Dimension::three, 1e9, 1e-3, 1, 0.0).s0));
}
