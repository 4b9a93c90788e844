// The standard specimens with an SPH solid (a material with "model": "sph", studies/analysis/pd_case.cpp):
// the grid's points as total-Lagrangian SPH particles, the pairs across the pre-crack left out of the
// families, solved as linear elastic problems. Checks: the energy release rate by crack extension against
// the handbook K of SE(B) and C(T) and against the imposed K of a K-field ring (K^2 / E'), converging as
// the spacing is refined; the compliance route's identity with the energy route; Clapeyron's theorem.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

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
