// The standard specimens on a peridynamic PMB grid (specimens/pd_standard.hpp, studies/analysis/pd_case.cpp), an
// isotropic elastic solid: the energy release rate by crack extension against the handbook K of SE(B),
// C(T) and the centre crack (docs/physics.md section 3) at two crack lengths, and against the imposed K of a
// K-field ring; the brittle onset against G0.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "analysis/fracture.hpp"
#include "core/linear_solve.hpp"
#include "pd_case_params.hpp"
#include "pd_sent_ratio.hpp"
#include "peridynamics/forces.hpp"
#include "peridynamics/linear_stiffness.hpp"

using namespace toughness;
using nlohmann::json;

namespace {

using test_support::pd_params;

}  // namespace

// The linearised PMB stiffness is the tangent of the PMB forces at u = 0: K u = -f(u) + O(u^2).
TEST(PdStandard, StiffnessIsTheTangentOfThePmbForces) {
  peridynamics::GridSpec g;
  g.dim = peridynamics::Dimension::plane_strain;
  g.dx = 1e-3;
  g.thickness = 1e-3;
  g.lo = {0, 0, 0};
  g.hi = {8e-3, 6e-3, 1e-3};
  auto m = peridynamics::build_grid(g);
  peridynamics::cut_segment(m, {-1e-3, 3e-3}, {4e-3, 3e-3});
  const auto law = peridynamics::PmbLaw::from_moduli(g.dim, 70e9, m.delta, g.thickness, 0.0);
  const auto K = peridynamics::pmb_stiffness(m, law);
  peridynamics::ForceModel fm(m, law);
  for (double eps : {1e-7, 1e-8}) {
    peridynamics::Field3 u(m.size());
    Eigen::VectorXd q(2 * static_cast<Eigen::Index>(m.size()));
    for (std::size_t i = 0; i < m.size(); ++i) {
      u.x[i] = eps * std::sin(1.3 * static_cast<double>(i));
      u.y[i] = eps * std::cos(0.7 * static_cast<double>(i));
      q[2 * static_cast<Eigen::Index>(i)] = u.x[i];
      q[2 * static_cast<Eigen::Index>(i) + 1] = u.y[i];
    }
    peridynamics::Field3 f(m.size());
    fm.forces(core::Exec{}, u, f, false);
    const Eigen::VectorXd Ku = K * q;
    double err = 0.0, ref = 0.0;
    for (std::size_t i = 0; i < m.size(); ++i) {
      // forces() returns force densities: times the point volume they are nodal forces
      err = std::max({err, std::fabs(Ku[2 * static_cast<Eigen::Index>(i)] + f.x[i] * m.volume[i]),
                      std::fabs(Ku[2 * static_cast<Eigen::Index>(i) + 1] + f.y[i] * m.volume[i])});
      ref = std::max(ref, std::fabs(Ku[2 * static_cast<Eigen::Index>(i)]));
    }
    // the geometric nonlinearity is O(eps / dx) relative
    EXPECT_LT(err / ref, 20.0 * eps / g.dx) << eps;
  }
}

// Handbook K on the isotropic PMB solid (plane strain, nu = 1/4), m = 3. The crack-extension energy at
// fixed grips against G = K^2 / E' from the handbook K at the measured load and a + da/2 (da: each tip
// advances by three cells). Measured at dx = 1 um (handbook over energy, a/W = 0.3 and 0.5): SE(B) (W =
// 60 dx) 0.950, 0.927; C(T) 0.919, 0.952; DC(T) 0.902, 0.932 (ASTM E399's disk; the same agreement as the
// C(T)'s checks its polynomial); centre crack (W = 80 dx) 0.940, 0.943; SENT with pinned ends (H = 4 W)
// 1.028, 0.990; the K-field, where the displacements are imposed, 1.061. (SENT with clamped
// grips has no handbook K: Tada's pinned G is 1.5x (a/W = 0.3) to 3x (0.5) its G.) The grid itself is
// not softer than the continuum: its interior is 2 % stiffer for G = K^2 / E' (test_pd_grid_stiffness.cpp),
// which alone would put handbook over energy at 1.02. The rest is the horizon against the specimen: the
// ratios converge as the grid is refined at a fixed specimen (docs/verification.md: at W = 30 dx SE(B)
// and C(T) give 0.79-0.87), which the next test checks. Tolerance 10 %.
TEST(PdStandard, EnergyReleaseRateAgreesWithTheHandbook) {
  const std::vector<json> specimens{
      {{"type", "senb"}, {"width", 60e-6}, {"a_over_w", 0.3}},
      {{"type", "senb"}, {"width", 60e-6}, {"a_over_w", 0.5}},
      {{"type", "ct"}, {"width", 60e-6}, {"a_over_w", 0.3}},
      {{"type", "ct"}, {"width", 60e-6}, {"a_over_w", 0.5}},
      {{"type", "dct"}, {"width", 60e-6}, {"a_over_w", 0.3}},
      {{"type", "dct"}, {"width", 60e-6}, {"a_over_w", 0.5}},
      {{"type", "centre_crack"}, {"width", 80e-6}, {"height", 160e-6}, {"a_over_w", 0.3}},
      {{"type", "centre_crack"}, {"width", 80e-6}, {"height", 160e-6}, {"a_over_w", 0.5}},
      {{"type", "kfield"}, {"width", 80e-6}, {"stress_intensity", 1e6}},
      {{"type", "sent"}, {"width", 60e-6}, {"height", 240e-6}, {"a_over_w", 0.3}, {"grips", "pinned"}},
      {{"type", "sent"}, {"width", 60e-6}, {"height", 240e-6}, {"a_over_w", 0.5}, {"grips", "pinned"}},
  };
  for (const auto& sp : specimens) {
    SCOPED_TRACE(sp.dump());
    const auto r = studies::run_case(pd_params(sp), core::Exec{}, false);
    const double Ge = r.summary["G_energy"], Ga = r.summary["G_anisotropic"], Gc = r.summary["G_compliance"];
    std::printf("%s: handbook / energy %.4f, G_init / G0 %.3f\n", sp.dump().c_str(), Ga / Ge,
                r.summary["G_init_over_G0"].get<double>());
    EXPECT_NEAR(Ga / Ge, 1.0, 0.10);
    const double U1 = r.solves[3].values[0], U2 = r.solves[3].values[1];
    EXPECT_NEAR(Gc / Ge, 4.0 * U1 * U2 / ((U1 + U2) * (U1 + U2)), 1e-9);  // the identity of the two routes
    EXPECT_LT(r.solver_stats["clapeyron_residual"].get<double>(), 1e-9);
    // the critical stretch is calibrated on the work to break every bond across a plane: the first bond
    // at the tip reaches it near G = G0 (measured 1.03 .. 1.25, and 1.35 for the pinned SENT at
    // a/W = 0.3, whose crack-parallel T-stress is the largest of these)
    EXPECT_NEAR(r.summary["G_init_over_G0"].get<double>(), 1.0, 0.40);
  }
}

// Refining the grid at a fixed specimen (SE(B), a/W = 0.5, W = 30 dx -> 60 dx) brings the handbook and
// energy routes together.
TEST(PdStandard, HandbookAgreementImprovesWithTheGrid) {
  double err_prev = 1e9;
  for (double dx : {2e-6, 1e-6}) {
    auto p = pd_params({{"type", "senb"}, {"width", 60e-6}, {"a_over_w", 0.5}});
    p["material"]["peridynamics"]["grid_spacing"] = dx;
    const auto r = studies::run_case(p, core::Exec{}, false);
    const double err = std::fabs(r.summary["G_anisotropic"].get<double>() / r.summary["G_energy"].get<double>() - 1.0);
    EXPECT_LT(err, err_prev) << dx;
    err_prev = err;
  }
}

TEST(PdStandard, BadSizesAreClearErrors) {
  // a ligament shorter than two horizons
  auto problems = studies::check_case(pd_params({{"type", "senb"}, {"width", 40e-6}, {"a_over_w", 0.9}}));
  ASSERT_FALSE(problems.empty());
  EXPECT_EQ(problems[0].case_pointer, "/specimen/a_over_w");
  // too few cells across
  problems = studies::check_case(pd_params({{"type", "ct"}, {"width", 4e-6}, {"a_over_w", 0.5}}));
  ASSERT_FALSE(problems.empty());
  EXPECT_EQ(problems[0].case_pointer, "/specimen/width");
  // no DCB, no load ramp
  problems =
      studies::check_case(pd_params({{"type", "dcb"}, {"length", 1e-4}, {"arm_height", 1e-5}, {"a_over_h", 4.0}}));
  ASSERT_FALSE(problems.empty());
  EXPECT_EQ(problems[0].case_pointer, "/specimen/type");
}

namespace {

json pd_summary(const json& specimen, double dx) {
  return studies::run_case(pd_params(specimen, 8.0, dx), core::Exec{}, false).summary;
}

double energy_over_handbook(const json& specimen, double dx) {
  const json r = pd_summary(specimen, dx);
  return r["G_energy"].get<double>() / r["G_anisotropic"].get<double>();
}

}  // namespace

// The same crack length given as a_over_w, as crack_length, by another rounding and one ulp either side
// cuts the same bonds (the tip of the C(T) at W/4 + a lies on a cell boundary, where mirror pairs of
// bonds pass through it), so the crack-extension energy is the same to the last bit; the handbook K, a
// smooth function of the length as written, to round-off.
TEST(PdStandard, RoundCrackLengthsGiveTheSameResultHoweverTheyAreWritten) {
  const double W = 60e-6;
  const json base{{"type", "ct"}, {"width", W}};
  json sp = base;
  sp["a_over_w"] = 0.4;
  const json reference = pd_summary(sp, 1e-6);
  for (double a : {24e-6, std::nextafter(24e-6, 0.0), std::nextafter(0.4 * W, 1.0)}) {
    sp = base;
    sp["crack_length"] = a;
    const json r = pd_summary(sp, 1e-6);
    EXPECT_EQ(r["G_energy"].get<double>(), reference["G_energy"].get<double>()) << "crack length " << a;
    EXPECT_NEAR(r["G_anisotropic"].get<double>() / reference["G_anisotropic"].get<double>(), 1.0, 1e-12);
  }
}

// The centre crack's energy route advances both tips by whole cells, so a single case converges with the
// grid like the phase average: at a/W = 0.5 (tips on cell boundaries) and at 0.41 (tips inside cells, at
// other phases on each grid), the error against the limit of the grid's own lattice (1 / 1.0195:
// test_pd_grid_stiffness.cpp) must shrink from dx = 2 um to 1 um. Measured (W = 80 um, H = 2 W, ratio to the handbook
// at dx = 2 and 1 um): a/W = 0.5: 1.174, 1.060; 0.41: 1.109, 1.035 (docs/verification.md has more). Asserted: the
// error shrinks, and is under 8 % at 1 um.
TEST(PdStandard, CentreCrackSingleCasesConverge) {
  const double limit = 1.0 / 1.0195;
  for (double aw : {0.5, 0.41}) {
    const json sp{{"type", "centre_crack"}, {"width", 80e-6}, {"height", 160e-6}, {"a_over_w", aw}};
    const double coarse = energy_over_handbook(sp, 2e-6), fine = energy_over_handbook(sp, 1e-6);
    std::printf("centre crack a/W = %.2f: %.4f (dx = 2 um), %.4f (1 um)\n", aw, coarse, fine);
    EXPECT_LT(std::fabs(fine - limit), std::fabs(coarse - limit)) << "a/W = " << aw;
    EXPECT_LT(std::fabs(fine - limit), 0.08) << "a/W = " << aw;
  }
}

// Why the short pinned SENT (a/W = 0.2) approaches the handbook slowly from below. Not the grips' height:
// H = 8 W instead of 4 W changes G by less than 1 %. It is the surface layer: points within a horizon of
// a free surface lack part of their family and are softer, and the crack starts at the free edge x = 0,
// so the soft layer takes a share of order delta / a of the crack's load. The PMB surface correction
// (which also removes the interior's 2 % excess stiffness, test_pd_grid_stiffness.cpp) raises the phase-
// averaged ratio from 0.944 to 1.014 at dx = 2 um (a = 6 cells); without it the ratio rises slowly with
// the grid towards the lattice limit 0.981 (docs/verification.md). Asserted at dx = 2 um over four tip
// phases: H = 8 W within 1 % of H = 4 W, and the correction bringing the ratio closer to its own limit
// (1, the interior made exact) than half the uncorrected grid's deficit against 0.981.
TEST(PdStandard, ShortSentDeficitIsTheSurfaceLayer) {
  const double W = 60e-6, dx = 2e-6, a = 0.2 * W;
  EXPECT_NEAR(test_support::pd_sent_ratio(8 * W, a, dx, false) / test_support::pd_sent_ratio(4 * W, a, dx, false), 1.0,
              0.01);
  double raw = 0.0, corrected = 0.0;
  for (int q = 0; q < 4; ++q) {
    raw += test_support::pd_sent_ratio(4 * W, a + q * dx / 4, dx, false) / 4;
    corrected += test_support::pd_sent_ratio(4 * W, a + q * dx / 4, dx, true) / 4;
  }
  std::printf("pinned SENT a/W = 0.2, dx = 2 um: %.4f, with the surface correction %.4f\n", raw, corrected);
  EXPECT_LT(std::fabs(1.0 - corrected), 0.5 * (1.0 / 1.0195 - raw));
  EXPECT_LT(raw, 1.0 / 1.0195);
}

// A spacing that does not divide the outline: the grid rounds each side to whole cells, which moves the
// back edge, so the W of the handbook and of the record is the one built. dx = 1.7 um: an SE(B) of
// W = 60 um is 35 cells (59.5 um); a C(T)'s 1.25 W = 75 um is 44 cells (74.8 um) with the load line still
// at 15 um, so W = 59.8 um; a DC(T)'s disk stays as requested (its box is rounded around it).
TEST(PdStandard, TheHandbookTakesTheWidthAsBuilt) {
  struct Case {
    const char* type;
    double width;
  };
  for (const Case k : {Case{"senb", 59.5e-6}, Case{"ct", 59.8e-6}, Case{"dct", 60e-6}}) {
    auto p = pd_params({{"type", k.type}, {"width", 60e-6}, {"a_over_w", 0.45}}, 0.0, 1.7e-6);
    const auto r = studies::run_case(p, core::Exec{}, false);
    EXPECT_NEAR(r.summary["width"].get<double>(), k.width, 1e-12) << k.type;
    const double a = r.summary["crack_length"].get<double>();
    EXPECT_NEAR(r.summary["a_over_w"].get<double>(), a / k.width, 1e-12) << k.type;
  }
}
