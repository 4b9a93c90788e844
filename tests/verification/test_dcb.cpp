// DCB along a bed joint (docs/physics.md section 4) on a rigid-brick lattice loaded through pins: G by the
// crack-extension energy against corrected beam theory, G = 12 P^2 (a + chi h)^2 / (E1 B^2 h^3), with
// the architecture's homogenised moduli and Williams's orthotropic root-rotation length chi h
// (specimens/handbook.hpp), as the arms hold more rows; the compliance fit over four crack lengths
// against both; the pins well posed over the range of parameters the specimen allows.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/fracture.hpp"
#include "brick_mortar/assembly.hpp"
#include "brick_mortar/homogenize.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"
#include "specimens/dcb.hpp"
#include "specimens/handbook.hpp"

using namespace toughness;
namespace bm = toughness::brick_mortar;
using nlohmann::json;

namespace {

constexpr double kB = 1e-6, kDelta = 1e-8, kE = 20e9, kNu = 0.3;

bm::Architecture rigid(double overlap = 0.5) { return {5e-6, 1e-6, 0.25e-6, 0.25e-6, overlap, 1}; }

struct DcbSolve {
  double a, P, U, load_line;
  double anchor_u, anchor_v;  ///< the anchor's reactions
  double pin_x_bottom, pin_x_top, pin_length_bottom, pin_length_top;
};

DcbSolve solve_dcb(const bm::Architecture& arch, double L, double h, double a, bm::BrickElasticity brick = {}) {
  specimens::DcbParameters p;
  p.length = L;
  p.arm_height = h;
  p.thickness = kB;
  p.crack_length = a;
  const auto s = specimens::build_dcb(arch, p);
  const auto mortar = bm::LinearElasticMortar::from_moduli(kE, kNu, arch.bed_thickness);
  const bm::MortarLaws<bm::LinearElasticMortar> laws{mortar, mortar};
  const bm::BrickSystem<bm::LinearElasticMortar> sys(s.base.lattice, laws, 2, p.thickness, core::Exec{}, brick);
  const std::vector<double> q0(sys.num_dofs(), 0.0);
  const auto sol = core::solve_linear(sys.hessian(q0.data()), specimens::dcb_constraints(s, kDelta));
  const auto& b = s.base.lattice.particles;
  const auto bot = static_cast<std::size_t>(s.base.bottom_grip[0]), top = static_cast<std::size_t>(s.base.top_grip[0]);
  return {s.base.crack_length,
          specimens::dcb_reaction(s, sol.reactions),
          sol.energy,
          s.load_line,
          sol.reactions[2],
          sol.reactions[3],
          b.cx[bot],
          b.cx[top],
          b.length[bot] * arch.segments,
          b.length[top] * arch.segments};
}

struct Ratios {
  double corrected, plain;  ///< G_energy over beam theory with and without the root rotation
};

/// G_energy at a + da/2 (da one brick period) over beam theory at the same crack length and load, the
/// lever arm measured from the pins' load line.
Ratios beam_ratios(int rows, double a_over_h) {
  const auto arch = rigid();
  const auto mortar = bm::LinearElasticMortar::from_moduli(kE, kNu, arch.bed_thickness);
  const bm::Homogenized hom = bm::homogenize(arch, mortar, mortar, {}, 2);
  const double chi = specimens::dcb_root_rotation_chi(hom.E1, hom.E2, hom.G12);
  const double h = rows * arch.row_pitch() - 0.5 * arch.bed_thickness;
  const double L = a_over_h * h + 12 * h;  // a ligament of 12 h: the far end is at rest
  const DcbSolve s1 = solve_dcb(arch, L, h, a_over_h * h);
  const DcbSolve s2 = solve_dcb(arch, L, h, s1.a + arch.period());
  const double da = s2.a - s1.a;
  const double G_energy = -(s2.U - s1.U) / (kB * da);
  const double P = kDelta / (0.5 * (kDelta / s1.P + kDelta / s2.P));
  const double lever = s1.a + 0.5 * da - s1.load_line;
  return {G_energy / specimens::dcb_beam_G(P, lever + chi * h, hom.E1, kB, h),
          G_energy / specimens::dcb_beam_G(P, lever, hom.E1, kB, h)};
}

json dcb_case(int rows, double a_over_h) {
  const auto arch = rigid();
  const double h = rows * arch.row_pitch() - 0.5 * arch.bed_thickness;
  return json{{"material",
               {{"name", "m"},
                {"brick", {{"length", arch.brick_length}, {"thickness", arch.brick_thickness}}},
                {"mortar", {{"youngs_modulus", kE}, {"poisson_ratio", kNu}, {"bed_thickness", arch.bed_thickness}}},
                {"overlap", 0.5}}},
              {"specimen",
               {{"name", "d"},
                {"type", "dcb"},
                {"length", (a_over_h + 12) * h},
                {"arm_height", h},
                {"thickness", kB},
                {"a_over_h", a_over_h}}},
              {"loading", {{"opening", kDelta}}},
              {"solver", {{"type", "linear"}, {"gauss_points", 2}}}};
}

}  // namespace

// The homogenised moduli of this architecture: E1 = 606 GPa, E2 = 122 GPa, G12 = 33.1 GPa, so
// Williams's chi = 1.503 (a shear-dominated arm: E1 / G12 = 18). Measured G_energy / corrected beam
// theory (docs/verification.md, "DCB"):
//   arm rows      a/h = 5    a/h = 6.3
//      4          0.975      0.958
//      8          1.006      1.005
//     16          1.016      1.015
//     32          1.015      1.015
// The lattice converges as the rows double (the difference to 32 rows: 4 %, 1 %, 0.03 %) to a DCB whose
// effective root-rotation length is 1.55 h, 3 % longer than Williams's approximate chi (fitted to
// analyses of orthotropic beams, not exact): 1.5 % in G at these a/h. Asserted: corrected beam theory
// within 3 % from 16 rows on, the sequence converging (4 rows farthest from 32, 16 rows within 0.5 %),
// and the correction is needed (beam theory without it is 35 % or more off).
TEST(Dcb, PinnedArmsApproachCorrectedBeamTheoryAsTheArmHoldsMoreRows) {
  for (double a_over_h : {5.0, 6.3}) {
    SCOPED_TRACE(a_over_h);
    const Ratios r4 = beam_ratios(4, a_over_h), r8 = beam_ratios(8, a_over_h), r16 = beam_ratios(16, a_over_h),
                 r32 = beam_ratios(32, a_over_h);
    EXPECT_NEAR(r16.corrected, 1.0, 0.03);
    EXPECT_NEAR(r32.corrected, 1.0, 0.03);
    EXPECT_NEAR(r16.corrected, r32.corrected, 0.005);
    EXPECT_LT(std::abs(r8.corrected - r32.corrected), std::abs(r4.corrected - r32.corrected));
    EXPECT_GT(r32.plain, 1.35);
  }
}

// The compliance fit (a least-squares quadratic through C at a - da, a, a + da, a + 2 da) uses two crack
// lengths the energy route does not. Measured G_compliance_fit / G_energy (docs/verification.md, DCB):
// 0.95 .. 0.97 at 4 rows, 0.99 at 8, 0.997 .. 0.998 at 16, 0.999 .. 1.000 at 32: the fit's three periods
// are 3 h at 4 rows and a tenth of that at 32, over which G changes. Asserted at 12 rows and a
// non-round a/h: within 1 % of the energy route and within 3 % of corrected beam theory (the tolerance
// of the test above).
TEST(Dcb, ComplianceFitAgreesWithEnergyRouteAndCorrectedBeamTheory) {
  const auto r = studies::run_case(dcb_case(12, 6.3), core::Exec{}, false);
  const double Ge = r.summary["G_energy"], Gf = r.summary["G_compliance_fit"], Gb = r.summary["G_beam"];
  ASSERT_EQ(r.solves[0].values.size(), 4u);
  EXPECT_NEAR(Gf / Ge, 1.0, 0.01);
  EXPECT_NEAR(Gf / Gb, 1.0, 0.03);
  EXPECT_NEAR(r.summary["root_rotation_chi"].get<double>(), 1.503, 1e-3);
}

// A crack that leaves no room for one more period ahead still gets the energy and compliance routes;
// the fit is left out (NaN in the summary table) and solver_stats says why.
TEST(Dcb, ComplianceFitNeedsRoomForFourCrackLengths) {
  auto p = dcb_case(4, 6.0);
  const double h = p["specimen"]["arm_height"];
  // the cut a1 lies within a quarter brick of the requested a: room for a1 + da and two periods of
  // ligament, not for a1 + 2 da
  p["specimen"]["length"] = 6.0 * h + 3.5 * rigid().period();
  const auto r = studies::run_case(p, core::Exec{}, false);
  EXPECT_GT(r.summary["G_energy"].get<double>(), 0.0);
  EXPECT_FALSE(r.summary.contains("G_compliance_fit"));
  EXPECT_EQ(r.solves[0].values.size(), 2u);
  EXPECT_NE(r.solver_stats["compliance_fit"].get<std::string>().find("longer"), std::string::npos);
}

// The pins stay well posed wherever the specimen can be built: the fewest rows (2), odd rows, small and
// large overlaps (a sliver of a brick at the left end of every other row), elastic bricks, the shortest
// crack (one interface) and the longest. Each solves (a mechanism throws), the pins are whole bricks on
// one vertical line, the anchor carries nothing (the equilibrium of the whole specimen; round-off
// 1e-12 of P measured), and 2 U = P Delta (P the work conjugate of the opening).
TEST(Dcb, PinsAreWellPosedAcrossTheAllowedRange) {
  struct Case {
    int rows;
    double overlap;
    int segments;
    double crack;  ///< in brick periods
  };
  for (const Case& k : {Case{2, 0.5, 1, 3.0}, Case{3, 0.5, 1, 0.3}, Case{9, 0.1, 1, 6.3}, Case{8, 0.9, 1, 5.0},
                        Case{5, 0.5, 3, 4.0}, Case{4, 0.5, 1, 14.0}}) {
    SCOPED_TRACE(::testing::Message() << k.rows << " rows, overlap " << k.overlap << ", " << k.segments << " segments");
    auto arch = rigid(k.overlap);
    arch.segments = k.segments;
    const double h = k.rows * arch.row_pitch() - 0.5 * arch.bed_thickness;
    const double L = 16 * arch.period(), a = k.crack * arch.period();
    const auto brick = k.segments > 1 ? bm::BrickElasticity::from_moduli(70e9, 0.25, true) : bm::BrickElasticity{};
    const DcbSolve s = solve_dcb(arch, L, h, a, brick);
    EXPECT_GT(s.P, 0.0);
    EXPECT_EQ(s.pin_x_bottom, s.pin_x_top);
    EXPECT_EQ(s.load_line, s.pin_x_bottom);
    EXPECT_GE(s.pin_length_bottom, arch.brick_length * (1 - 1e-9));
    EXPECT_GE(s.pin_length_top, arch.brick_length * (1 - 1e-9));
    EXPECT_LT(std::abs(s.anchor_u), 1e-9 * s.P);
    EXPECT_LT(std::abs(s.anchor_v), 1e-9 * s.P);
    EXPECT_NEAR(2 * s.U, s.P * kDelta, 1e-9 * s.P * kDelta);
  }
}

TEST(Dcb, BadParametersAreClearErrors) {
  const bm::Architecture arch = rigid();
  specimens::DcbParameters p;
  p.length = 200e-6;
  p.arm_height = 0.5e-6;  // less than two rows
  p.crack_length = 50e-6;
  EXPECT_FALSE(specimens::check_dcb(arch, p).empty());
  EXPECT_THROW(specimens::build_dcb(arch, p), std::invalid_argument);
  p.arm_height = 10e-6;
  p.crack_length = 199e-6;  // a crack longer than the specimen allows
  ASSERT_EQ(specimens::check_dcb(arch, p).size(), 1u);
  EXPECT_EQ(specimens::check_dcb(arch, p)[0].field, "crack_length");
  p.crack_length = 50e-6;
  EXPECT_TRUE(specimens::check_dcb(arch, p).empty());
  p.arm_height = 1.4e6;  // a unit slip: 10^12 rows, beyond an int (found by the fuzzer)
  ASSERT_EQ(specimens::check_dcb(arch, p).size(), 1u);
  EXPECT_EQ(specimens::check_dcb(arch, p)[0].field, "arm_height");
  EXPECT_THROW(specimens::build_dcb(arch, p), std::invalid_argument);
}
