#pragma once
// Monte Carlo energy minimisation as the seed lecture describes it (the baseline the gradient-based
// minimisers are measured against): random trial moves of one particle, the change of the energy of the
// interfaces touching it, accept a lower energy (and, while annealing, a higher one with the Metropolis
// probability exp(-dE / T), T falling linearly to zero), adaptive step sizes. Particles of one colour of a
// greedy graph colouring share no interface, so a colour moves in parallel with exact energy changes.
//
// Tuning (to make the baseline fair): every DOF of every particle has its own step size, adapted after
// each trial (x1.2 on accept, x0.8 on reject: about 55 % acceptance), trial moves change one DOF at a
// time (the rotation is far stiffer than the translations), and the random numbers are counter-based, so
// a run is identical for any thread count.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

#include "brick_mortar/assembly.hpp"
#include "core/minimize.hpp"

namespace toughness::brick_mortar {

struct MonteCarloOptions {
  double initial_step = 0.0;  ///< translation step [m]; 0: 1e-3 of the mean particle length
  double temperature = 0.0;   ///< starting annealing temperature [J]; 0: pure descent
  int anneal_sweeps = 0;      ///< sweeps over which T falls to 0
  int check_every = 20;       ///< sweeps between convergence tests
  std::uint64_t seed = 12345;
};

/// Greedy colouring of the particle graph (particles sharing an interface differ in colour), in index
/// order. Returns the colour of each particle.
template <class Law>
std::vector<int> colour_particles(const BrickSystem<Law>& sys) {
  const std::size_t n = sys.num_bricks();
  std::vector<std::vector<int>> nb(n);
  for (std::size_t k = 0; k < sys.num_interfaces(); ++k) {
    nb[static_cast<std::size_t>(sys.brick_a(k))].push_back(sys.brick_b(k));
    nb[static_cast<std::size_t>(sys.brick_b(k))].push_back(sys.brick_a(k));
  }
  std::vector<int> colour(n, -1);
  std::vector<char> used;
  for (std::size_t i = 0; i < n; ++i) {
    used.assign(nb[i].size() + 1, 0);
    for (int j : nb[i]) {
      const int c = colour[static_cast<std::size_t>(j)];
      if (c >= 0 && c < static_cast<int>(used.size())) used[static_cast<std::size_t>(c)] = 1;
    }
    int c = 0;
    while (used[static_cast<std::size_t>(c)]) ++c;
    colour[i] = c;
  }
  return colour;
}

namespace detail {
inline std::uint64_t splitmix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
inline double uniform(std::uint64_t key) { return static_cast<double>(splitmix(key) >> 11) * 0x1.0p-53; }
}  // namespace detail

/// Minimises sys's energy over the free DOFs of x. `iterations` counts sweeps (3 trial moves per free
/// particle each); energy_evaluations counts interface evaluations divided by the number of interfaces.
template <class Law>
core::MinimizeStats monte_carlo(const BrickSystem<Law>& sys, const core::FixedDofs& fx, std::vector<double>& x,
                                const core::MinimizeOptions& opt, const MonteCarloOptions& mo = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  core::MinimizeStats st;
  const std::size_t n = sys.num_bricks();
  const auto colour = colour_particles(sys);
  const int colours = n ? *std::max_element(colour.begin(), colour.end()) + 1 : 0;
  std::vector<std::vector<int>> groups(static_cast<std::size_t>(colours));
  for (std::size_t i = 0; i < n; ++i) {
    const bool all_fixed = fx.fixed[3 * i] && fx.fixed[3 * i + 1] && fx.fixed[3 * i + 2];
    if (!all_fixed) groups[static_cast<std::size_t>(colour[i])].push_back(static_cast<int>(i));
  }
  // characteristic length for rotation steps: mean interface arm length
  double arm = 0.0;
  for (std::size_t k = 0; k < sys.num_interfaces(); ++k) {
    const auto ig = sys.geometry(k);
    arm += 0.5 * (std::hypot(ig.ra0.x, ig.ra0.y) + std::hypot(ig.ra1.x, ig.ra1.y));
  }
  arm = sys.num_interfaces() ? arm / static_cast<double>(sys.num_interfaces()) : 1.0;
  const double step0 = mo.initial_step > 0.0 ? mo.initial_step : 2e-3 * arm;
  std::vector<double> step(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    step[3 * i] = step0;
    step[3 * i + 1] = step0;
    step[3 * i + 2] = step0 / arm;
  }
  const double min_step = 1e-15 * arm;
  std::vector<double> g(3 * n);
  long long interface_evals = 0;
  // incident interface counts (cost of one local energy)
  std::vector<int> degree(n, 0);
  for (std::size_t k = 0; k < sys.num_interfaces(); ++k) {
    ++degree[static_cast<std::size_t>(sys.brick_a(k))];
    ++degree[static_cast<std::size_t>(sys.brick_b(k))];
  }
  long long sweep_cost = 0;
  for (const auto& grp : groups)
    for (int i : grp) sweep_cost += 2LL * 3 * degree[static_cast<std::size_t>(i)];
  for (;;) {
    if (st.iterations % mo.check_every == 0) {
      const double E = sys.gradient(x.data(), g.data());
      ++st.energy_evaluations;
      double rf, rc;
      if (core::detail::record_and_test(st, g, fx, E, opt, rf, rc)) {
        st.converged = true;
        break;
      }
      if (st.iterations >= opt.max_iterations) {
        st.message = "Monte Carlo reached the sweep limit";
        break;
      }
      if (core::detail::seconds_since(t0) > opt.max_seconds) {
        st.message = "Monte Carlo reached the time limit";
        break;
      }
    }
    const int sweep = st.iterations++;
    const double T = (mo.temperature > 0.0 && sweep < mo.anneal_sweeps)
                         ? mo.temperature * (1.0 - static_cast<double>(sweep) / mo.anneal_sweeps)
                         : 0.0;
    for (const auto& grp : groups) {
      core::forall(sys.exec(), grp.size(), [&](std::size_t m) {
        const auto i = static_cast<std::size_t>(grp[m]);
        double qi[3] = {x[3 * i], x[3 * i + 1], x[3 * i + 2]};
        double e_old = sys.local_energy(i, x.data(), qi);
        for (int d = 0; d < 3; ++d) {
          if (fx.fixed[3 * i + static_cast<std::size_t>(d)]) continue;
          const std::uint64_t key = mo.seed ^ (static_cast<std::uint64_t>(sweep) * 0x100000001b3ULL +
                                               (static_cast<std::uint64_t>(i) << 2) + static_cast<std::uint64_t>(d)) *
                                                  0x9e3779b97f4a7c15ULL;
          double& s = step[3 * i + static_cast<std::size_t>(d)];
          const double old = qi[d];
          qi[d] = old + s * (2.0 * detail::uniform(key) - 1.0);
          const double e_new = sys.local_energy(i, x.data(), qi);
          const double dE = e_new - e_old;
          bool accept = dE < 0.0;
          if (!accept && T > 0.0) accept = detail::uniform(key ^ 0x5bd1e995ULL) < std::exp(-dE / T);
          if (accept) {
            e_old = e_new;
            s *= 1.2;
          } else {
            qi[d] = old;
            s = std::max(s * 0.8, min_step);
          }
        }
        x[3 * i] = qi[0];
        x[3 * i + 1] = qi[1];
        x[3 * i + 2] = qi[2];
      });
    }
    interface_evals += sweep_cost;
  }
  const auto ni = static_cast<double>(std::max<std::size_t>(sys.num_interfaces(), 1));
  st.energy_evaluations += static_cast<long long>(static_cast<double>(interface_evals) / ni);
  st.seconds = core::detail::seconds_since(t0);
  return st;
}

}  // namespace toughness::brick_mortar
