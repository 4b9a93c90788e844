// The SPH solid's force evaluation and the SPH fluid's step beside the peridynamic PMB force loop in one
// run: ns per neighbour visit (per pair slot) on a 3D cube of n^3 particles on 1 and 2 threads, the solid
// at h = 1.3 dx (support 2.6 dx), the fluid at the support 2 dx of its tests (its step: a cell list, the
// density pass and the force pass, per pair slot), PD at the horizon 3 dx; and how the costs grow with the
// particle count (22 47 100: 10^4 to 10^6).
// Usage: bench_sph [n ...] (default 20 40 60); REPEATS (default 5).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "peridynamics/forces.hpp"
#include "peridynamics/model.hpp"
#include "sph/body.hpp"
#include "sph/fluid.hpp"
#include "sph/solid.hpp"

namespace pd = toughness::peridynamics;
namespace sph = toughness::sph;

namespace {

template <class F>
double best_seconds(int repeats, F&& f) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

/// Pair slots of the fluid block: lattice offsets shorter than the support, from every particle.
double fluid_pairs(int n, double support_cells) {
  const int r = static_cast<int>(support_cells);
  double pairs = 0.0;
  for (int a = -r; a <= r; ++a)
    for (int b = -r; b <= r; ++b)
      for (int c = -r; c <= r; ++c) {
        if ((a == 0 && b == 0 && c == 0) || a * a + b * b + c * c >= support_cells * support_cells) continue;
        pairs += static_cast<double>(n - std::abs(a)) * (n - std::abs(b)) * (n - std::abs(c));
      }
  return pairs;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = std::getenv("REPEATS") ? std::stoi(std::getenv("REPEATS")) : 5;
  std::vector<int> sizes;
  for (int k = 1; k < argc; ++k) sizes.push_back(std::stoi(argv[k]));
  if (sizes.empty()) sizes = {20, 40, 60};
  std::printf(
      "| particles | threads | SPH pairs per particle | SPH ns/pair visit | fluid pairs per particle | fluid step "
      "ns/pair "
      "| PD bonds per point | PD ns/bond visit | SPH / PD |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (int n : sizes) {
    const double dx = 1e-3;
    const sph::Body body = sph::build_box(3, dx, {0, 0, 0}, {n * dx, n * dx, n * dx}, 1.3);
    const sph::SolidLaw law = sph::SolidLaw::from_moduli(70e9, 0.3, sph::SolidLaw::Kind::linear, 3);
    std::vector<double> ux(body.size()), uy(body.size()), uz(body.size());
    for (std::size_t i = 0; i < body.size(); ++i) ux[i] = 1e-4 * body.x[i], uy[i] = -3e-5 * body.y[i];
    pd::GridSpec s;
    s.dx = dx;
    s.hi = {n * dx, n * dx, n * dx};
    pd::PdModel m = pd::build_grid(s);
    pd::ForceModel fm(m, pd::PmbLaw::from_moduli(pd::Dimension::three, 70e9, m.delta, 1.0, 0.0));
    pd::Field3 u(m.size()), f;
    for (std::size_t i = 0; i < m.size(); ++i) u.x[i] = 1e-4 * m.x[i], u.y[i] = -3e-5 * m.y[i];
    sph::FluidParameters fp;
    fp.h = 2.0 * dx;
    fp.kappa = 100.0;
    fp.mu = 1e-3;
    sph::Fluid fluid =
        sph::fluid_block(dx, fp, {0, 0, 0}, {n * dx, n * dx, n * dx}, {0, 0, 0}, {n * dx, n * dx, n * dx});
    const double fpairs = fluid_pairs(n, fp.h / dx);
    for (int threads : {1, 2}) {
      const toughness::core::Exec exec{toughness::core::Backend::host, threads};
      const double ts = best_seconds(repeats, [&] { sph::internal_forces(exec, body, law, ux, uy, uz); });
      // run() ends with a density update: one step is the difference of two steps and one
      const double tf = best_seconds(repeats, [&] { sph::run(exec, fluid, fp, 1e-6, 2); }) -
                        best_seconds(repeats, [&] { sph::run(exec, fluid, fp, 1e-6, 1); });
      const double tp = best_seconds(repeats, [&] { fm.forces(exec, u, f, false); });
      const auto pairs = static_cast<double>(body.neighbor.size()), bonds = static_cast<double>(m.bond_slots());
      std::printf("| %zu | %d | %.1f | %.2f | %.1f | %.2f | %.1f | %.2f | %.1f |\n", body.size(), threads,
                  pairs / static_cast<double>(body.size()), 1e9 * ts / pairs,
                  fpairs / static_cast<double>(fluid.size()), 1e9 * tf / fpairs, bonds / static_cast<double>(m.size()),
                  1e9 * tp / bonds, (ts / pairs) / (tp / bonds));
      std::fflush(stdout);
    }
  }
  return 0;
}
