// Patch tests of the rigid-brick interface kinematics: rigid motions, finite-difference gradient and
// Hessian, Gauss integration exactness.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "brick_mortar/assembly.hpp"
#include "brick_mortar/lattice.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"

using namespace toughness;
using namespace toughness::brick_mortar;

namespace {

Architecture arch() { return {5e-6, 0.5e-6, 50e-9, 40e-9, 0.4}; }

BrickLattice small_lattice() {
  BrickLattice lat = build_running_bond(arch(), 6.1 * arch().period(), 4 * arch().row_pitch());
  cut_bed_joint_crack(lat, 1, 2.0 * arch().period());  // removed interfaces must stay out of the sums
  return lat;
}

MortarLaws<LinearElasticMortar> laws() {
  return {LinearElasticMortar::from_moduli(4e9, 0.3, 50e-9), LinearElasticMortar::from_moduli(4e9, 0.3, 40e-9)};
}

std::vector<double> random_state(std::size_t n_bricks, unsigned seed, double scale_u, double scale_theta,
                                 double theta0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<double> q(3 * n_bricks);
  for (std::size_t i = 0; i < n_bricks; ++i) {
    q[3 * i] = scale_u * U(rng);
    q[3 * i + 1] = scale_u * U(rng);
    q[3 * i + 2] = theta0 + scale_theta * U(rng);
  }
  return q;
}

}  // namespace

TEST(InterfaceKernel, LatticeHasExpectedConnectivity) {
  const BrickLattice lat = build_running_bond(arch(), 6.1 * arch().period(), 4 * arch().row_pitch());
  EXPECT_EQ(lat.rows, 4);
  // every interior brick of a running bond has 2 head joints and 4 bed joints
  std::vector<int> degree(lat.particles.size(), 0);
  for (std::size_t k = 0; k < lat.interfaces.size(); ++k) ++degree[lat.interfaces.a[k]], ++degree[lat.interfaces.b[k]];
  int six = 0;
  for (std::size_t i = 0; i < lat.particles.size(); ++i) {
    const bool interior_row = lat.particles.row[i] > 0 && lat.particles.row[i] < lat.rows - 1;
    const bool interior_x = lat.particles.cx[i] > arch().period() && lat.particles.cx[i] < 5 * arch().period();
    if (interior_row && interior_x) {
      EXPECT_EQ(degree[i], 6) << "brick " << i;
      ++six;
    }
  }
  EXPECT_GT(six, 4);
}

TEST(InterfaceKernel, RigidMotionsGiveZeroEnergyAndForce) {
  const BrickLattice lat = small_lattice();
  const BrickSystem<LinearElasticMortar> sys(lat, laws(), 2, 1.0);
  const auto& b = lat.particles;
  // a finite rotation of 0.3 rad about an arbitrary point plus a translation
  const double th = 0.3, c = std::cos(th), s = std::sin(th), x0 = 7e-6, y0 = -3e-6, tx = 2e-6, ty = -1e-6;
  std::vector<double> q(sys.num_dofs());
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double dx = b.cx[i] - x0, dy = b.cy[i] - y0;
    q[3 * i] = x0 + c * dx - s * dy + tx - b.cx[i];
    q[3 * i + 1] = y0 + s * dx + c * dy + ty - b.cy[i];
    q[3 * i + 2] = th;
  }
  // scale: the energy and forces of a deformation of comparable size
  const auto qd = random_state(b.size(), 7, 1e-8, 1e-3, 0.0);
  std::vector<double> gd(sys.num_dofs()), g(sys.num_dofs());
  const double Ed = sys.gradient(qd.data(), gd.data());
  const double E = sys.gradient(q.data(), g.data());
  double gmax = 0.0, gdmax = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i)
    gmax = std::max(gmax, std::abs(g[i])), gdmax = std::max(gdmax, std::abs(gd[i]));
  EXPECT_LT(std::abs(E), 1e-12 * Ed);
  EXPECT_LT(gmax, 1e-9 * gdmax);
}

TEST(InterfaceKernel, GradientMatchesFiniteDifferenceOfEnergy) {
  const BrickLattice lat = small_lattice();
  const BrickSystem<LinearElasticMortar> sys(lat, laws(), 3, 1.0);
  // finite rotations so the nonlinear kinematics is exercised
  auto q = random_state(lat.particles.size(), 11, 2e-8, 5e-3, 0.2);
  std::vector<double> g(sys.num_dofs());
  sys.gradient(q.data(), g.data());
  for (std::size_t d = 0; d < sys.num_dofs(); d += 5) {
    const double h = (d % 3 == 2) ? 1e-6 : 1e-12;
    auto qp = q, qm = q;
    qp[d] += h;
    qm[d] -= h;
    const double fd = (sys.energy(qp.data()) - sys.energy(qm.data())) / (2 * h);
    EXPECT_NEAR(g[d], fd, 1e-6 * std::abs(g[d]) + 1e-9 * std::abs(fd) + 1e-3) << "dof " << d;
  }
}

TEST(InterfaceKernel, HessianMatchesFiniteDifferenceOfGradient) {
  const BrickLattice lat = small_lattice();
  const BrickSystem<LinearElasticMortar> sys(lat, laws(), 2, 1.0);
  auto q = random_state(lat.particles.size(), 3, 2e-8, 5e-3, -0.4);
  const Eigen::SparseMatrix<double> H = sys.hessian(q.data());
  const Eigen::MatrixXd Hd(H);
  EXPECT_LT((Hd - Hd.transpose()).norm(), 1e-12 * Hd.norm());
  std::vector<double> gp(sys.num_dofs()), gm(sys.num_dofs());
  for (std::size_t d = 0; d < sys.num_dofs(); d += 4) {
    const double h = (d % 3 == 2) ? 1e-7 : 1e-13;
    auto qp = q, qm = q;
    qp[d] += h;
    qm[d] -= h;
    sys.gradient(qp.data(), gp.data());
    sys.gradient(qm.data(), gm.data());
    const double colnorm = Hd.col(static_cast<Eigen::Index>(d)).norm();
    for (std::size_t r = 0; r < sys.num_dofs(); ++r) {
      const double fd = (gp[r] - gm[r]) / (2 * h);
      ASSERT_NEAR(Hd(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(d)), fd, 1e-5 * colnorm)
          << "row " << r << " col " << d;
    }
  }
}

TEST(InterfaceKernel, TwoGaussPointsIntegrateTheLinearLawExactly) {
  const BrickLattice lat = small_lattice();
  const auto q = random_state(lat.particles.size(), 5, 2e-8, 5e-3, 0.1);
  const double e2 = BrickSystem<LinearElasticMortar>(lat, laws(), 2, 1.0).energy(q.data());
  const double e5 = BrickSystem<LinearElasticMortar>(lat, laws(), 5, 1.0).energy(q.data());
  const double e1 = BrickSystem<LinearElasticMortar>(lat, laws(), 1, 1.0).energy(q.data());
  EXPECT_NEAR(e2, e5, 1e-12 * e5);
  EXPECT_GT(std::abs(e1 - e5), 1e-6 * e5);  // one point misses the relative rotation term
}

TEST(InterfaceKernel, UnsupportedGaussOrderIsAnError) {
  EXPECT_THROW(BrickSystem<LinearElasticMortar>(small_lattice(), laws(), 6, 1.0), std::invalid_argument);
}
