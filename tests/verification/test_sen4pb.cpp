// The single-edge-notched four-point bend beam (sen4pb, docs/physics.md section 3): the peridynamic
// isotropic solid's crack-extension G against Tada's pure-bending handbook K, the equal share of the load
// between the two load points, and the validation of the inner span.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "analysis/fracture.hpp"
#include "campaign/manifest.hpp"
#include "core/linear_solve.hpp"
#include "pd_case_params.hpp"
#include "peridynamics/laws/pmb.hpp"
#include "peridynamics/linear_stiffness.hpp"
#include "specimens/pd_standard.hpp"

using namespace toughness;
using nlohmann::json;
namespace sp = toughness::specimens;

namespace {

using test_support::pd_params;

/// G_energy / G_handbook of the PMB sen4pb (S = 4 W, S_i = S / 2) at a/W on spacing dx.
double energy_over_handbook(double a_over_w, double dx) {
  const auto r = studies::run_case(pd_params({{"type", "sen4pb"}, {"width", 60e-6}, {"a_over_w", a_over_w}}, 8.0, dx),
                                   core::Exec{}, false);
  return r.summary["G_energy"].get<double>() / r.summary["G_anisotropic"].get<double>();
}

/// The u reactions summed over each load point's row of a linear PMB solve of the sen4pb `p`.
std::array<double, 2> load_point_reactions(const sp::StandardParameters& p, double dx) {
  sp::PdGridOptions g;
  g.dx = dx;
  g.horizon_factor = 3.0;
  const auto s = sp::build_pd_standard(p, g);
  sp::StandardLoad load;
  load.opening = 50e-9;
  const auto L = sp::pd_standard_load_pattern(s, p, load);
  const auto law = peridynamics::PmbLaw::from_moduli(g.dim, 70e9, s.model.delta, s.model.thickness, 0.0);
  const auto sol = core::solve_linear(peridynamics::pmb_stiffness(s.model, law), {L.dofs, L.unit_values});
  std::array<double, 2> R{0.0, 0.0};
  for (int k = 0; k < 2; ++k)
    for (int i : s.set(k == 0 ? "lower_load_point" : "upper_load_point"))
      for (std::size_t j = 0; j < L.dofs.size(); ++j)
        if (L.dofs[j] == 2 * i) R[static_cast<std::size_t>(k)] += sol.reactions[j];
  return R;
}

}  // namespace

// Isotropic PMB (plane strain, nu = 1/4, m = 3), S = 4 W, S_i = S / 2 = 2 W: the load points lie W from
// the crack plane, where the beam is in pure bending (Tada's K, sigma = 6 M / (B W^2), M = P (S - S_i) / 4,
// P the measured total load). Measured G_energy / G_handbook at a/W = 0.3 and 0.5: 1.146, 1.241 at
// W = 30 dx; 1.056, 1.077 at W = 60 dx (SE(B) at 60 dx: 1.043, 1.070, test_pd_standard.cpp). The excess is
// the grid's own 2 % stiffness plus the horizon against the specimen, and it shrinks with refinement
// (asserted); the tolerance is SE(B)'s, 10 % at W = 60 dx.
TEST(Sen4pb, EnergyReleaseRateAgreesWithThePureBendingHandbook) {
  for (double aw : {0.3, 0.5}) {
    const double coarse = energy_over_handbook(aw, 2e-6), fine = energy_over_handbook(aw, 1e-6);
    std::printf("sen4pb a/W = %.1f: G_energy / G_handbook %.4f (W = 30 dx), %.4f (W = 60 dx)\n", aw, coarse, fine);
    EXPECT_NEAR(fine, 1.0, 0.10) << "a/W = " << aw;
    EXPECT_LT(std::fabs(fine - 1.0), std::fabs(coarse - 1.0)) << "a/W = " << aw;
  }
}

// Equal load-point displacements share the load equally only by symmetry about the crack plane: the
// grid (an even number of cells along the beam, so that the crack line is its middle cell boundary) and
// the rollers' and load points' rows, which the builder mirrors about the crack line. Then the two
// reactions agree to round-off (measured 7e-13). The default beam on this grid, L = 4.5 W = 135 cells, has
// an odd number: the crack line is half a cell off the middle, which breaks the symmetry, and the same
// check fails (measured 1.6e-3: the shares differ by that much, the total load P is what the routes use).
TEST(Sen4pb, TheTwoLoadPointsShareTheLoadEqually) {
  const double dx = 2e-6;
  sp::StandardParameters p;
  p.type = sp::StandardType::sen4pb;
  p.width = 60e-6;
  p.crack_length = 18e-6;
  p.height = 4.5 * p.width + dx;        // 136 cells
  for (double inner : {0.0, 100e-6}) {  // the default S / 2, whose load points lie on cell boundaries, and another
    p.inner_span = inner;
    const auto R = load_point_reactions(p, dx);
    std::printf("sen4pb S_i = %g: load-point reactions %.17g, %.17g\n", inner, R[0], R[1]);
    EXPECT_GT(std::fabs(R[0]), 0.0);
    EXPECT_NEAR(R[0] / R[1], 1.0, 1e-9) << "S_i = " << inner;
  }
  p.inner_span = 0.0;
  p.height = 0.0;  // the default 4.5 W: 135 cells
  const auto R = load_point_reactions(p, dx);
  std::printf("sen4pb, odd beam: load-point reactions %.17g, %.17g\n", R[0], R[1]);
  EXPECT_GT(std::fabs(R[0] / R[1] - 1.0), 1e-4);
}

// The inner span is validated against the outer span and the discretisation, by field, before any work;
// the width is required by the manifest schema.
TEST(Sen4pb, BadInnerSpansAndAMissingWidthAreClearErrors) {
  const json material{{"name", "glass"},
                      {"model", "peridynamics"},
                      {"peridynamics", {{"youngs_modulus", 70e9}, {"grid_spacing", 1e-6}, {"horizon_factor", 3.0}}}};
  auto problem_at = [](const json& specimen) {
    const auto problems = studies::check_case(pd_params(specimen));
    return problems.empty() ? std::string("none") : problems[0].case_pointer + ": " + problems[0].found;
  };
  const json ok{{"type", "sen4pb"}, {"width", 60e-6}, {"a_over_w", 0.3}};
  EXPECT_EQ(problem_at(ok), "none");
  for (double inner : {240e-6, 300e-6, 2e-6, 238e-6}) {  // = S, > S, closer than a horizon, next to a roller
    json sp = ok;
    sp["inner_span"] = inner;
    const std::string found = problem_at(sp);
    EXPECT_EQ(found.rfind("/specimen/inner_span: ", 0), 0u) << inner << ": " << found;
  }
  // the brick lattice: within a brick
  specimens::StandardParameters p;
  p.type = specimens::StandardType::sen4pb;
  p.width = 40e-6;
  p.crack_length = 16e-6;
  const brick_mortar::Architecture nacre{5e-6, 0.5e-6, 25e-9, 25e-9, 0.5, 1};
  EXPECT_TRUE(specimens::check_standard(nacre, p).empty());
  for (double inner : {160e-6, 0.2e-6}) {
    p.inner_span = inner;
    const auto e = specimens::check_standard(nacre, p);
    ASSERT_FALSE(e.empty()) << inner;
    EXPECT_EQ(e[0].field, "inner_span") << inner;
  }
  // the manifest: the width is required, an inner span must be a positive length
  json doc{{"campaign", {{"name", "t"}}},
           {"materials", {material}},
           {"specimens", {{{"name", "b"}, {"type", "sen4pb"}, {"a_over_w", 0.3}, {"inner_span", -1e-6}}}},
           {"loading", {{"opening", 1e-8}}}};
  std::vector<std::string> pointers;
  try {
    studies::parse_manifest(doc.dump(), "t.json");
  } catch (const studies::InputError& e) {
    for (const auto& d : e.diagnostics()) pointers.push_back(d.pointer);
  }
  EXPECT_NE(std::find(pointers.begin(), pointers.end(), "/specimens/0/width"), pointers.end());
  EXPECT_NE(std::find(pointers.begin(), pointers.end(), "/specimens/0/inner_span"), pointers.end());
}
