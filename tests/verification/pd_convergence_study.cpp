// Convergence of the peridynamic standard specimens (PMB, m = 3, plane strain) against the handbook K, as
// the grid is refined at a fixed specimen: ctest label `convergence`, not part of the default suite. It
// prints the tables of docs/verification.md ("Peridynamic specimens"). TOUGHNESS_PD_CONVERGENCE=full adds
// dx = 0.5 um to the default dx = 2 and 1 um.
//
// The ratio is G_energy / G_handbook, G_handbook = K^2 / E' from the handbook K at the measured load. At a
// fixed m the grid converges to the local continuum of its own lattice, whose modulus for G = K^2 / E' is
// 1.0195 times the nominal one (test_pd_grid_stiffness.cpp): the expected limit of the ratio is 1 / 1.0195
// = 0.981. A single case puts the tip at a/W exactly; the phase average is over each tip at q dx / 4
// past it, q = 0..3 (the cut bonds, hence G, are piecewise constant in a: the spread over the phases is
// the discreteness of one grid).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/fracture.hpp"
#include "pd_case_params.hpp"
#include "pd_sent_ratio.hpp"

using namespace toughness;
using nlohmann::json;

namespace {

constexpr double kLimit = 1.0 / 1.0195;

using test_support::pd_params;

double ratio(json sp, double dx) {
  const auto r = studies::run_case(pd_params(sp, 8.0, dx), core::Exec{}, false);
  return r.summary["G_energy"].get<double>() / r.summary["G_anisotropic"].get<double>();
}

struct Phases {
  double single = 0, mean = 0, lo = 1e300, hi = 0;
};

/// Each tip's advance for a crack length a + step: the centre crack's two tips move by half of it.
double tip_step(const json& sp, double dx) { return sp["type"] == "centre_crack" ? dx / 2 : dx / 4; }

/// The ratio with each tip at q dx / 4 past its single-case position, q = 0..3 (q = 0: the single case,
/// a_over_w itself).
Phases phases(json sp, double a_over_w, double dx) {
  Phases p;
  const double W = sp["width"], step = tip_step(sp, dx);
  for (int q = 0; q < 4; ++q) {
    if (q == 0)
      sp["a_over_w"] = a_over_w;
    else {
      sp.erase("a_over_w");
      sp["crack_length"] = a_over_w * W + q * step;
    }
    const double r = ratio(sp, dx);
    if (q == 0) p.single = r;
    p.mean += r / 4;
    p.lo = std::min(p.lo, r);
    p.hi = std::max(p.hi, r);
  }
  return p;
}

std::vector<double> grids() {
  const char* env = std::getenv("TOUGHNESS_PD_CONVERGENCE");
  if (env && std::string(env) == "full") return {2e-6, 1e-6, 0.5e-6};
  return {2e-6, 1e-6};
}

struct Specimen {
  const char* name;
  json spec;
  std::vector<double> a_over_w;
};

/// One specimen's rows of the table: each a/W on every grid. Asserted: the finest grid's phase mean and
/// single case lie closer to the limit than the coarsest grid's, or within 2 % of it (G is piecewise
/// constant in a: a coarse grid may sit near the limit by chance, within the discreteness); the spread
/// over the phases shrinks and stays under 10 % (it is the discreteness of the tip, a fraction of a cell
/// against a: at most 7.5 % on the coarsest grid, the SENT at a/W = 0.5).
void convergence_rows(const Specimen& s) {
  const auto dxs = grids();
  std::printf(
      "| specimen | a/W | dx (um) | a/dx | single | phase mean | phase min..max |\n|---|---|---|---|---|---|---|\n");
  for (double aw : s.a_over_w) {
    std::vector<Phases> rows;
    for (double dx : dxs) {
      rows.push_back(phases(s.spec, aw, dx));
      const auto& p = rows.back();
      std::printf("| %s | %.1f | %.1f | %.0f | %.3f | %.3f | %.3f..%.3f |\n", s.name, aw, dx * 1e6,
                  aw * s.spec["width"].get<double>() / dx, p.single, p.mean, p.lo, p.hi);
      std::fflush(stdout);
    }
    SCOPED_TRACE(std::string(s.name) + ", a/W = " + std::to_string(aw));
    const Phases &coarse = rows.front(), &fine = rows.back();
    EXPECT_LT(std::fabs(fine.mean - kLimit), std::max(std::fabs(coarse.mean - kLimit), 0.02));
    EXPECT_LT(std::fabs(fine.single - kLimit), std::max(std::fabs(coarse.single - kLimit), 0.02));
    EXPECT_LT(fine.hi - fine.lo, coarse.hi - coarse.lo);
    EXPECT_LT(coarse.hi - coarse.lo, 0.10);
  }
}

const Specimen kSenb{"SE(B) W = 60 um", {{"type", "senb"}, {"width", 60e-6}}, {0.3, 0.5}};
const Specimen kCt{"C(T) W = 60 um", {{"type", "ct"}, {"width", 60e-6}}, {0.3, 0.5}};
const Specimen kDct{"DC(T) W = 60 um", {{"type", "dct"}, {"width", 60e-6}}, {0.3, 0.5}};
const Specimen kCentre{
    "centre crack W = 80 um, H = 2 W", {{"type", "centre_crack"}, {"width", 80e-6}, {"height", 160e-6}}, {0.3, 0.5}};
const Specimen kSent{"SENT pinned W = 60 um, H = 4 W",
                     {{"type", "sent"}, {"width", 60e-6}, {"height", 240e-6}, {"grips", "pinned"}},
                     {0.2, 0.3, 0.5}};

}  // namespace

TEST(PdConvergence, SingleEdgeNotchedBend) { convergence_rows(kSenb); }
TEST(PdConvergence, CompactTension) { convergence_rows(kCt); }
TEST(PdConvergence, DiskCompactTension) { convergence_rows(kDct); }
TEST(PdConvergence, CentreCrack) { convergence_rows(kCentre); }
TEST(PdConvergence, PinnedSingleEdgeNotchedTension) { convergence_rows(kSent); }

// G as the tip sweeps through cells: a = 0.4 W + q dx / 4, q = 0..8, dx = 1 um, each specimen. The cut
// bonds change at the crossings of bond families with the crack line (multiples of 1/12 cell), so G is
// a fine staircase in a; with the whole-cell advance of the energy route its steps stay a fraction of
// the mean. Asserted: max - min of the ratio under 5 % (measured 1.7 % to 2.7 %), and the sweep
// periodic: q and q + 4 (the same phase, one cell further; q and q + 8 for the centre crack, whose tips
// move by half the change of its length) within 1 %.
TEST(PdConvergence, QuarterCellSweep) {
  const double dx = 1e-6;
  const std::vector<Specimen> specimens{kSenb, kCt, kCentre, kSent};
  std::printf("| specimen | q = 0 | 1 | 2 | 3 | 4 | 5 | 6 | 7 | 8 | min..max |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& s : specimens) {
    std::vector<double> r;
    for (int q = 0; q <= 8; ++q) {
      json sp = s.spec;
      sp["crack_length"] = 0.4 * sp["width"].get<double>() + q * dx / 4;
      r.push_back(ratio(sp, dx));
    }
    const auto [lo, hi] = std::minmax_element(r.begin(), r.end());
    std::printf("| %s |", s.name);
    for (double v : r) std::printf(" %.3f |", v);
    std::printf(" %.3f..%.3f |\n", *lo, *hi);
    std::fflush(stdout);
    EXPECT_LT(*hi - *lo, 0.05) << s.name;
    const std::size_t period = s.spec["type"] == "centre_crack" ? 8 : 4;
    for (std::size_t q = 0; q + period < r.size(); ++q)
      EXPECT_NEAR(r[q + period] / r[q], 1.0, 0.01) << s.name << " q = " << q;
  }
}

// The short pinned SENT (a/W = 0.2) with the surface correction and with twice the height, against the
// plain grid, as the grid is refined (test_pd_standard.cpp's ShortSentDeficitIsTheSurfaceLayer at dx = 2
// um explains the rows). Phase means over each tip at q dx / 4, q = 0..3; H = 8 W at the single phase.
// Asserted: the plain grid's ratio rises with every refinement and stays below the lattice limit 0.981;
// the corrected grid's stays within 3 % of its own limit 1.
TEST(PdConvergence, ShortSentSurfaceLayer) {
  const double W = 60e-6, a = 0.2 * W;
  std::printf("| dx (um) | a/dx | plain, H = 4 W | H = 8 W (single) | H = 4 W (single) | surface correction |\n");
  std::printf("|---|---|---|---|---|---|\n");
  double previous = 0.0;
  for (double dx : grids()) {
    double plain = 0.0, corrected = 0.0;
    for (int q = 0; q < 4; ++q) {
      plain += test_support::pd_sent_ratio(4 * W, a + q * dx / 4, dx, false) / 4;
      corrected += test_support::pd_sent_ratio(4 * W, a + q * dx / 4, dx, true) / 4;
    }
    const double tall = test_support::pd_sent_ratio(8 * W, a, dx, false),
                 single = test_support::pd_sent_ratio(4 * W, a, dx, false);
    std::printf("| %.1f | %.0f | %.3f | %.3f | %.3f | %.3f |\n", dx * 1e6, a / dx, plain, tall, single, corrected);
    std::fflush(stdout);
    EXPECT_GT(plain, previous) << dx;
    EXPECT_LT(plain, kLimit) << dx;
    EXPECT_NEAR(corrected, 1.0, 0.03) << dx;
    previous = plain;
  }
}
