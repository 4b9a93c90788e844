// Peridynamic force kernels: ns per bond visit of the per-point gather (PMB, LPS) on a 3D cube with
// delta = 3 dx, for 1 and 2 threads, and of the alternative per-bond pass (each bond once, forces
// reduced per point by a second gather over the bond incidence). ARCHITECTURE.md asks to choose between
// the two by measurement; the counters report ns per slot visit (slots = 2 x bonds) for both.
//
//   build/benchmarks/bench_pd_kernels [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "peridynamics/forces.hpp"

using namespace toughness;
using namespace toughness::peridynamics;

namespace {

PdModel box(int nx, int ny, int nz) {
  GridSpec s;
  s.dim = Dimension::three;
  s.dx = 5e-4;
  s.horizon_factor = 3.0;
  s.hi = {nx * s.dx, ny * s.dx, nz * s.dx};
  s.partial_volume = PartialVolume::lammps;
  return build_grid(s);
}

PdModel cube(int n) { return box(n, n, n); }

Field3 displacement(const PdModel& m) {
  Field3 u(m.size());
  std::mt19937 gen(1);
  std::uniform_real_distribution<double> r(-1e-8, 1e-8);
  for (std::size_t i = 0; i < m.size(); ++i) {
    u.x[i] = 1e-4 * m.x[i] + r(gen);
    u.y[i] = -2e-5 * m.y[i] + r(gen);
    u.z[i] = 3e-5 * m.z[i] + r(gen);
  }
  return u;
}

void BM_gather(benchmark::State& st) {
  const bool lps = st.range(0) != 0;
  const int threads = static_cast<int>(st.range(1));
  const bool fracture = st.range(2) != 0;
  const int n = static_cast<int>(st.range(4));
  PdModel m =
      box(n, st.range(5) > 0 ? static_cast<int>(st.range(5)) : n, st.range(6) > 0 ? static_cast<int>(st.range(6)) : n);
  const double E = 72e9;
  const PdLaw law = lps ? PdLaw{LpsLaw::from_moduli(Dimension::three, E, 0.25, m.delta, 1e6, Influence::constant)}
                        : PdLaw{PmbLaw::from_moduli(Dimension::three, E, m.delta, 1.0, 1e6)};
  ForceModel fm(m, law);
  fm.set_fast_path(st.range(3) != 0);
  const Field3 u = displacement(m);
  Field3 f(m.size());
  const core::Exec ex{core::Backend::host, threads};
  for (auto _ : st) {
    fm.forces(ex, u, f, fracture);
    benchmark::DoNotOptimize(f.x.data());
  }
  st.counters["points"] = static_cast<double>(m.size());
  st.counters["fast_points"] = static_cast<double>(fm.fast_tiles());
  st.counters["tile_fill"] = fm.tile_fill();
  st.counters["ns_per_visit"] =
      benchmark::Counter(1e-9 * static_cast<double>(m.bond_slots()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_gather)
    ->ArgNames({"lps", "threads", "fracture", "fast", "n", "ny", "nz"})
    ->Args({0, 1, 1, 0, 30, 0, 0})
    ->Args({0, 1, 1, 1, 30, 0, 0})
    ->Args({0, 2, 1, 1, 30, 0, 0})
    ->Args({0, 1, 1, 0, 60, 0, 0})
    ->Args({0, 1, 1, 1, 60, 0, 0})
    ->Args({0, 2, 1, 1, 60, 0, 0})
    ->Args({1, 1, 1, 0, 30, 0, 0})
    ->Args({1, 1, 1, 1, 30, 0, 0})
    ->Args({1, 2, 1, 1, 30, 0, 0})
    ->Args({0, 1, 1, 1, 40, 0, 0})
    ->Args({1, 1, 1, 1, 40, 0, 0})
    // Thin bars of 27,000 points, 15 x 18 points across (5-6 horizons), long along x and along z.
    ->Args({0, 1, 1, 1, 100, 18, 15})
    ->Args({0, 2, 1, 1, 100, 18, 15})
    ->Args({0, 1, 1, 1, 15, 18, 100})
    ->Args({0, 2, 1, 1, 15, 18, 100})
    ->Args({1, 1, 1, 1, 100, 18, 15})
    ->Args({1, 1, 1, 1, 15, 18, 100})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// The per-bond alternative for PMB: pass 1 evaluates each bond once (i < j) into a force vector per
/// bond; pass 2 gathers them per point through the incidence list (sign by direction). Deterministic.
void BM_per_bond(benchmark::State& st) {
  const int threads = static_cast<int>(st.range(0));
  PdModel m = cube(30);
  const auto law = PmbLaw::from_moduli(Dimension::three, 72e9, m.delta, 1.0, 3.8);
  const std::size_t n = m.size();
  std::vector<std::int32_t> bi, bj;
  std::vector<std::uint16_t> bs;
  std::vector<std::int64_t> slot_bond(m.bond_slots());
  for (std::size_t i = 0; i < n; ++i)
    for (auto k = m.row[i]; k < m.row[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(m.neighbor[static_cast<std::size_t>(k)]);
      if (j < i) continue;
      slot_bond[static_cast<std::size_t>(k)] = static_cast<std::int64_t>(bi.size());
      slot_bond[static_cast<std::size_t>(reverse_slot(m, i, k))] = -static_cast<std::int64_t>(bi.size()) - 1;
      bi.push_back(static_cast<std::int32_t>(i));
      bj.push_back(static_cast<std::int32_t>(j));
      bs.push_back(m.bond[static_cast<std::size_t>(k)]);
    }
  const std::size_t nb = bi.size();
  std::vector<double> fb(3 * nb);
  const Field3 u = displacement(m);
  Field3 f(n);
  const core::Exec ex{core::Backend::host, threads};
  for (auto _ : st) {
    const double* ux = u.x.data();
    const double* uy = u.y.data();
    const double* uz = u.z.data();
    double* F = fb.data();
    core::forall(ex, nb, [&](std::size_t b) {
      const auto& sb = m.stencil[bs[b]];
      const auto i = static_cast<std::size_t>(bi[b]), j = static_cast<std::size_t>(bj[b]);
      const double ex_ = sb.xi[0] + ux[j] - ux[i], ey = sb.xi[1] + uy[j] - uy[i], ez = sb.xi[2] + uz[j] - uz[i];
      const double r = std::sqrt(ex_ * ex_ + ey * ey + ez * ez);
      const double s = (r - sb.length) * sb.inv_length;
      const double w = law.force(s) * sb.beta * m.volume[j] / r;
      F[3 * b] = w * ex_;
      F[3 * b + 1] = w * ey;
      F[3 * b + 2] = w * ez;
    });
    core::forall(ex, n, [&](std::size_t i) {
      double a = 0, b2 = 0, c = 0;
      for (auto k = m.row[i]; k < m.row[i + 1]; ++k) {
        const std::int64_t q = slot_bond[static_cast<std::size_t>(k)];
        const double sg = q >= 0 ? 1.0 : -1.0;
        const auto bb = static_cast<std::size_t>(q >= 0 ? q : -q - 1);
        a += sg * F[3 * bb];
        b2 += sg * F[3 * bb + 1];
        c += sg * F[3 * bb + 2];
      }
      f.x[i] = a;
      f.y[i] = b2;
      f.z[i] = c;
    });
    benchmark::DoNotOptimize(f.x.data());
  }
  st.counters["ns_per_visit"] =
      benchmark::Counter(1e-9 * static_cast<double>(m.bond_slots()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_per_bond)->ArgNames({"threads"})->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
