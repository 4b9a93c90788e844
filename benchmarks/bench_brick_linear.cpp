// Elastic rigid-brick SENT: Hessian assembly and the sparse Cholesky solve, by lattice size.
// Run: ./build/benchmarks/bench_brick_linear --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>

#include "brick_mortar/assembly.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"
#include "core/linear_solve.hpp"
#include "specimens/sent.hpp"

using namespace toughness;
using namespace toughness::brick_mortar;

namespace {
const Architecture kArch{5e-6, 0.5e-6, 25e-9, 25e-9, 0.5};

specimens::BrickSpecimen specimen(int bricks) {
  // W = 2 H in brick counts: n_x * n_y = bricks with n_x = sqrt(2 * bricks * (t + h) / (L + t1) * 10)...
  const double ny = std::sqrt(bricks / 2.0 * 10.5 / 5.025 * 0.5 * 2.0);
  const double height = std::round(ny) * kArch.row_pitch();
  const double width = std::round(bricks / std::round(ny)) * kArch.period();
  return specimens::build_sent(kArch, {width, height, 1.0, 0.4 * width});
}

const MortarLaws<LinearElasticMortar> kLaws{LinearElasticMortar::from_moduli(4e9, 0.35, 25e-9),
                                            LinearElasticMortar::from_moduli(4e9, 0.35, 25e-9)};

void BM_Assemble(benchmark::State& st) {
  const auto s = specimen(static_cast<int>(st.range(0)));
  const BrickSystem<LinearElasticMortar> sys(s.lattice, kLaws, 2, 1.0, core::Exec{core::Backend::host, 1});
  const std::vector<double> q(sys.num_dofs(), 0.0);
  for (auto _ : st) benchmark::DoNotOptimize(sys.hessian(q.data()));
  st.counters["bricks"] = static_cast<double>(s.lattice.particles.size());
}

void BM_LinearSolve(benchmark::State& st) {
  const auto s = specimen(static_cast<int>(st.range(0)));
  const BrickSystem<LinearElasticMortar> sys(s.lattice, kLaws, 2, 1.0, core::Exec{core::Backend::host, 1});
  const std::vector<double> q(sys.num_dofs(), 0.0);
  const auto K = sys.hessian(q.data());
  const auto bc = specimens::sent_grip_constraints(s, 1e-8);
  for (auto _ : st) benchmark::DoNotOptimize(core::solve_linear(K, bc));
  st.counters["bricks"] = static_cast<double>(s.lattice.particles.size());
}
}  // namespace

BENCHMARK(BM_Assemble)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LinearSolve)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
