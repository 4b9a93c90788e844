// Convergence study (ctest label convergence): the K-field boundary layer with the brick rows across the
// crack (orientation 90 degrees). G_anisotropic / G_energy - 1 must fall like brick length / W: halve
// when W doubles, with a Richardson limit near 0. The reduced default runs W = 75 and 150 um;
// TOUGHNESS_CONVERGENCE_FULL=1 adds 300 and 600 um (the table of docs/verification.md, "K-field boundary
// layer").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/fracture.hpp"

using nlohmann::json;

namespace {

bool full_study() {
  const char* v = std::getenv("TOUGHNESS_CONVERGENCE_FULL");
  return v != nullptr && std::string(v) == "1";
}

json kfield_case(double width, double orientation_deg) {
  const json material{
      {"name", "nacre"},
      {"brick", {{"length", 5e-6}, {"thickness", 0.5e-6}, {"segments", 1}, {"poisson_ratio", 0.25}}},
      {"mortar",
       {{"youngs_modulus", 4e9}, {"poisson_ratio", 0.35}, {"bed_thickness", 25e-9}, {"head_thickness", 25e-9}}},
      {"overlap", 0.5},
      {"plane", "strain"}};
  const json specimen{{"name", "k"},      {"type", "kfield"},        {"width", width},
                      {"thickness", 1.0}, {"stress_intensity", 1e6}, {"orientation", orientation_deg * M_PI / 180.0}};
  return {{"material", material},
          {"specimen", specimen},
          {"loading", {{"opening", 50e-9}}},
          {"solver", {{"type", "linear"}}}};
}

}  // namespace

// Each doubling of W must divide the excess e(W) = G_anisotropic / G_energy - 1 by 1.7 to 2.5 (first
// order: 2; measured 2.24, 2.13, 2.05 from 75 to 600 um), and the first-order Richardson limit
// 2 e(2W) - e(W) of each pair must be small against the excess itself, below e(W) / 5 (measured -0.062,
// -0.016, -0.003, a tenth to a fortieth of e(W)): the ratio tends to 1, and the excess is a size effect of
// about 7 L / W (7.1 at 600 um).
TEST(KFieldConvergence, NinetyDegreeExcessFallsLikeBrickLengthOverWidth) {
  const std::vector<double> widths =
      full_study() ? std::vector<double>{75e-6, 150e-6, 300e-6, 600e-6} : std::vector<double>{75e-6, 150e-6};
  std::vector<double> excess;
  std::printf(
      "| W [um] | W / L | bricks | G_anisotropic / G_energy at 90 deg | (ratio - 1) W / L |\n| --- | --- | --- | --- | "
      "--- |\n");
  for (double W : widths) {
    const auto r = toughness::studies::run_case(kfield_case(W, 90.0), toughness::core::Exec{}, false);
    const double ratio = r.summary["G_anisotropic"].get<double>() / r.summary["G_energy"].get<double>();
    excess.push_back(ratio - 1.0);
    std::printf("| %g | %g | %g | %.4f | %.2f |\n", W * 1e6, W / 5e-6, r.summary["n_bricks"].get<double>(), ratio,
                (ratio - 1.0) * W / 5e-6);
  }
  for (std::size_t i = 0; i + 1 < excess.size(); ++i) {
    EXPECT_GT(excess[i], 0.0);
    EXPECT_GT(excess[i] / excess[i + 1], 1.7) << "W " << widths[i];
    EXPECT_LT(excess[i] / excess[i + 1], 2.5) << "W " << widths[i];
  }
  for (std::size_t i = 0; i + 1 < excess.size(); ++i)
    EXPECT_LT(std::fabs(2.0 * excess[i + 1] - excess[i]), 0.2 * excess[i]) << "W " << widths[i];
}
