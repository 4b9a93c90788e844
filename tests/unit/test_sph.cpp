// SPH kernels and the total-Lagrangian solid's discrete operators: each kernel integrates to one, the
// corrected gradient is exact for linear fields on irregular particles, an affine motion gives its
// deformation gradient at every particle (the patch test), the internal forces are the exact gradient of
// the strain energy, and they sum to zero (momentum).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sph/body.hpp"
#include "sph/kernel.hpp"
#include "sph/linear_stiffness.hpp"
#include "sph/solid.hpp"

using namespace toughness::sph;

namespace {

/// The integral of a radial kernel over its support by composite Simpson in r (the d-sphere's area).
template <class K>
double integral(const K& W) {
  const int n = 20000;
  const double R = W.support(), dr = R / n;
  double s = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double r = k * dr;
    const double area = W.dim == 3 ? 4.0 * kPi * r * r : 2.0 * kPi * r;
    s += (k == 0 || k == n ? 1.0 : (k % 2 ? 4.0 : 2.0)) * area * W.value(r);
  }
  return s * dr / 3.0;
}

/// A box of particles with each position moved by up to a quarter spacing: no lattice symmetry to help.
Body jittered_box(int dim, int nx, int ny, int nz, unsigned seed) {
  const double dx = 1e-3;
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> U(-0.25 * dx, 0.25 * dx);
  std::vector<double> x, y, z, v;
  for (int k = 0; k < (dim == 3 ? nz : 1); ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        x.push_back((i + 0.5) * dx + U(gen));
        y.push_back((j + 0.5) * dx + U(gen));
        z.push_back(dim == 3 ? (k + 0.5) * dx + U(gen) : 0.0);
        v.push_back(dim == 3 ? dx * dx * dx : dx * dx);
      }
  return build_body(dim, 1.3 * dx, x, y, z, v);
}

}  // namespace

TEST(SphKernel, EachKernelIntegratesToOneAndItsDerivativeIsTheSlope) {
  for (int dim : {2, 3}) {
    const WendlandC2 w{dim, 0.7};
    const Poly6 p{dim, 1.9};
    EXPECT_NEAR(integral(w), 1.0, 1e-10) << "Wendland C2, " << dim << "D";
    EXPECT_NEAR(integral(p), 1.0, 1e-10) << "poly6, " << dim << "D";
    for (double r : {0.05, 0.3, 0.9, 1.33, 1.71}) {
      const double e = 1e-6;
      EXPECT_NEAR(w.derivative(r), (w.value(r + e) - w.value(r - e)) / (2 * e), 1e-6 * std::abs(w.value(0)) / w.h);
      EXPECT_NEAR(p.derivative(r), (p.value(r + e) - p.value(r - e)) / (2 * e), 1e-6 * std::abs(p.value(0)) / p.h);
    }
    EXPECT_EQ(w.value(w.support()), 0.0);
    EXPECT_EQ(p.value(p.support() * (1 + 1e-16)), 0.0);
  }
}

TEST(SphBody, CorrectedGradientIsExactForLinearFieldsAtEveryParticle) {
  for (int dim : {2, 3}) {
    const Body b = dim == 2 ? jittered_box(2, 13, 9, 1, 1) : jittered_box(3, 7, 6, 5, 2);
    const double a[3] = {0.7, -1.9, dim == 3 ? 2.3 : 0.0};
    for (std::size_t i = 0; i < b.size(); ++i) {
      double g[3] = {0, 0, 0};
      for (auto k = b.row[i]; k < b.row[i + 1]; ++k) {
        const auto s = static_cast<std::size_t>(k);
        const auto j = static_cast<std::size_t>(b.neighbor[s]);
        const double dphi = a[0] * (b.x[j] - b.x[i]) + a[1] * (b.y[j] - b.y[i]) + a[2] * (b.z[j] - b.z[i]);
        const double w[3] = {b.wx[s], b.wy[s], b.wz[s]};
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) g[r] += b.volume[j] * dphi * b.L[i][static_cast<std::size_t>(3 * r + c)] * w[c];
      }
      for (int r = 0; r < dim; ++r) ASSERT_NEAR(g[r], a[r], 1e-11) << dim << "D particle " << i << " component " << r;
    }
  }
}

TEST(SphSolid, AffineMotionGivesItsDeformationGradientAndForcesBalance) {
  for (int dim : {2, 3}) {
    const Body b = dim == 2 ? jittered_box(2, 14, 10, 1, 3) : jittered_box(3, 8, 7, 6, 4);
    const double A[3][3] = {{0.01, 0.004, dim == 3 ? -0.002 : 0.0},
                            {-0.003, -0.006, dim == 3 ? 0.005 : 0.0},
                            {dim == 3 ? 0.001 : 0.0, dim == 3 ? 0.002 : 0.0, dim == 3 ? 0.008 : 0.0}};
    std::vector<double> ux(b.size()), uy(b.size()), uz(b.size());
    for (std::size_t i = 0; i < b.size(); ++i) {
      const double X[3] = {b.x[i], b.y[i], b.z[i]};
      ux[i] = A[0][0] * X[0] + A[0][1] * X[1] + A[0][2] * X[2];
      uy[i] = A[1][0] * X[0] + A[1][1] * X[1] + A[1][2] * X[2];
      uz[i] = A[2][0] * X[0] + A[2][1] * X[1] + A[2][2] * X[2];
    }
    const auto F = deformation_gradients({}, b, ux, uy, uz);
    for (std::size_t i = 0; i < b.size(); ++i)
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          ASSERT_NEAR(F[i][static_cast<std::size_t>(3 * r + c)], (r == c ? 1.0 : 0.0) + A[r][c], 1e-13)
              << dim << "D particle " << i;
    // pairwise antisymmetric forces: their sum is zero to round-off of the largest
    const SolidLaw law = SolidLaw::from_moduli(70e9, 0.3, SolidLaw::Kind::saint_venant_kirchhoff, dim);
    const Forces f = internal_forces({}, b, law, ux, uy, uz);
    double sum[3] = {0, 0, 0}, big = 0;
    for (std::size_t i = 0; i < b.size(); ++i) {
      sum[0] += f.fx[i], sum[1] += f.fy[i], sum[2] += f.fz[i];
      big = std::max({big, std::abs(f.fx[i]), std::abs(f.fy[i]), std::abs(f.fz[i])});
    }
    ASSERT_GT(big, 0.0);
    for (double s : sum) EXPECT_LE(std::abs(s), 1e-12 * big * static_cast<double>(b.size()));
    // the hourglass control costs nothing for an affine motion
    EXPECT_LE(f.hourglass_energy, 1e-20 * f.strain_energy) << f.hourglass_energy;
  }
}

TEST(SphSolid, InternalForcesAreTheNegativeGradientOfTheStrainEnergy) {
  for (const auto kind : {SolidLaw::Kind::linear, SolidLaw::Kind::saint_venant_kirchhoff}) {
    const Body b = jittered_box(3, 6, 5, 5, 5);
    SolidLaw law = SolidLaw::from_moduli(5e9, 0.25, kind, 3);
    law.hourglass = 0.3;  // its forces must be the gradient of its energy too
    std::mt19937 gen(6);
    std::uniform_real_distribution<double> U(-2e-6, 2e-6);
    std::vector<double> ux(b.size()), uy(b.size()), uz(b.size());
    for (std::size_t i = 0; i < b.size(); ++i) ux[i] = U(gen), uy[i] = U(gen), uz[i] = U(gen);
    const Forces f = internal_forces({}, b, law, ux, uy, uz);
    for (std::size_t i : {0ul, 37ul, 75ul, b.size() - 1}) {
      const double e = 1e-9;
      auto energy_at = [&](double d) {
        std::vector<double> v = uy;
        v[i] += d;
        return internal_forces({}, b, law, ux, v, uz).strain_energy;
      };
      const double fd = -(energy_at(e) - energy_at(-e)) / (2 * e);
      EXPECT_NEAR(f.fy[i], fd, 1e-5 * std::abs(f.fy[i]) + 1e-9) << "particle " << i;
    }
  }
}

// A displacement alternating in sign from particle to particle (the checkerboard) cancels out of every
// interior family's F (each neighbour's difference meets its mirror's): an interior zero-energy mode, so
// its elastic energy comes from the boundary rows alone and grows with the perimeter (x 2 from a 20 x 20
// to a 40 x 40 box). The control's energy grows with the area (x 4): it stiffens the mode everywhere.
// A smooth shear of the same amplitude keeps its elastic energy within 1 % under the control.
TEST(SphSolid, HourglassControlStiffensTheInteriorZeroEnergyMode) {
  double elastic[2], control[2], smooth_change = 0;
  for (int k = 0; k < 2; ++k) {
    const double side = (k == 0 ? 20 : 40) * 1e-3;
    const Body b = build_box(2, 1e-3, {0, 0, 0}, {side, side, 0}, 1.3, 1e-3);
    std::vector<double> zero(b.size(), 0.0), checker(b.size()), smooth(b.size());
    for (std::size_t i = 0; i < b.size(); ++i) {
      const long ix = std::lround(b.x[i] / 1e-3 - 0.5), iy = std::lround(b.y[i] / 1e-3 - 0.5);
      checker[i] = ((ix + iy) % 2 ? 1.0 : -1.0) * 1e-7;
      smooth[i] = 1e-7 * std::sin(2 * kPi * b.y[i] / side);
    }
    SolidLaw law = SolidLaw::from_moduli(70e9, 0.3, SolidLaw::Kind::linear, 2);
    const Forces f = internal_forces({}, b, law, checker, zero, zero);
    elastic[k] = f.strain_energy - f.hourglass_energy;
    control[k] = f.hourglass_energy;
    const Forces g = internal_forces({}, b, law, smooth, zero, zero);
    law.hourglass = 0.0;
    const Forces g0 = internal_forces({}, b, law, smooth, zero, zero);
    smooth_change = std::max(smooth_change, std::abs(g.strain_energy / g0.strain_energy - 1.0));
  }
  EXPECT_NEAR(elastic[1] / elastic[0], 2.0, 0.25) << "the checkerboard is not an interior zero-energy mode";
  EXPECT_NEAR(control[1] / control[0], 4.0, 0.4);
  EXPECT_LT(smooth_change, 0.01);
}

// The assembled stiffness against the force loops, which it shares no code with: for the linear law
// both energies are quadratic, so K u = -f(u) and u^T K u / 2 is the stored energy, to round-off (the
// sums run in different orders: 1e-10 of the largest force). Jittered 2D and 3D bodies, a family with
// the pairs across a cut removed, hourglass control on and off; K must also be symmetric.
TEST(SphStiffness, StiffnessTimesDisplacementIsMinusTheInternalForces) {
  for (const int dim : {2, 3}) {
    for (const bool cut : {false, true}) {
      for (const double gamma : {0.0, 0.25}) {
        Body b = jittered_box(dim, 9, 7, 5, 11);
        if (cut) {  // leave out the pairs that cross the plane y = 3.5 dx left of x = 4.5 dx
          std::vector<std::int64_t> row{0};
          std::vector<std::int32_t> nb;
          for (std::size_t i = 0; i < b.size(); ++i) {
            for (auto k = b.row[i]; k < b.row[i + 1]; ++k) {
              const auto j = static_cast<std::size_t>(b.neighbor[static_cast<std::size_t>(k)]);
              const double c = 3.5e-3;
              const bool across = (b.y[i] - c) * (b.y[j] - c) < 0.0 && 0.5 * (b.x[i] + b.x[j]) < 4.5e-3;
              if (!across) nb.push_back(static_cast<std::int32_t>(j));
            }
            row.push_back(static_cast<std::int64_t>(nb.size()));
          }
          ASSERT_LT(nb.size(), b.neighbor.size());
          b = build_body(dim, b.h, b.x, b.y, b.z, b.volume, row, nb);
        }
        SolidLaw law =
            SolidLaw::from_moduli(5e9, 0.3, SolidLaw::Kind::linear, dim, cut ? Plane::stress : Plane::strain);
        law.hourglass = gamma;
        const Eigen::SparseMatrix<double> K = solid_stiffness(b, law);
        ASSERT_EQ(K.rows(), static_cast<Eigen::Index>(dim * b.size()));
        EXPECT_LT((K - Eigen::SparseMatrix<double>(K.transpose())).norm(), 1e-12 * K.norm());
        std::mt19937 gen(3);
        std::uniform_real_distribution<double> U(-1e-6, 1e-6);
        std::vector<double> ux(b.size()), uy(b.size()), uz(b.size(), 0.0);
        Eigen::VectorXd q(K.rows());
        for (std::size_t i = 0; i < b.size(); ++i) {
          ux[i] = U(gen), uy[i] = U(gen);
          if (dim == 3) uz[i] = U(gen);
          q[static_cast<Eigen::Index>(dim * i)] = ux[i];
          q[static_cast<Eigen::Index>(dim * i + 1)] = uy[i];
          if (dim == 3) q[static_cast<Eigen::Index>(dim * i + 2)] = uz[i];
        }
        const Forces f = internal_forces({}, b, law, ux, uy, uz);
        const Eigen::VectorXd Kq = K * q;
        double fmax = 0.0, worst = 0.0;
        for (std::size_t i = 0; i < b.size(); ++i) {
          const double fi[3] = {f.fx[i], f.fy[i], f.fz[i]};
          for (int c = 0; c < dim; ++c) {
            fmax = std::max(fmax, std::abs(fi[c]));
            worst = std::max(worst, std::abs(Kq[static_cast<Eigen::Index>(dim * i + c)] + fi[c]));
          }
        }
        EXPECT_LT(worst, 1e-10 * fmax) << dim << "D, cut " << cut << ", gamma " << gamma;
        EXPECT_NEAR(0.5 * q.dot(Kq), f.strain_energy, 1e-10 * f.strain_energy);
      }
    }
  }
}

TEST(SphBody, GivenFamiliesMustBeSymmetricSortedAndInRange) {
  const Body b = jittered_box(2, 5, 5, 1, 2);
  auto rebuild = [&](std::vector<std::int64_t> row, std::vector<std::int32_t> nb) {
    return build_body(2, b.h, b.x, b.y, b.z, b.volume, std::move(row), std::move(nb));
  };
  EXPECT_NO_THROW(rebuild(b.row, b.neighbor));
  auto nb = b.neighbor;
  nb[0] = static_cast<std::int32_t>(b.size());  // out of range
  EXPECT_THROW(rebuild(b.row, nb), std::invalid_argument);
  // drop one pair from one side only
  std::vector<std::int64_t> row{0};
  std::vector<std::int32_t> one;
  for (std::size_t i = 0; i < b.size(); ++i) {
    for (auto k = b.row[i]; k < b.row[i + 1]; ++k)
      if (!(i == 0 && k == b.row[0])) one.push_back(b.neighbor[static_cast<std::size_t>(k)]);
    row.push_back(static_cast<std::int64_t>(one.size()));
  }
  EXPECT_THROW(rebuild(row, one), std::invalid_argument);
  EXPECT_THROW(rebuild({0}, {}), std::invalid_argument);  // offsets that do not match the particles
}
