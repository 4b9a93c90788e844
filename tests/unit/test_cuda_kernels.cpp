// CPU and GPU run the same kernel bodies: brick-model energies, gradients and minimisers, peridynamic forces and
// loops agree bitwise or to round-off (each test says which). Skips without a GPU.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "brick_mortar/laws/bilinear_cohesive.hpp"
#include "brick_mortar/laws/epp_shear.hpp"
#include "brick_mortar/laws/exponential_cohesive.hpp"
#include "core/minimize.hpp"
#include "cuda/brick_device.hpp"
#include "cuda/pd_device.hpp"
#include "cuda/pd_forces.hpp"
#include "specimens/sent.hpp"

using namespace toughness::brick_mortar;
namespace core = toughness::core;
namespace specimens = toughness::specimens;

namespace {

const Architecture kArch{5e-6, 0.5e-6, 25e-9, 25e-9, 0.5};
const LinearElasticMortar kMortar = LinearElasticMortar::from_moduli(4e9, 0.35, 25e-9);

/// DOFs with translations of 1e-8 m and rotations of 1e-3 rad (the Taylor branch of core::Rotation, so no
/// libm enters the kinematics), and a history on every Gauss point.
template <class Law>
std::vector<double> perturb(BrickSystem<Law>& sys, std::uint64_t seed, double history) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<double> q(sys.num_dofs());
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = (i % 3 == 2 ? 1e-3 : 1e-8) * U(rng);
  auto st = sys.state();
  for (auto& p : st) p.a = history * (1.0 + U(rng)) / 2.0;
  sys.set_state(st);
  return q;
}

/// Per-interface energies and the gradient of the device against the host's: equal to within `tol` of the
/// largest (0: bitwise); the total energy, summed in another order, to 1e-11 relative ((n - 1) eps for
/// a sum of n = 2e4 positive terms is 4e-12).
template <class Law>
void expect_device_gradient(const Law& law, double history, double tol) {
  Architecture arch = kArch;
  arch.segments = 3;  // elastic bricks: the links between segments take the brick's section law
  const BrickLattice lat = build_running_bond(arch, 40 * arch.period(), 40 * arch.row_pitch());
  BrickSystem<Law> sys(lat, {law, law}, 3, 1e-6, {}, BrickElasticity::from_moduli(80e9, 0.25, false));
  const auto q = perturb(sys, 7, history);
  const auto host = sys.interface_energies(q.data());
  const auto gpu = cuda::interface_energies(sys, q);
  ASSERT_EQ(host.size(), gpu.size());
  // (relative to the largest energy: the exponential law's 1 - (1 + x) exp(-x) cancels at small openings,
  // so an ulp of exp is many ulps of a small interface's energy)
  double emax = 0.0;
  for (double e : host) emax = std::max(emax, std::abs(e));
  for (std::size_t k = 0; k < host.size(); ++k) EXPECT_NEAR(gpu[k], host[k], tol * emax) << k;
  std::vector<double> gh(q.size()), gd;
  const double eh = sys.gradient(q.data(), gh.data());
  const double ed = cuda::gradient(sys, q, gd);
  ASSERT_EQ(gd.size(), gh.size());
  double gmax = 0.0;
  for (double g : gh) gmax = std::max(gmax, std::abs(g));
  for (std::size_t i = 0; i < gh.size(); ++i) EXPECT_NEAR(gd[i], gh[i], tol * gmax) << i;
  EXPECT_NEAR(ed / eh, 1.0, 1e-11);
}

/// The SENT of Minimisers.NewtonFireAndMonteCarloReachTheSameEnergy (test_brick_solvers.cpp): 30 x 4 um,
/// a/W = 0.4, every third bed joint partly damaged, loaded below the damage onset: one minimum.
struct DamagedSent {
  specimens::BrickSpecimen s = specimens::build_sent(kArch, {30e-6, 4e-6, 1e-6, 12e-6});
  BilinearCohesiveMortar law = make_bilinear(kMortar, 40e6, 2.0);
  BrickSystem<BilinearCohesiveMortar> sys{s.lattice, {law, law}, 2, 1e-6};
  std::vector<double> q0;
  core::FixedDofs fx;
  DamagedSent() {
    auto st = sys.state();
    for (std::size_t k = 0; k < sys.num_interfaces(); ++k)
      if (sys.kind(k) == JointKind::bed && k % 3 == 0)
        for (int p = 0; p < 2; ++p) st[2 * k + static_cast<std::size_t>(p)].a = 0.3 * law.env.df;
    sys.set_state(st);
    const auto load = specimens::sent_load_pattern(s, 0.5e-9);
    q0.assign(sys.num_dofs(), 0.0);
    for (std::size_t i = 0; i < load.dofs.size(); ++i) q0[static_cast<std::size_t>(load.dofs[i])] = load.unit_values[i];
    fx = core::FixedDofs::from_list(q0.size(), load.dofs);
  }
};

}  // namespace

TEST(CudaKernels, BrickEnergiesAndGradientMatchHostForEveryLaw) {
  if (!cuda::device_available()) GTEST_SKIP() << "no CUDA device";
  expect_device_gradient(kMortar, 0.0, 0.0);
  const auto bilinear = make_bilinear(kMortar, 40e6, 2.0);
  expect_device_gradient(bilinear, 0.3 * bilinear.env.df, 0.0);
  expect_device_gradient(make_epp_shear(kMortar, 20e6, 0.5, 25e-9), 1e-10, 0.0);
  // exp() is libm on the host and CUDA's on the device: both within 1 ulp, so a few ulps apart here
  const auto exponential = make_exponential(kMortar, 40e6, 2.0);
  expect_device_gradient(exponential, 0.5 * exponential.env.delta, 1e-13);
}

TEST(CudaKernels, DeviceMonteCarloMakesTheHostsMovesBitwise) {
  if (!cuda::device_available()) GTEST_SKIP() << "no CUDA device";
  DamagedSent c;
  core::MinimizeOptions o;
  o.force_tolerance = 0.0;  // 60 sweeps whatever the residual
  o.max_iterations = 60;
  std::vector<double> qh = c.q0, qd = c.q0;
  const auto sh = monte_carlo(c.sys, c.fx, qh, o);
  const auto sd = cuda::monte_carlo(c.sys, c.fx, qd, o);
  EXPECT_EQ(sd.iterations, sh.iterations);
  EXPECT_EQ(sd.residual, sh.residual);  // the largest out-of-balance force: a max, independent of order
  EXPECT_NEAR(sd.energy / sh.energy, 1.0, 1e-12);
  ASSERT_EQ(qd.size(), qh.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < qh.size(); ++i) differ += qd[i] != qh[i];
  EXPECT_EQ(differ, 0u) << "of " << qh.size() << " DOFs";
  EXPECT_LT(sh.energy, c.sys.energy(c.q0.data()));  // and the moves did lower the energy
}

TEST(CudaKernels, DeviceFireReachesTheHostsMinimum) {
  if (!cuda::device_available()) GTEST_SKIP() << "no CUDA device";
  DamagedSent c;
  std::vector<double> qn = c.q0, qh = c.q0, qd = c.q0;  // Newton, host FIRE, device FIRE
  core::MinimizeOptions tight;
  tight.force_tolerance = 1e-12;
  const auto sn = core::newton(c.sys, c.fx, qn, tight);
  ASSERT_TRUE(sn.converged) << sn.message;
  core::MinimizeOptions fo;
  fo.force_tolerance = 1e-9;
  fo.max_iterations = 200000;
  const auto sh = core::fire(c.sys, c.fx, qh, fo);
  const auto sd = cuda::fire(c.sys, c.fx, qd, fo);
  ASSERT_TRUE(sd.converged) << sd.message;
  std::printf("FIRE steps: host %d, device %d\n", sh.iterations, sd.iterations);
  // the minimisers' test asserts FIRE within 1e-9 of Newton's minimum at this tolerance; the device's
  // FIRE differs from the host's by the order of its sums only
  EXPECT_NEAR(sd.energy / sn.energy, 1.0, 1e-9);
  EXPECT_GE(sd.energy, sn.energy * (1.0 - 1e-12));
}

// The peridynamic point kernels on the GPU against the host (gather and structured fast path).
TEST(CudaKernels, PeridynamicForcesMatchHost) {
  namespace pd = toughness::peridynamics;
  if (!pd::cuda::device_available()) GTEST_SKIP() << "no CUDA device";
  for (const bool lps : {false, true}) {
    pd::GridSpec s;
    s.dx = 1e-3;
    s.hi = {24e-3, 20e-3, 16e-3};
    pd::PdModel m = pd::build_grid(s);
    pd::cut_parallelogram(m, {-1e-3, 10.5e-3, -1e-3}, {9e-3, 0, 0}, {0, 0, 20e-3});
    const pd::PdLaw law =
        lps ? pd::PdLaw{pd::LpsLaw::from_moduli(pd::Dimension::three, 70e9, 0.3, m.delta, 0, pd::Influence::constant)}
            : pd::PdLaw{pd::PmbLaw::from_moduli(pd::Dimension::three, 70e9, m.delta, 1, 0)};
    pd::ForceModel host(m, law);
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> U(-1e-7, 1e-7);
    pd::Field3 u(m.size()), f;
    for (std::size_t i = 0; i < m.size(); ++i) u.x[i] = 1e-4 * m.x[i] + U(rng), u.y[i] = U(rng), u.z[i] = U(rng);
    host.forces({}, u, f, false);
    const pd::Field3 g = pd::cuda::forces(m, law, u);
    double scale = 0;
    for (double v : f.x) scale = std::max(scale, std::abs(v));
    for (std::size_t i = 0; i < m.size(); ++i) {
      ASSERT_NEAR(g.x[i], f.x[i], 1e-12 * scale);
      ASSERT_NEAR(g.y[i], f.y[i], 1e-12 * scale);
      ASSERT_NEAR(g.z[i], f.z[i], 1e-12 * scale);
    }
  }
}

namespace {

namespace pd = toughness::peridynamics;

/// A notched plane-strain plate (60 x 40 cells) pulled apart at its top and bottom rows: a run in which
/// bonds break from the notch.
struct NotchedPlate {
  pd::PdModel model;
  pd::PdLaw law;
  std::vector<pd::PrescribedMotion> pulls;

  explicit NotchedPlate(bool lps) {
    pd::GridSpec s;
    s.dim = pd::Dimension::plane_strain;
    s.dx = 1e-3;
    s.hi = {60e-3, 40e-3, 0.0};
    s.thickness = 1e-3;
    model = pd::build_grid(s);
    pd::cut_segment(model, {-1e-3, 20e-3}, {20e-3, 20e-3});
    law = lps ? pd::PdLaw{pd::LpsLaw::from_moduli(pd::Dimension::plane_strain, 70e9, 0.3, model.delta, 10.0,
                                                  pd::Influence::constant)}
              : pd::PdLaw{pd::PmbLaw::from_moduli(pd::Dimension::plane_strain, 70e9, model.delta, 1e-3, 10.0)};
    for (const double sign : {-1.0, 1.0}) {
      pd::PrescribedMotion p;
      p.kind = pd::PrescribedMotion::Kind::velocity;
      p.active = {false, true, false};
      p.value = {0.0, sign * 20.0, 0.0};
      p.ramp_time = 2e-6;
      for (std::size_t i = 0; i < model.size(); ++i)
        if (sign > 0 ? model.y[i] > 38e-3 : model.y[i] < 2e-3) p.points.push_back(static_cast<std::int32_t>(i));
      pulls.push_back(p);
    }
  }
};

}  // namespace

// The device-resident Verlet loop against the host's over a run with fracture: the same bonds break at
// the same steps, and displacements, velocities and energies agree to round-off. The host runs the
// per-point gather, the device one thread per point over the same kernel and in the same bond order, and
// both round without fused multiply-adds, so they are expected to agree bitwise; the test allows 1e-12.
TEST(CudaKernels, DeviceVerletMatchesHostWithFracture) {
  if (!pd::cuda::device_available()) GTEST_SKIP() << "no CUDA device";
  for (const bool lps : {false, true}) {
    NotchedPlate a(lps), b(lps);
    pd::ForceModel fa(a.model, a.law), fb(b.model, b.law);
    fa.set_fast_path(false);
    pd::Simulation host(fa, 2440.0, a.pulls, {}, {}), dev(fb, 2440.0, b.pulls, {}, {});
    pd::VerletOptions opt;
    opt.dt = 0.8 * fa.stable_time_step(2440.0);
    opt.steps = 600;
    opt.output_every = 50;
    const pd::History ha = host.run_verlet({toughness::core::Backend::host, 2}, opt);
    const pd::History hb = pd::cuda::run_verlet(dev, opt);
    ASSERT_EQ(ha.rows(), hb.rows());
    const auto& broken_a = ha.column("broken_bonds");
    ASSERT_GT(broken_a.back(), 0.0) << "no bond broke: the run does not test fracture";
    for (std::size_t r = 0; r < ha.rows(); ++r) {
      EXPECT_EQ(hb.column("broken_bonds")[r], broken_a[r]) << (lps ? "LPS" : "PMB") << " row " << r;
      for (const char* e : {"kinetic_energy", "strain_energy"})
        EXPECT_NEAR(hb.column(e)[r], ha.column(e)[r], 1e-12 * std::abs(ha.column(e).back()) + 1e-300) << e;
    }
    EXPECT_EQ(a.model.broken, b.model.broken);
    double scale = 0, worst = 0;
    for (std::size_t i = 0; i < a.model.size(); ++i) {
      scale = std::max(scale, std::abs(host.u.y[i]));
      worst = std::max({worst, std::abs(host.u.x[i] - dev.u.x[i]), std::abs(host.u.y[i] - dev.u.y[i])});
    }
    EXPECT_LE(worst, 1e-12 * scale) << (lps ? "LPS" : "PMB") << ": largest displacement difference " << worst;
    RecordProperty(lps ? "lps_bitwise" : "pmb_bitwise", worst == 0.0 ? "yes" : "no");
  }
}

// The device-resident ADR against the host's over a displacement ramp of the notched plate in which bonds
// break. The device takes the residual and damping sums block-wise, in another order than the host, so
// the two relaxations follow paths that differ by round-off: while no bond has broken both converge to
// the same equilibrium, within the tolerance (1e-6 of the forces, so reactions within 1e-5 allows for the
// conditioning); once bonds break, a step may break them in a different order, so only the totals are
// compared (within 5 %).
TEST(CudaKernels, DeviceAdrMatchesHostWithFracture) {
  if (!pd::cuda::device_available()) GTEST_SKIP() << "no CUDA device";
  for (const bool lps : {false, true}) {
    NotchedPlate a(lps), b(lps);
    for (auto* plate : {&a, &b})
      for (auto& p : plate->pulls) {
        p.kind = pd::PrescribedMotion::Kind::displacement;
        p.value = {0.0, p.value[1] > 0.0 ? 1.5e-6 : -1.5e-6, 0.0};  // bonds break from the 5th step on
        p.ramp_time = 0.0;
      }
    pd::ForceModel fa(a.model, a.law), fb(b.model, b.law);
    const auto cut = static_cast<double>(pd::broken_bonds(a.model));  // the notch's bonds
    pd::Simulation host(fa, 2440.0, a.pulls, {}, {}), dev(fb, 2440.0, b.pulls, {}, {});
    pd::AdrOptions opt;
    opt.load_steps = 8;
    opt.max_iterations = 8000;
    const pd::History ha = host.run_adr({toughness::core::Backend::host, 2}, opt);
    const pd::History hb = pd::cuda::run_adr(dev, opt);
    ASSERT_EQ(ha.rows(), hb.rows());
    const auto& broken_a = ha.column("broken_bonds");
    const auto& broken_b = hb.column("broken_bonds");
    ASSERT_GT(broken_a.back(), cut) << "no bond broke: the run does not test fracture";
    ASSERT_EQ(broken_a.front(), cut) << "bonds broke at the first step: no step tests the equilibrium alone";
    for (std::size_t r = 0; r < ha.rows(); ++r) {
      EXPECT_EQ(hb.column("converged")[r], ha.column("converged")[r]) << (lps ? "LPS" : "PMB") << " step " << r;
      if (broken_a[r] == cut && broken_b[r] == cut) {
        for (const char* e : {"strain_energy"})
          EXPECT_NEAR(hb.column(e)[r], ha.column(e)[r], 1e-5 * std::abs(ha.column(e)[r])) << e << " step " << r;
      }
    }
    EXPECT_NEAR(broken_b.back() - cut, broken_a.back() - cut, 0.05 * (broken_a.back() - cut)) << (lps ? "LPS" : "PMB");
    RecordProperty(
        lps ? "lps_iterations_host_device" : "pmb_iterations_host_device",
        std::to_string(ha.column("iterations").back()) + " / " + std::to_string(hb.column("iterations").back()));
  }
}
