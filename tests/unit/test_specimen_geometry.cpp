// The standard specimens' geometry (specimens/geometry.hpp) and its two discretisations: every type's
// supports lie in its outline; a shaped outline (the DC(T)'s disk) trims both the brick lattice and the
// peridynamic grid to it; contacts symmetric about the crack plane stay symmetric on the grid.
#include <gtest/gtest.h>

#include <cmath>

#include "specimens/pd_standard.hpp"
#include "specimens/standard.hpp"

using namespace toughness::specimens;

namespace {

StandardParameters parameters(StandardType t) {
  StandardParameters p;
  p.type = t;
  p.width = 60e-6;
  p.height = standard_type_info(t).height_required ? 120e-6 : 0.0;  // bend beams: the default length
  p.crack_length = 0.4 * p.width;
  return p;
}

toughness::brick_mortar::Architecture nacre() { return {5e-6, 0.5e-6, 25e-9, 25e-9, 0.5, 1}; }

}  // namespace

// Every contact point and every crack tip lies in the outline (inside its shape where it has one), the
// crack's measured length is the parameter, and the tip leaves a ligament.
TEST(SpecimenGeometry, EveryTypeHasItsSupportsInItsOutline) {
  for (const auto& info : standard_types()) {
    SCOPED_TRACE(info.name);
    const StandardParameters p = parameters(info.type);
    const SpecimenGeometry g = info.geometry(p);
    const Outline& o = g.outline;
    EXPECT_FALSE(g.bands.empty() && g.contacts.empty());
    for (const Contact& c : g.contacts) {
      const auto [x, y] = contact_point(c, o);
      EXPECT_GE(x, 0.0) << c.name;
      EXPECT_LE(x, o.width) << c.name;
      EXPECT_GE(y, 0.0) << c.name;
      EXPECT_LE(y, o.height) << c.name;
      if (o.inside) EXPECT_TRUE(o.inside(x, y - o.crack_y)) << c.name;
    }
    if (o.inside) EXPECT_TRUE(o.inside(o.cut_to, 0.0));
    EXPECT_GT(ligament(o), 0.0);
    EXPECT_NEAR(o.measured_length(o.cut_from, o.cut_to),
                info.type == StandardType::kfield ? kfield_crack_length(p) : p.crack_length, 1e-18);
  }
}

// The DC(T) grid keeps the points of the disk, D = 1.35 W: their count is pi/4 of the bounding square's
// to within the cells the rim cuts (a perimeter's worth, pi D / dx); no point lies outside. Its pins are
// columns mirror images of each other about the crack line, with their hinges at the same distance.
TEST(SpecimenGeometry, DiskCompactTensionGridIsTheDisk) {
  StandardParameters p = parameters(StandardType::dct);
  PdGridOptions g;
  g.dim = toughness::peridynamics::Dimension::plane_strain;
  g.dx = 1e-6;
  const PdStandardSpecimen s = build_pd_standard(p, g);
  const double D = 1.35 * p.width, R = 0.5 * D, n = D / g.dx;
  EXPECT_NEAR(static_cast<double>(s.model.size()), 0.25 * M_PI * n * n, M_PI * n);
  EXPECT_NEAR(pd_standard_points(p, g.dx), static_cast<double>(s.model.size()), M_PI * n);
  for (std::size_t i = 0; i < s.model.size(); ++i)
    ASSERT_LE(std::hypot(s.model.x[i] - R, s.model.y[i] - s.outline.crack_y), R);
  EXPECT_NEAR(s.crack_length, p.crack_length, 1e-12);
  const auto &lower = s.set("lower_pin"), &upper = s.set("upper_pin");
  ASSERT_EQ(lower.size(), upper.size());
  ASSERT_EQ(s.hinges.size(), 2u);
  auto y = [&](int i) { return s.model.y[static_cast<std::size_t>(i)]; };
  EXPECT_NEAR(s.outline.crack_y - y(s.hinges[0]), y(s.hinges[1]) - s.outline.crack_y, 1e-12);
  EXPECT_NEAR(s.model.x[static_cast<std::size_t>(lower[0])], (std::floor(0.35 * p.width / g.dx) + 0.5) * g.dx, 1e-12);
}

// The DC(T) brick lattice: every particle's centre lies in the disk, and the lattice fills it (area of
// the particles against pi D^2 / 4, less the bricks the rim cuts: within a brick's length around it).
TEST(SpecimenGeometry, DiskCompactTensionLatticeIsTheDisk) {
  for (double angle : {0.0, 0.5}) {
    SCOPED_TRACE(angle);
    StandardParameters p = parameters(StandardType::dct);
    p.orientation = angle;
    const StandardSpecimen s = build_standard(nacre(), p);
    const auto& B = s.base.lattice.particles;
    const double R = 0.675 * p.width;
    double area = 0.0;
    for (std::size_t i = 0; i < B.size(); ++i) {
      EXPECT_LE(std::hypot(B.cx[i] - R, B.cy[i] - s.outline.crack_y), R);
      area += B.length[i] * B.thickness[i];
    }
    const double brick = nacre().brick_length;
    EXPECT_GT(area, M_PI * (R - brick) * (R - brick));
    EXPECT_LT(area, M_PI * R * R);
    EXPECT_NEAR(s.base.crack_length, p.crack_length, 2.0 * brick);
    EXPECT_EQ(s.set("lower_pin").size(), 1u);
  }
}
