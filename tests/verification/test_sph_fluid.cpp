// The lecture's SPH fluid: the pressure and viscosity kernels, and a resting column under gravity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sph/fluid.hpp"
#include "sph/kernel.hpp"

using namespace toughness::sph;

TEST(SphFluidKernels, SpikyIntegratesToOneAndTheViscosityLaplacianIsTheLecturesKernels) {
  for (int dim : {2, 3}) {
    const Spiky S{dim, 1.7};
    const int n = 20000;
    double s = 0.0;
    for (int k = 0; k <= n; ++k) {
      const double r = k * S.h / n, area = dim == 3 ? 4.0 * kPi * r * r : 2.0 * kPi * r;
      s += (k == 0 || k == n ? 1.0 : (k % 2 ? 4.0 : 2.0)) * area * S.value(r);
    }
    EXPECT_NEAR(s * S.h / n / 3.0, 1.0, 1e-10) << dim << "D";
  }
  // lap W = W'' + 2 W'/r of the lecture's W_mu, by central differences
  const Viscosity3 V{0.9};
  for (double r : {0.1, 0.35, 0.6, 0.85}) {
    const double e = 1e-4;
    const double d1 = (V.value(r + e) - V.value(r - e)) / (2 * e);
    const double d2 = (V.value(r + e) - 2 * V.value(r) + V.value(r - e)) / (e * e);
    EXPECT_NEAR(d2 + 2 * d1 / r, V.laplacian(r), 1e-5 * V.laplacian(0.0)) << "r = " << r;
  }
}

// A column of 6 x 6 x 12 fluid particles in a box of wall particles three layers thick, released at rest
// under gravity, viscosity damping it: it comes to rest (every speed below 1e-3 of the sound speed) with
// the pressure growing with depth as rho g: the slope of p against depth, fitted over the particles at
// least two spacings from the walls and four below the surface, within 5 % of rho0 g (the weakly
// compressible density is about 1 % above rho0 at the bottom; the rest is the kernel's truncation near
// the walls and the surface).
TEST(SphFluid, AColumnAtRestIsHydrostatic) {
  const double dx = 1e-3, H = 12 * dx, g = 9.81;
  FluidParameters p;
  p.h = 2.0 * dx;
  const double c = 10 * std::sqrt(g * H);
  p.kappa = c * c;
  p.mu = 0.5;
  Fluid f =
      fluid_block(dx, p, {0, 0, 0}, {6 * dx, 6 * dx, H}, {-3 * dx, -3 * dx, -3 * dx}, {9 * dx, 9 * dx, H + 4 * dx});
  const double dt = 0.2 * p.h / c;
  run({toughness::core::Backend::host, 2}, f, p, dt, 3000);
  double sx = 0, sy = 0, sxx = 0, sxy = 0, vmax = 0;
  int n = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f.wall[i]) continue;
    vmax = std::max({vmax, std::abs(f.vx[i]), std::abs(f.vy[i]), std::abs(f.vz[i])});
    if (f.x[i] < 2 * dx || f.x[i] > 4 * dx || f.y[i] < 2 * dx || f.y[i] > 4 * dx || f.z[i] < 3 * dx ||
        f.z[i] > H - 4 * dx)
      continue;
    const double depth = H - f.z[i];
    sx += depth, sy += f.pressure[i], sxx += depth * depth, sxy += depth * f.pressure[i], ++n;
  }
  ASSERT_GE(n, 10);
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  EXPECT_LT(vmax, 1e-3 * c) << "the column is not at rest";
  EXPECT_NEAR(slope / (p.rho0 * g), 1.0, 0.05) << "dp/d(depth) = " << slope << " Pa/m";
}
