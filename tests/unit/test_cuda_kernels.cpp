// CPU and GPU run the same interface kernel: their energies must agree to round-off. Skips without a GPU.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cuda/brick_mortar_energy.hpp"

using namespace toughness::brick_mortar;

TEST(CudaKernels, InterfaceEnergiesMatchHost) {
  if (!cuda::device_available()) GTEST_SKIP() << "no CUDA device";
  const Architecture arch{5e-6, 0.5e-6, 25e-9, 25e-9, 0.5};
  const BrickLattice lat = build_running_bond(arch, 40 * arch.period(), 40 * arch.row_pitch());
  const MortarLaws<LinearElasticMortar> laws{LinearElasticMortar::from_moduli(4e9, 0.35, 25e-9),
                                             LinearElasticMortar::from_moduli(4e9, 0.35, 25e-9)};
  const RigidBrickSystem<LinearElasticMortar> sys(lat, laws, 2, 1.0);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<double> q(sys.num_dofs());
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = (i % 3 == 2 ? 1e-3 : 1e-8) * U(rng);
  const auto host = sys.interface_energies(q.data());
  const auto gpu = cuda::interface_energies(sys, laws, 2, lat, q);
  ASSERT_EQ(host.size(), gpu.size());
  for (std::size_t k = 0; k < host.size(); ++k) EXPECT_NEAR(gpu[k], host[k], 1e-12 * std::abs(host[k]) + 1e-30);
}
