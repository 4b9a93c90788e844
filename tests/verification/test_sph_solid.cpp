// The total-Lagrangian SPH solid in dynamics: the fundamental mode of a free bar travels at the bar wave
// speed sqrt(E/rho), and velocity Verlet conserves the energy with an error that falls as dt^2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sph/body.hpp"
#include "sph/solid.hpp"

using namespace toughness::sph;

namespace {

constexpr double kE = 70e9, kNu = 0.3, kRho = 2700.0;

/// A free plane-stress strip 100 x 4 spacings in its fundamental axial mode u = a cos(pi X / L).
struct Bar {
  double L = 0.1, dx = 1e-3;
  Body body = build_box(2, dx, {0, 0, 0}, {L, 4e-3, 0}, 1.3, 1e-3);
  SolidLaw law = SolidLaw::from_moduli(kE, kNu, SolidLaw::Kind::linear, 2, Plane::stress);
  SolidState start() const {
    SolidState s(body.size());
    for (std::size_t i = 0; i < body.size(); ++i) s.ux[i] = 1e-6 * std::cos(M_PI * body.x[i] / L);
    return s;
  }
};

}  // namespace

// The mode's amplitude q(t) (the projection of u_x on cos(pi X / L)) first crosses zero a quarter period
// T/4 = L/(2c) after release; c = sqrt(E/rho) for a bar in plane stress. Measured 0.9997 c here; over
// strips 4-20 spacings high, L/dx = 100 and 200 and h/dx = 1.3 and 1.6 it lies within 0.13 % of c, the
// largest departure (H/L = 0.2) being Love's lateral-inertia correction 1 - (pi nu)^2 H^2 / (24 L^2) =
// 0.9985. The tolerance, 0.2 %, is that correction's size at H/L = 0.2 plus the discretisation's 0.05 %.
TEST(SphSolidDynamics, FreeBarRingsAtTheBarWaveSpeed) {
  Bar bar;
  SolidState s = bar.start();
  const double c = std::sqrt(kE / kRho), dt = stable_time_step(bar.body, bar.law, kRho, 0.3);
  const auto steps = static_cast<std::size_t>(0.8 * bar.L / c / dt);
  std::vector<double> t, q;
  run_verlet({}, bar.body, bar.law, kRho, s, dt, steps, 1, {}, [&](double time, const SolidState& st) {
    double num = 0, den = 0;
    for (std::size_t i = 0; i < bar.body.size(); ++i) {
      const double m = std::cos(M_PI * bar.body.x[i] / bar.L);
      num += m * st.ux[i];
      den += m * m;
    }
    t.push_back(time);
    q.push_back(num / den);
  });
  std::size_t k = 1;
  while (k < q.size() && q[k] > 0) ++k;
  ASSERT_LT(k, q.size()) << "the mode did not cross zero within the run";
  const double crossing = t[k - 1] + (t[k] - t[k - 1]) * q[k - 1] / (q[k - 1] - q[k]);
  const double measured = bar.L / (2.0 * crossing);
  EXPECT_NEAR(measured / c, 1.0, 2e-3) << "measured " << measured << " m/s, sqrt(E/rho) = " << c;
}

// Velocity Verlet on the exact gradient of the discrete energy: the energy error stays bounded and halves
// twice (x 0.25, within 0.2-0.3) when dt halves.
TEST(SphSolidDynamics, VerletConservesTheEnergyToSecondOrderInTheTimeStep) {
  Bar bar;
  const double c = std::sqrt(kE / kRho), dt0 = stable_time_step(bar.body, bar.law, kRho, 0.3);
  double error[2];
  for (int k = 0; k < 2; ++k) {
    SolidState s = bar.start();
    const double dt = dt0 / (1 << k);
    const auto steps = static_cast<std::size_t>(bar.L / c / dt);
    const EnergyHistory h = run_verlet({}, bar.body, bar.law, kRho, s, dt, steps, 1);
    const double E0 = h.kinetic[0] + h.strain[0];
    double worst = 0;
    for (std::size_t r = 0; r < h.time.size(); ++r)
      worst = std::max(worst, std::abs(h.kinetic[r] + h.strain[r] - E0) / E0);
    error[k] = worst;
  }
  EXPECT_LT(error[0], 1e-2) << error[0];
  EXPECT_NEAR(error[1] / error[0], 0.25, 0.05) << error[0] << " then " << error[1];
}

// A plane-stress cantilever (L/H = 5, clamped over three columns behind x = 0) under a tip load, relaxed
// to equilibrium: its tip deflection against Timoshenko's PL^3/(3EI) + PL/(kappa G A), kappa = 5/6, on
// H/6 and H/10 grids. With 6 to 10 particles through the depth the discrete beam is softer (+25.6 %, then
// +9.9 %: the error falls as dx^1.9); Richardson's extrapolation at second order lands within 3 % of
// beam theory (measured +1.1 %).
TEST(SphSolidStatics, CantileverTipDeflectionApproachesBeamTheory) {
  const double E = 70e9, nu = 0.3, L = 5e-3, H = 1e-3, B = 1e-3, P = 10.0;
  double err[2];
  for (int k = 0; k < 2; ++k) {
    const double dx = H / (k == 0 ? 6 : 10), clamp = 3 * dx;
    const Body b = build_box(2, dx, {-clamp, 0, 0}, {L, H, 0}, 1.3, B);
    SolidLaw law = SolidLaw::from_moduli(E, nu, SolidLaw::Kind::linear, 2, Plane::stress);
    SolidState s(b.size());
    std::vector<std::uint8_t> fixed(3 * b.size(), 0);
    std::vector<double> fx(b.size(), 0.0), fy(b.size(), 0.0), fz(b.size(), 0.0);
    std::vector<std::size_t> tip;
    for (std::size_t i = 0; i < b.size(); ++i) {
      if (b.x[i] < 0) fixed[3 * i] = fixed[3 * i + 1] = 1;
      if (b.x[i] > L - dx) tip.push_back(i);
    }
    for (std::size_t i : tip) fy[i] = -P / static_cast<double>(tip.size());
    const RelaxResult r = relax({}, b, law, s, fixed, fx, fy, fz, 1e-7);
    ASSERT_TRUE(r.converged) << "residual " << r.residual << " after " << r.steps << " steps";
    double d = 0;
    for (std::size_t i : tip) d -= s.uy[i] / static_cast<double>(tip.size());
    const double I = B * H * H * H / 12, G = E / (2 * (1 + nu));
    const double beam = P * L * L * L / (3 * E * I) + P * L / (5.0 / 6.0 * G * B * H);
    err[k] = d / beam - 1.0;
    std::printf("dx = H/%d: tip deflection %.5g m, beam theory %.5g m (%+.2f %%), %zu steps\n", k == 0 ? 6 : 10, d,
                beam, 100 * err[k], r.steps);
  }
  EXPECT_LT(std::abs(err[1]), 0.5 * std::abs(err[0])) << "no convergence with the spacing";
  const double ratio2 = (10.0 / 6.0) * (10.0 / 6.0);
  const double extrapolated = err[1] - (err[0] - err[1]) / (ratio2 - 1.0);
  EXPECT_LT(std::abs(extrapolated), 0.03) << "Richardson-extrapolated error " << extrapolated;
}
