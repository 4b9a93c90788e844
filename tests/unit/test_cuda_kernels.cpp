// CPU and GPU run the same interface kernel: their energies must agree to round-off. Skips without a GPU.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cuda/brick_mortar_energy.hpp"
#include "cuda/pd_device.hpp"
#include "cuda/pd_forces.hpp"

using namespace toughness::brick_mortar;

TEST(CudaKernels, InterfaceEnergiesMatchHost) {
  if (!cuda::device_available()) GTEST_SKIP() << "no CUDA device";
  const Architecture arch{5e-6, 0.5e-6, 25e-9, 25e-9, 0.5};
  const BrickLattice lat = build_running_bond(arch, 40 * arch.period(), 40 * arch.row_pitch());
  const MortarLaws<LinearElasticMortar> laws{LinearElasticMortar::from_moduli(4e9, 0.35, 25e-9),
                                             LinearElasticMortar::from_moduli(4e9, 0.35, 25e-9)};
  const BrickSystem<LinearElasticMortar> sys(lat, laws, 2, 1.0);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<double> q(sys.num_dofs());
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = (i % 3 == 2 ? 1e-3 : 1e-8) * U(rng);
  const auto host = sys.interface_energies(q.data());
  const auto gpu = cuda::interface_energies(sys, laws, 2, lat, q);
  ASSERT_EQ(host.size(), gpu.size());
  for (std::size_t k = 0; k < host.size(); ++k) EXPECT_NEAR(gpu[k], host[k], 1e-12 * std::abs(host[k]) + 1e-30);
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
