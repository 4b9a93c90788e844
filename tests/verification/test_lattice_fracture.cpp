// Energy release rate of the elastic rigid-brick SENT lattice: the compliance fit against the energy
// route, both against the closed-form steady state of a clamped strip; compliance monotone in crack length;
// thread-count independence.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "analysis/fracture.hpp"

using namespace toughness;
using nlohmann::json;

namespace {

constexpr double L = 5e-6, t = 0.5e-6, h = 25e-9, t1 = 25e-9, E = 4e9, nu = 0.35;

json case_params(double width, double height, double a_over_w, double overlap = 0.5) {
  return json{
      {"material",
       {{"name", "m"},
        {"brick", {{"length", L}, {"thickness", t}}},
        {"mortar", {{"youngs_modulus", E}, {"poisson_ratio", nu}, {"bed_thickness", h}, {"head_thickness", t1}}},
        {"overlap", overlap}}},
      {"specimen",
       {{"name", "s"},
        {"type", "sent"},
        {"width", width},
        {"height", height},
        {"thickness", 1.0},
        {"a_over_w", a_over_w}}},
      {"loading", {{"opening", 20e-9}}},
      {"solver", {{"type", "linear"}, {"gauss_points", 2}}}};
}

}  // namespace

// The compliance fit, a least-squares quadratic through C(a) at a - da, a, a + da and a + 2 da (da one
// brick period), against the energy route at a + da/2. The fit uses two crack lengths the energy route
// does not, so a wrong crack length, reaction or cut in any solve shows; both are finite differences,
// with truncation errors 0.34 da^2 C''' and 0.04 da^2 C''' (measured differences 0.15 % at a/W = 0.2,
// 0.27 % at 0.4, 0.62 % at 0.6: the compliance curves upward as the ligament shrinks). Asserted within
// 1 %, at round and non-round a/W. Clapeyron (2U = P delta) checks the reactions against the energy.
TEST(LatticeFracture, ComplianceFitOverFourCrackLengthsAgreesWithEnergyRoute) {
  for (double x : {0.2, 0.4, 0.6, 0.4375}) {
    SCOPED_TRACE(x);
    const auto r = studies::run_case(case_params(40 * (L + t1), 20 * (t + h), x), core::Exec{}, false);
    const double Ge = r.summary["G_energy"], Gf = r.summary["G_compliance_fit"];
    EXPECT_NEAR(Gf / Ge, 1.0, 0.01);
    ASSERT_EQ(r.solves[0].name, "crack_length");
    const auto& a = r.solves[0].values;
    ASSERT_EQ(a.size(), 4u);
    for (std::size_t i = 1; i < a.size(); ++i) EXPECT_NEAR(a[i] - a[i - 1], L + t1, 1e-12) << i;
    EXPECT_LT(r.solver_stats["clapeyron_residual"].get<double>(), 1e-9);
    EXPECT_NEAR(r.summary["crack_advance"].get<double>(), L + t1, 1e-12);
  }
}

TEST(LatticeFracture, ComplianceGrowsWithCrackLength) {
  double previous = 0.0;
  for (double x : {0.2, 0.3, 0.4, 0.5, 0.6}) {
    const auto r = studies::run_case(case_params(30 * (L + t1), 20 * (t + h), x), core::Exec{}, false);
    const double C = r.summary["compliance"];
    EXPECT_GT(C, previous) << "a/W = " << x;
    previous = C;
  }
}

TEST(LatticeFracture, LongStripReachesSteadyStateEnergyRelease) {
  // Far ahead of the crack a clamped strip is uniformly stretched: each of the rows - 1 bed lines opens by
  // delta / (rows - 1), over the fraction (L - t1)/(L + t1) of its length where bricks overlap; far
  // behind, both halves are unloaded. Crack growth moves that energy density out of the strip:
  //   G_ss = k_n delta^2 (L - t1) / (2 (rows - 1)(L + t1)),  k_n = M_m / h.
  const int rows = 16;
  const auto r = studies::run_case(case_params(80 * (L + t1), rows * t + (rows - 1) * h, 0.5), core::Exec{}, false);
  const double M = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu));
  const double delta = 20e-9;
  const double G_ss = (M / h) * delta * delta * (L - t1) / (2.0 * (rows - 1) * (L + t1));
  // End effects decay over a few strip heights; crack tip and far edge are ~40 periods (> 20 H) away.
  EXPECT_NEAR(r.summary["G_energy"].get<double>() / G_ss, 1.0, 2e-3);
  EXPECT_NEAR(r.summary["G_compliance"].get<double>() / G_ss, 1.0, 2e-3);
  EXPECT_NEAR(r.summary["G_compliance_fit"].get<double>() / G_ss, 1.0, 2e-3);
}

// The oriented lattice (every standard specimen but the SENT at orientation exactly 0) within round-off of
// orientation 0, against the same steady state. Its rows are laid from the outline's centre, so the
// height's phase against the rows varies: whole rows and no top joint, a top joint cut by the edge, both
// outer rows clipped. At every phase and tilt the grips must take the outer rows whole (a grip that takes
// a row in part leaves the strip free over part of its width: G came out 10^-5 of G_ss at 1e-9 rad, and the
// centre-cracked panel 17 % low at orientation 0). The rigid grips make the clipped rows' thickness
// irrelevant: 15 bed lines lie between them in every case. Within 2e-3 as above; the tilt itself changes
// G by O(angle^2).
TEST(LatticeFracture, OrientedLatticeGripsWholeRowsAtEveryHeightPhase) {
  const int rows = 16;
  const double M = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu));
  const double delta = 20e-9;
  const double G_ss = (M / h) * delta * delta * (L - t1) / (2.0 * (rows - 1) * (L + t1));
  for (const char* type : {"sent", "centre_crack"})
    for (const double H : {rows * t + (rows - 1) * h, rows * (t + h), (rows - 0.5) * (t + h)})
      for (const double angle : {0.0, 1e-12, 1e-9, 1e-7, 1e-5}) {
        if (std::string(type) == "sent" && angle == 0.0) continue;  // the row-aligned builder, tested above
        SCOPED_TRACE(std::string(type) + " H = " + std::to_string(H) + " angle = " + std::to_string(angle));
        json p = case_params(80 * (L + t1), H, 0.5);
        p["specimen"]["type"] = type;
        p["specimen"]["orientation"] = angle;
        const auto r = studies::run_case(p, core::Exec{}, false);
        EXPECT_NEAR(r.summary["G_energy"].get<double>() / G_ss, 1.0, 2e-3);
      }
}

TEST(LatticeFracture, SameResultForAnyThreadCount) {
  const json p = case_params(30 * (L + t1), 20 * (t + h), 0.35);
  const auto one = studies::run_case(p, core::Exec{core::Backend::host, 1}, true);
  const auto two = studies::run_case(p, core::Exec{core::Backend::host, 2}, true);
  EXPECT_EQ(one.summary["G_energy"].get<double>(), two.summary["G_energy"].get<double>());
  EXPECT_EQ(one.summary["compliance"].get<double>(), two.summary["compliance"].get<double>());
  ASSERT_EQ(one.fields.size(), two.fields.size());
  for (std::size_t f = 0; f < one.fields.size(); ++f)
    EXPECT_EQ(one.fields[f].values, two.fields[f].values) << one.fields[f].name;
}

TEST(LatticeFracture, InterfaceEnergiesSumToStrainEnergy) {
  const auto r = studies::run_case(case_params(30 * (L + t1), 20 * (t + h), 0.35), core::Exec{}, true);
  double sum = 0.0;
  for (const auto& f : r.fields)
    if (f.name == "interface_energy")
      for (double e : f.values) sum += e;
  EXPECT_NEAR(sum, r.summary["strain_energy"].get<double>(), 1e-10 * sum);
}
