// The case-size estimate of validation (studies/analysis/case_size.hpp) against the particles of the lattices and
// grids the builders make, and the refusal of a case that cannot fit in memory.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/case_size.hpp"
#include "analysis/fracture.hpp"
#include "specimens/dcb.hpp"
#include "specimens/pd_standard.hpp"
#include "specimens/standard.hpp"

using namespace toughness;
using namespace toughness::studies;
namespace sp = toughness::specimens;
namespace bm = toughness::brick_mortar;

namespace {

bm::Architecture nacre(int segments = 1) {
  bm::Architecture a;
  a.brick_length = 5e-6;
  a.brick_thickness = 0.5e-6;
  a.bed_thickness = a.head_thickness = 25e-9;
  a.segments = segments;
  a.decay_length = 1e-6;
  return a;
}

/// Particles the builder makes for case c.
double built(const BrickCase& c) {
  if (const DcbSpec* d = c.dcb())
    return static_cast<double>(sp::build_dcb(c.arch, d->parameters).base.lattice.particles.size());
  return static_cast<double>(sp::build_standard(c.arch, c.standard()->parameters).base.lattice.particles.size());
}

}  // namespace

TEST(CaseSize, BrickEstimateIsTheBuiltLatticeWithinItsEdgeBricks) {
  // the estimate is area / (period x row pitch): the builder adds a partial brick per row end and cuts
  // corner slivers of an oriented outline, so 20 periods across allow about 1/20 either way
  for (int segments : {1, 5, bm::kAutoSegments})
    for (const char* type : {"sent", "senb", "ct", "centre_crack", "kfield", "dcb"})
      for (double angle : {0.0, 0.3, M_PI / 2}) {
        if (std::string(type) == "dcb" && (angle != 0.0 || segments != 1)) continue;  // pins need whole bricks
        BrickCase c;
        c.arch = nacre(segments);
        if (std::string(type) == "dcb") {
          c.specimen = DcbSpec{{400e-6, 10e-6, 1.0, 100e-6}};
        } else {
          StandardSpec st;
          sp::parse_standard_type(type, st.parameters.type);
          st.parameters.width = 100e-6;
          st.parameters.height = std::string(type) == "senb" ? 0.0 : 60e-6;  // SE(B): the default S + W / 2
          st.parameters.crack_length = 30e-6;
          st.parameters.orientation = angle;
          c.specimen = st;
        }
        const CaseSize s = brick_case_size(c);
        const double n = built(c);
        EXPECT_NEAR(s.particles / n, 1.0, 0.08) << type << " angle " << angle << " segments " << segments;
        EXPECT_DOUBLE_EQ(s.bytes, s.particles * kBytesPerBrickParticle);
        EXPECT_EQ(s.unit, segments == 1 ? "bricks" : "segments");
      }
}

TEST(CaseSize, PdEstimateIsTheBuiltGrid) {
  for (const char* type : {"sent", "senb", "ct", "centre_crack", "kfield"})
    for (double dx : {1e-6, 1.3e-6}) {
      sp::StandardParameters p;
      sp::parse_standard_type(type, p.type);
      p.width = 60e-6;
      p.height = std::string(type) == "senb" ? 0.0 : 120e-6;
      p.crack_length = 20e-6;
      sp::PdGridOptions g;
      g.dx = dx;
      const double n = static_cast<double>(sp::build_pd_standard(p, g).model.size());
      EXPECT_NEAR(pd_case_size(p, g).particles / n, 1.0, 1e-9) << type << " dx " << dx;
    }
}

TEST(CaseSize, ACaseBeyondTheMachinesMemoryIsRefusedNamingTheWidth) {
  const auto sent = [](double width) {
    auto j = nlohmann::json::parse(R"({
      "material": {"name": "m", "brick": {"length": 5e-6, "thickness": 0.5e-6},
                   "mortar": {"youngs_modulus": 4e9, "poisson_ratio": 0.35, "bed_thickness": 25e-9,
                              "head_thickness": 25e-9}, "overlap": 0.5},
      "specimen": {"name": "s", "type": "sent", "height": 100e-6, "a_over_w": 0.3, "thickness": 1.0},
      "loading": {"opening": 1e-8}, "solver": {"type": "linear", "gauss_points": 2}})");
    j["specimen"]["width"] = width;
    return j;
  };
  CaseSize size;
  EXPECT_TRUE(check_case(sent(200e-6), &size).empty());
  EXPECT_GT(size.particles, 7000.0);
  // 200 mm meant as 200 um: 7.6e6 bricks of 12 kB is 90 GB, beyond any machine this runs on in CI
  ASSERT_GT(physical_memory(), 0.0);
  const double width = 2.0 * physical_memory() / kBytesPerBrickParticle * 5.025e-6 * 0.525e-6 / 100e-6;
  const auto problems = check_case(sent(width));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].case_pointer, "/specimen/width");
  EXPECT_NE(problems[0].found.find("this machine has"), std::string::npos) << problems[0].found;
  EXPECT_FALSE(size_problem({3e9, 1.0, "bricks"}).empty());  // beyond 32-bit particle indices
}
