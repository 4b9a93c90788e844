// The standard specimens as brick lattices (specimens/standard.hpp) through the linear fracture route
// (studies/analysis/fracture.cpp): the energy release rate by crack extension at fixed load-point displacement, by
// the compliance derivative, and (K-field) by Sih-Paris-Irwin from the imposed K; the elastic-brittle
// initiation; the crack cut at any orientation; bad sizes; bitwise repeatability.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "analysis/fracture.hpp"
#include "brick_mortar/assembly.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"
#include "core/linear_solve.hpp"
#include "specimens/standard.hpp"

using namespace toughness;
namespace bm = toughness::brick_mortar;
using nlohmann::json;

namespace {

constexpr double kDeg = M_PI / 180.0;

json material(double strength = 50e6) {
  return {{"name", "nacre"},
          {"brick", {{"length", 5e-6}, {"thickness", 0.5e-6}, {"segments", 1}, {"poisson_ratio", 0.25}}},
          {"mortar",
           {{"youngs_modulus", 4e9},
            {"poisson_ratio", 0.35},
            {"bed_thickness", 25e-9},
            {"head_thickness", 25e-9},
            {"law", {{"type", "linear"}, {"strength", strength}}}}},
          {"overlap", 0.5},
          {"plane", "strain"}};
}

json params(json specimen) {
  specimen["name"] = "s";
  if (!specimen.contains("thickness")) specimen["thickness"] = 1.0;
  return {{"material", material()},
          {"specimen", specimen},
          {"loading", {{"opening", 50e-9}}},
          {"solver", {{"type", "linear"}, {"gauss_points", 2}}}};
}

bm::Architecture nacre() { return {5e-6, 0.5e-6, 25e-9, 25e-9, 0.5, 1}; }

}  // namespace

// Every type at the classic orientations. With P the work conjugate of the load-point displacement,
// Clapeyron holds exactly (P delta = 2 U); the two-solve compliance route then carries the energy
// route's information (measured 0.91 .. 1.00 of it; the DC(T) at 12 bricks: at 8 its compliance grows so
// fast within the period that the two-solve route gives 0.898). The compliance fit over four crack lengths is
// independent of it: on these specimens, 8 to 12 bricks wide, its four crack lengths span 3 brick
// periods, a third of the width or more, over which G changes, so it is only asserted within 30 %
// (measured 0.77 .. 1.25; test_lattice_fracture.cpp and test_dcb.cpp check it to 1 % on specimens large
// against a brick). The elastic-brittle onset is at the crack tip, not at a roller, pin or grip.
TEST(StandardSpecimens, EveryTypeGivesConsistentEnergyReleaseRates) {
  const std::vector<json> specimens{
      {{"type", "senb"}, {"width", 40e-6}, {"a_over_w", 0.4}},
      {{"type", "ct"}, {"width", 40e-6}, {"a_over_w", 0.45}},
      {{"type", "dct"}, {"width", 60e-6}, {"a_over_w", 0.45}},
      {{"type", "centre_crack"}, {"width", 60e-6}, {"height", 120e-6}, {"a_over_w", 0.4}},
      {{"type", "sent"}, {"width", 40e-6}, {"height", 40e-6}, {"a_over_w", 0.4}},
      {{"type", "kfield"}, {"width", 50e-6}, {"stress_intensity", 1e6}},
  };
  for (const auto& base : specimens)
    for (double angle : {0.0, 90.0}) {
      json sp = base;
      sp["orientation"] = angle * kDeg;
      SCOPED_TRACE(sp.dump());
      const auto r = studies::run_case(params(sp), core::Exec{}, false);
      const double Ge = r.summary["G_energy"], Gc = r.summary["G_compliance"];
      EXPECT_GT(Ge, 0.0);
      const double Gf = r.summary["G_compliance_fit"];
      EXPECT_NEAR(Gc / Ge, 1.0, 0.1);
      EXPECT_NEAR(Gf / Ge, 1.0, 0.3);
      EXPECT_LT(r.solver_stats["clapeyron_residual"].get<double>(), 1e-9);
      EXPECT_GT(r.summary["G_init"].get<double>(), 0.0);
      // the most loaded mortar near the tip is the most loaded anywhere (within round-off)
      EXPECT_LT(r.summary["onset_ratio_elsewhere"].get<double>(), 1.0 + 1e-9);
      const double a = r.summary["crack_length"];
      EXPECT_GT(a, 0.0);
    }
}

// K-field boundary layer on the lattice as a homogeneous orthotropic solid (docs/physics.md section 3): the
// crack-extension energy under the imposed ring displacements of K_I equals the Sih-Paris-Irwin G of the
// homogenised compliance. Measured 1.010 at 50 um (the crack advances by one brick period, 5 um, a tenth
// of the half side, so G is averaged over a 10 % change of the ring's distance from the tip; a smaller
// disc adds a few per cent). Also in mode II (phase 90 degrees): G from K_II alone.
TEST(StandardSpecimens, KFieldEnergyReleaseRateIsSihParisIrwin) {
  for (double phase : {0.0, 90.0}) {
    SCOPED_TRACE(phase);
    json sp{{"type", "kfield"},
            {"width", 80e-6},
            {"stress_intensity", 1e6},
            {"orientation", 0.0},
            {"phase_angle", phase * kDeg}};
    const auto r = studies::run_case(params(sp), core::Exec{}, false);
    const double Ge = r.summary["G_energy"], Ga = r.summary["G_anisotropic"];
    EXPECT_NEAR(Ge / Ga, 1.0, phase == 0.0 ? 0.03 : 0.10);
  }
}

// The pre-crack follows the mortar at any orientation: left of the tip no intact interface joins a
// particle above the crack line to one below it; right of the tip the two halves are joined.
TEST(StandardSpecimens, CrackSeparatesTheHalvesAtAnyOrientation) {
  for (double angle : {0.0, 30.0, 60.0, 90.0, 135.0}) {
    SCOPED_TRACE(angle);
    specimens::StandardParameters p;
    p.type = specimens::StandardType::sent;
    p.width = p.height = 40e-6;
    p.crack_length = 16e-6;
    p.orientation = angle * kDeg;
    const auto s = specimens::build_standard(nacre(), p);
    const auto& L = s.base.lattice;
    int joined_behind = 0, joined_ahead = 0;
    for (std::size_t k = 0; k < L.interfaces.size(); ++k) {
      if (!L.interfaces.intact[k]) continue;
      const auto a = static_cast<std::size_t>(L.interfaces.a[k]), b = static_cast<std::size_t>(L.interfaces.b[k]);
      if ((L.particles.cy[a] >= s.outline.crack_y) == (L.particles.cy[b] >= s.outline.crack_y)) continue;
      const double xm = 0.5 * (L.interfaces.x0[k] + L.interfaces.x1[k]);
      (xm < p.crack_length ? joined_behind : joined_ahead) += 1;
    }
    EXPECT_EQ(joined_behind, 0);
    EXPECT_GE(joined_ahead, 4);
    EXPECT_GT(s.base.crack_length, p.crack_length - 5e-6);
    EXPECT_LE(s.base.crack_length, p.crack_length + 5e-6);
  }
}

TEST(StandardSpecimens, TooSmallOrInconsistentSizesAreClearErrors) {
  specimens::StandardParameters p;
  p.type = specimens::StandardType::senb;
  p.width = 40e-6;
  p.crack_length = 39e-6;  // no ligament left
  auto has = [](const std::vector<specimens::SpecimenProblem>& v, const std::string& field) {
    for (const auto& e : v)
      if (e.field == field) return true;
    return false;
  };
  EXPECT_TRUE(has(specimens::check_standard(nacre(), p), "crack_length"));
  p.crack_length = 16e-6;
  p.span = 200e-6;
  p.height = 150e-6;  // a support span longer than the beam
  EXPECT_TRUE(has(specimens::check_standard(nacre(), p), "span"));
  p.span = 0.0;
  p.height = 0.0;
  EXPECT_TRUE(specimens::check_standard(nacre(), p).empty());
  p.width = 12e-6;  // fewer than four bricks across at orientation 0
  EXPECT_TRUE(has(specimens::check_standard(nacre(), p), "width"));
  p.width = 40e-6;
  p.orientation = std::nan("");
  EXPECT_TRUE(has(specimens::check_standard(nacre(), p), "orientation"));
  p.orientation = 0.0;
  p.type = specimens::StandardType::ct;
  p.crack_length = 40e-6;  // the crack tip past the back edge
  EXPECT_TRUE(has(specimens::check_standard(nacre(), p), "crack_length"));
  EXPECT_THROW(specimens::build_standard(nacre(), p), std::invalid_argument);
  // the case checks name the manifest field
  json sp{{"type", "senb"}, {"width", 40e-6}, {"a_over_w", 0.4}, {"span", 200e-6}, {"length", 150e-6}};
  const auto problems = studies::check_case(params(sp));
  ASSERT_FALSE(problems.empty());
  EXPECT_EQ(problems[0].case_pointer, "/specimen/span");
}

// The same physical case twice: bitwise identical numbers.
TEST(StandardSpecimens, SameCaseTwiceIsBitwiseIdentical) {
  json sp{{"type", "ct"}, {"width", 40e-6}, {"a_over_w", 0.5}, {"orientation", 30 * kDeg}};
  const auto r1 = studies::run_case(params(sp), core::Exec{core::Backend::host, 1}, true);
  const auto r2 = studies::run_case(params(sp), core::Exec{core::Backend::host, 2}, true);
  EXPECT_EQ(r1.summary.dump(), r2.summary.dump());
  ASSERT_EQ(r1.fields.size(), r2.fields.size());
  for (std::size_t i = 0; i < r1.fields.size(); ++i)
    EXPECT_EQ(r1.fields[i].values, r2.fields[i].values) << r1.fields[i].name;
}
