// CPU and GPU run the same interface kernel: their energies must agree to round-off. Skips without a GPU.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cuda/brick_mortar_energy.hpp"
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
