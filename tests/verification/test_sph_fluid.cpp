// The lecture's SPH fluid: the pressure and viscosity kernels, and a resting column under gravity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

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

namespace {

/// The velocity profile of a channel flow: mean vx of the fluid particles in each layer of spacing dx
/// across the gap [0, H], and the particles' layer heights.
std::vector<double> layer_means(const Fluid& f, double dx, int layers) {
  std::vector<double> sum(static_cast<std::size_t>(layers), 0.0), count(static_cast<std::size_t>(layers), 0.0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f.wall[i]) continue;
    const auto k = static_cast<std::size_t>(std::clamp(static_cast<int>(std::floor(f.z[i] / dx)), 0, layers - 1));
    sum[k] += f.vx[i];
    count[k] += 1.0;
  }
  for (std::size_t k = 0; k < sum.size(); ++k) sum[k] /= std::max(count[k], 1.0);
  return sum;
}

}  // namespace

// Plane Poiseuille flow: fluid between two walls of fixed particles (three layers each) a gap H = 16 dx
// apart, periodic along x and y (7 dx: three supports), driven from rest by a body force g along x. The
// steady profile is a parabola of curvature u'' = -g / nu (nu = 1e-3 m^2/s, g chosen for u_max = g H^2 /
// (8 nu) = 1 cm/s, sound speed 20 u_max); by t = 0.6 H^2 / nu the slowest transient has decayed below
// 1 % of u_max. The lecture's viscous force sets the curvature; the walls of fixed particles set where
// the flow stops, which with this boundary lies beyond their surface (measured: 0.54 dx, so the layer
// means exceed the parabola with no-slip at the surface by 17 % of u_max: the boundary, not the viscous
// term). So the check fits u = A - B (z - H/2)^2 to the layer means: B must be g / (2 nu) within 5 %
// (measured +2.8 %), the residual of the fit below 1 % of u_max (measured 0.4 %) (a parabola, not another shape), the
// no-slip plane within one spacing of the wall's surface, and the flow in the channel's plane.
TEST(SphFluid, PoiseuilleFlowReachesTheParabolicProfile) {
  const double dx = 1e-3, H = 16 * dx, L = 7 * dx, nu = 1e-3;
  FluidParameters p;
  p.h = 2.0 * dx;
  p.rho0 = 1000.0;
  p.mu = nu * p.rho0;
  p.gravity = {0.3125, 0.0, 0.0};
  const double umax = p.gravity[0] * H * H / (8.0 * nu);
  p.kappa = (20.0 * umax) * (20.0 * umax);
  p.period = {L, L, 0.0};
  Fluid f = fluid_block(dx, p, {0, 0, 0}, {L, L, H}, {0, 0, -3 * dx}, {L, L, H + 3 * dx}, true);
  const double dt = 2.5e-4, t_end = 0.6 * H * H / nu;
  run({}, f, p, dt, static_cast<std::size_t>(std::ceil(t_end / dt)));
  const std::vector<double> u = layer_means(f, dx, 16);
  // least squares of u = A - B s, s = (z - H/2)^2
  double n = 0, S = 0, S2 = 0, U = 0, US = 0;
  for (int k = 0; k < 16; ++k) {
    const double z = (k + 0.5) * dx, sk = (z - 0.5 * H) * (z - 0.5 * H), uk = u[static_cast<std::size_t>(k)];
    n += 1, S += sk, S2 += sk * sk, U += uk, US += uk * sk;
  }
  const double B = -(n * US - S * U) / (n * S2 - S * S), A = (U + B * S) / n;
  double residual = 0.0;
  for (int k = 0; k < 16; ++k) {
    const double z = (k + 0.5) * dx;
    residual = std::max(residual, std::abs(u[static_cast<std::size_t>(k)] - (A - B * (z - 0.5 * H) * (z - 0.5 * H))));
  }
  const double wall = 0.5 * H - std::sqrt(A / B);  // where the fitted profile stops: < 0 beyond the surface
  std::printf("curvature B / (g / 2 nu) = %.4f, fit residual %.2f %% of u_max, no-slip plane at z = %.2f dx\n",
              B / (p.gravity[0] / (2.0 * nu)), 100 * residual / umax, wall / dx);
  EXPECT_NEAR(B / (p.gravity[0] / (2.0 * nu)), 1.0, 0.05);
  EXPECT_LT(residual, 0.01 * umax);
  EXPECT_LT(std::abs(wall), dx);
  double vz = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i) vz = std::max(vz, std::abs(f.vz[i]));
  EXPECT_LT(vz, 0.01 * umax);
  FluidParameters narrow = p;
  narrow.period = {2.9 * p.h, L, 0.0};  // under three supports: images would be counted twice
  EXPECT_THROW(update_density({}, f, narrow), std::invalid_argument);
}
