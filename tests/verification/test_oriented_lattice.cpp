// Running bond at an angle to the specimen: geometry consistency of the clipped lattice, rigid-motion
// patch test, and the energy of an affine strain against the periodic cell's stiffness.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "brick_mortar/assembly.hpp"
#include "brick_mortar/homogenize.hpp"
#include "brick_mortar/lattice.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"

using namespace toughness;
using namespace toughness::brick_mortar;

namespace {
const Architecture kArch{5e-6, 0.5e-6, 25e-9, 25e-9, 0.5};
const LinearElasticMortar kLaw = LinearElasticMortar::from_moduli(4e9, 0.35, 25e-9);
}  // namespace

TEST(OrientedLattice, JointsSitBetweenTheirBricksAtEveryAngle) {
  for (double deg : {0.0, 17.0, 45.0, 90.0, 135.0}) {
    const double a = deg * std::acos(-1.0) / 180.0;
    const BrickLattice lat = build_oriented_running_bond(kArch, 40e-6, 25e-6, a);
    ASSERT_GT(lat.particles.size(), 100u);
    for (std::size_t i = 0; i < lat.particles.size(); ++i) {
      EXPECT_GE(lat.particles.cx[i], 0.0);
      EXPECT_LE(lat.particles.cx[i], 40e-6);
      EXPECT_GE(lat.particles.cy[i], 0.0);
      EXPECT_LE(lat.particles.cy[i], 25e-6);
    }
    const auto& F = lat.interfaces;
    for (std::size_t k = 0; k < F.size(); ++k) {
      // reference gap vector D0 = (c_b + r_b) - (c_a + r_a): the joint thickness along the normal
      const auto A = static_cast<std::size_t>(F.a[k]), B = static_cast<std::size_t>(F.b[k]);
      const double gx = lat.particles.cx[B] + F.rb0x[k] - lat.particles.cx[A] - F.ra0x[k];
      const double gy = lat.particles.cy[B] + F.rb0y[k] - lat.particles.cy[A] - F.ra0y[k];
      const double thick = F.kind[k] == JointKind::bed    ? kArch.bed_thickness
                           : F.kind[k] == JointKind::head ? kArch.head_thickness
                                                          : 0.0;
      EXPECT_NEAR(gx * F.nx[k] + gy * F.ny[k], thick, 1e-15) << deg << " deg, interface " << k;
      EXPECT_NEAR(gx * F.ny[k] - gy * F.nx[k], 0.0, 1e-15);
      EXPECT_NEAR(std::hypot(F.nx[k], F.ny[k]), 1.0, 1e-15);
    }
  }
  EXPECT_THROW(build_oriented_running_bond(kArch, 1e-7, 1e-7, 0.3), std::invalid_argument);  // leaves no bricks
}

TEST(OrientedLattice, RigidMotionCostsNoEnergy) {
  const BrickLattice lat = build_oriented_running_bond(kArch, 40e-6, 25e-6, 0.5);
  const BrickSystem<LinearElasticMortar> sys(lat, {kLaw, kLaw}, 2, 1.0);
  const double th = 0.2;
  std::vector<double> q(sys.num_dofs()), d(sys.num_dofs(), 0.0);
  for (std::size_t i = 0; i < sys.num_bricks(); ++i) {
    const double x = lat.particles.cx[i], y = lat.particles.cy[i];
    q[3 * i] = std::cos(th) * x - std::sin(th) * y - x + 1e-6;
    q[3 * i + 1] = std::sin(th) * x + std::cos(th) * y - y - 2e-6;
    q[3 * i + 2] = th;
    d[3 * i] = 1e-3 * x;  // a deformation for scale
  }
  EXPECT_LT(sys.energy(q.data()), 1e-12 * sys.energy(d.data()));
}

// Rigid bricks, symmetric overlap: uniaxial strain along the brick rows is carried affinely (exact in the
// periodic cell), so an affine field on the rotated lattice stores C11' e^2 / 2 per unit area, where C11'
// is the cell's stiffness along the rows. The clipped boundary bricks and cut joints differ from the
// cell: joints within about half a brick of the four edges are missing or cut, 4 (L/2)/W = 5 % at most for
// this 200 um square (measured: 2.2 % at 0 deg, 2.8 % at 30 and 60 deg). The deficit hardly depends on the
// angle, so the angles must also agree with each other within 1 %. A wrong normal or axis would change the
// energy several times over (the control: the same strain across the rows stores < 10 %).
TEST(OrientedLattice, AffineStrainAlongTheRowsStoresTheCellEnergy) {
  const double W = 200e-6, e = 1e-3;
  const auto cell = homogenize(kArch, kLaw, kLaw, {}, 2);
  double ratio0 = 1.0;
  for (double deg : {0.0, 30.0, 60.0}) {
    const double a = deg * std::acos(-1.0) / 180.0, c = std::cos(a), s = std::sin(a);
    const BrickLattice lat = build_oriented_running_bond(kArch, W, W, a);
    const BrickSystem<LinearElasticMortar> sys(lat, {kLaw, kLaw}, 2, 1.0);
    std::vector<double> q(sys.num_dofs(), 0.0);
    for (std::size_t i = 0; i < sys.num_bricks(); ++i) {
      const double x = lat.particles.cx[i] - 0.5 * W, y = lat.particles.cy[i] - 0.5 * W;
      const double xi = c * x + s * y;  // coordinate along the rows
      q[3 * i] = e * xi * c;
      q[3 * i + 1] = e * xi * s;
    }
    const double density = sys.energy(q.data()) / (W * W);
    std::printf("%4.0f deg: affine energy / cell energy along the rows = %.4f\n", deg,
                density / (0.5 * cell.stiffness(0, 0) * e * e));
    const double ratio = density / (0.5 * cell.stiffness(0, 0) * e * e);
    EXPECT_NEAR(ratio, 1.0, 0.05) << deg << " deg";
    if (deg == 0.0) ratio0 = ratio;
    EXPECT_NEAR(ratio / ratio0, 1.0, 0.01) << deg << " deg";
    // control: the same strain across the rows meets the far softer bed joints in series
    for (std::size_t i = 0; i < sys.num_bricks(); ++i) {
      const double x = lat.particles.cx[i] - 0.5 * W, y = lat.particles.cy[i] - 0.5 * W;
      const double eta = -s * x + c * y;
      q[3 * i] = -e * eta * s;
      q[3 * i + 1] = e * eta * c;
    }
    EXPECT_LT(sys.energy(q.data()) / (W * W), 0.1 * density);
  }
}
