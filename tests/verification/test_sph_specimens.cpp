// The standard specimens with an SPH solid (a material with "model": "sph", studies/analysis/pd_case.cpp):
// the grid's points as total-Lagrangian SPH particles, the pairs across the pre-crack left out of the
// families, solved as linear elastic problems. Checks: the energy release rate by crack extension against
// the handbook K of SE(B) and C(T) and against the imposed K of a K-field ring (K^2 / E'), converging as
// the spacing is refined; the compliance route's identity with the energy route; Clapeyron's theorem.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "analysis/fracture.hpp"

using namespace toughness;
using nlohmann::json;

namespace {

json sph_params(json specimen, double dx, double nu = 0.22) {
  specimen["name"] = "s";
  specimen["thickness"] = 1.0;
  return {{"material",
           {{"name", "glass"},
            {"model", "sph"},
            {"sph", {{"youngs_modulus", 70e9}, {"poisson_ratio", nu}, {"grid_spacing", dx}, {"plane", "strain"}}}}},
          {"specimen", specimen},
          {"loading", {{"opening", 50e-9}}},
          {"solver", {{"type", "linear"}}}};
}

/// |G_energy / G_reference - 1| of one case, after the checks that hold for every case.
double handbook_error(const json& specimen, double dx) {
  const auto r = studies::run_case(sph_params(specimen, dx), core::Exec{}, false);
  const double Ge = r.summary["G_energy"], Ga = r.summary["G_anisotropic"], Gc = r.summary["G_compliance"];
  const double U1 = r.solves[3].values[0], U2 = r.solves[3].values[1];
  EXPECT_NEAR(Gc / Ge, 4.0 * U1 * U2 / ((U1 + U2) * (U1 + U2)), 1e-9);  // the identity of the two routes
  EXPECT_LT(r.solver_stats["clapeyron_residual"].get<double>(), 1e-9);
  std::printf("%s dx = %.2g um: G_energy / G_handbook = %.4f\n", specimen.dump().c_str(), dx * 1e6, Ge / Ga);
  return std::fabs(Ge / Ga - 1.0);
}

}  // namespace

// Spacings 2, 1.5 and 1 um on W = 60-80 um (30-80 particles across), a/W off round values. The error is
// that of the discretisation near the tip, about first order in dx: measured 17-31 % at 2 um and 8-9 % at
// 1 um for these specimens (SE(B) and C(T) above the handbook, the K-field below), so each refinement must
// shrink it and 1 um must be within 12 %.
TEST(SphSpecimens, EnergyReleaseRateConvergesToTheHandbook) {
  const std::vector<json> specimens{
      {{"type", "senb"}, {"width", 60e-6}, {"a_over_w", 0.45}},
      {{"type", "ct"}, {"width", 60e-6}, {"a_over_w", 0.55}},
      {{"type", "kfield"}, {"width", 80e-6}, {"stress_intensity", 1e6}},
  };
  for (const auto& sp : specimens) {
    SCOPED_TRACE(sp.dump());
    double previous = 1e300;
    for (double dx : {2e-6, 1.5e-6, 1e-6}) {
      const double err = handbook_error(sp, dx);
      EXPECT_LT(err, previous) << "dx " << dx;
      previous = err;
    }
    EXPECT_LT(previous, 0.12);
  }
}

namespace {

struct CohesiveLevel {
  double dx, sigma_c;
};

/// The self-similar sequence: l_ch / dx = 9.3 held while l_ch / W halves (l_ch = E' G0 / sigma_c^2 with
/// E' = 74.7 GPa, G0 = 10 J/m^2: 9.3, 4.7 and 2.3 um). TOUGHNESS_SPH_COHESIVE=full adds the third level
/// (a 260k-particle SE(B), 5 minutes and 9 GB).
std::vector<CohesiveLevel> cohesive_levels() {
  std::vector<CohesiveLevel> l{{1e-6, 283e6}, {0.5e-6, 400e6}};
  const char* env = std::getenv("TOUGHNESS_SPH_COHESIVE");
  if (env && std::string(env) == "full") l.push_back({0.25e-6, 566e6});
  return l;
}

/// G_init / G0 of one case, after the checks that hold for every cohesive case.
double cohesive_ratio(const json& specimen, const CohesiveLevel& level) {
  json p = sph_params(specimen, level.dx, 0.25);
  p["material"]["sph"]["critical_energy_release_rate"] = 10.0;
  p["material"]["sph"]["cohesive_strength"] = level.sigma_c;
  const auto r = studies::run_case(p, core::Exec{}, false);
  const double ratio = r.summary["G_init_over_G0"];
  // the ramp's energy balance (the trapezoid of P dDelta against stored plus dissipated energy)
  EXPECT_LT(r.solver_stats["cohesive_energy_residual"].get<double>(), 1e-3);
  // undamaged pairs stand for the solid they replace: the glued specimen is as compliant within 5 %
  EXPECT_NEAR(r.summary["glued_compliance_ratio"].get<double>(), 1.0, 0.05);
  std::printf("%s dx = %.2g um, l_ch = %.2f um: G_init / G0 = %.4f (zone %.2f um, P_peak / P_init %.3f)\n",
              specimen.dump().c_str(), level.dx * 1e6, r.summary["characteristic_length"].get<double>() * 1e6, ratio,
              r.summary["cohesive_zone_length"].get<double>() * 1e6,
              r.summary["P_peak"].get<double>() / r.summary["P_init"].get<double>());
  return ratio;
}

}  // namespace

// Initiation by cohesive pairs whose work of separation is G0 (docs/physics.md section 6.3). The
// J-integral round the cohesive zone is G0 at initiation; the LEFM reading of the load approaches it as
// the zone shrinks against the specimen. Measured (dx 1, 0.5, 0.25 um): the K-field 1.096, 1.042, 1.018
// (the zone lengthens the crack inside a ring that imposes the field of the initial one); the SE(B) at
// a/W 0.5 0.682, 0.813, 0.901 (below: G grows with a, and the zone is read as the initial crack). So the
// error must shrink by at least 1.4 per level (measured 1.7-2.3), keep its sign, and the first-order
// extrapolation of the last two levels must lie within 3 % of G0 for the K-field (measured 0.988) and
// 8 % for the SE(B) (0.944 from the default levels, whose error falls more slowly than first order;
// 0.989 from the full ones).
TEST(SphSpecimens, CohesiveInitiationApproachesG0AsTheZoneShrinks) {
  const std::vector<std::pair<json, double>> specimens{
      {{{"type", "kfield"}, {"width", 78e-6}, {"stress_intensity", 1e6}}, 0.03},
      {{{"type", "senb"}, {"width", 60e-6}, {"a_over_w", 0.47}}, 0.08},
  };
  for (const auto& [sp, tolerance] : specimens) {
    SCOPED_TRACE(sp.dump());
    std::vector<double> ratios;
    for (const auto& level : cohesive_levels()) ratios.push_back(cohesive_ratio(sp, level));
    const bool kfield = sp["type"] == "kfield";
    for (std::size_t i = 0; i < ratios.size(); ++i) {
      EXPECT_EQ(ratios[i] > 1.0, kfield) << "level " << i;
      if (i > 0) EXPECT_LT(std::fabs(ratios[i] - 1.0) * 1.4, std::fabs(ratios[i - 1] - 1.0)) << "level " << i;
    }
    const double extrapolated = 2.0 * ratios.back() - ratios[ratios.size() - 2];
    EXPECT_NEAR(extrapolated, 1.0, tolerance);
  }
}

// The cohesive pairs need both G0 and the strength, a cohesive zone the grid resolves
// (l_ch = E' G0 / sigma_c^2 >= 4 dx) and a mode I specimen; each refusal names the key.
TEST(SphSpecimens, CohesiveInputsAreCheckedAtValidation) {
  const json sp{{"type", "senb"}, {"width", 60e-6}, {"a_over_w", 0.45}};
  auto problems = [&](double G0, double sigma_c, json specimen) {
    json p = sph_params(specimen, 2e-6, 0.25);
    if (G0 > 0.0) p["material"]["sph"]["critical_energy_release_rate"] = G0;
    if (sigma_c > 0.0) p["material"]["sph"]["cohesive_strength"] = sigma_c;
    return studies::check_case(p);
  };
  EXPECT_TRUE(problems(10.0, 200e6, sp).empty());
  EXPECT_TRUE(problems(0.0, 0.0, sp).empty());
  const auto only_g0 = problems(10.0, 0.0, sp);
  ASSERT_EQ(only_g0.size(), 1u);
  EXPECT_EQ(only_g0[0].case_pointer, "/material/sph/cohesive_strength");
  const auto only_strength = problems(0.0, 200e6, sp);
  ASSERT_EQ(only_strength.size(), 1u);
  EXPECT_EQ(only_strength[0].case_pointer, "/material/sph/critical_energy_release_rate");
  // E' = 74.67 GPa (nu 1/4, plane strain), G0 10 J/m^2, dx 2 um: l_ch = 4 dx at sigma_c = 305.5 MPa
  EXPECT_TRUE(problems(10.0, 305e6, sp).empty());
  const auto strong = problems(10.0, 306e6, sp);
  ASSERT_EQ(strong.size(), 1u);
  EXPECT_EQ(strong[0].case_pointer, "/material/sph/cohesive_strength");
  EXPECT_NE(strong[0].found.find("l_ch"), std::string::npos);
  const json mixed{{"type", "kfield"}, {"width", 80e-6}, {"stress_intensity", 1e6}, {"phase_angle", 0.3}};
  const auto mode = problems(10.0, 200e6, mixed);
  ASSERT_EQ(mode.size(), 1u);
  EXPECT_EQ(mode[0].case_pointer, "/specimen/phase_angle");
  EXPECT_TRUE(problems(0.0, 0.0, mixed).empty());  // without cohesive pairs a mixed K-field is fine
}

// A cohesive zone as long as the specimen: every pair of the ligament softens before the tip pair
// separates, so the specimen fails by strength and the case fails with that reason, not a G_init.
TEST(SphSpecimens, ACohesiveZoneOverTheWholeLigamentIsAFailedCase) {
  json p = sph_params({{"type", "kfield"}, {"width", 40e-6}, {"stress_intensity", 1e6}}, 2e-6, 0.25);
  p["material"]["sph"]["critical_energy_release_rate"] = 1e6;  // l_ch = 1.9 m
  p["material"]["sph"]["cohesive_strength"] = 200e6;
  EXPECT_TRUE(studies::check_case(p).empty());
  try {
    studies::run_case(p, core::Exec{}, false);
    ADD_FAILURE() << "expected the case to fail";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("fails by strength"), std::string::npos) << e.what();
  }
}
