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
//
// The moves of one particle are one TOUGH_HD body (monte_carlo_moves) over a BrickView, and the sweeps are a
// loop over a backend (monte_carlo_loop): the host's below and the device's (solvers/cuda/brick_device.cu)
// run the same moves on the same random numbers.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

#include "brick_mortar/assembly.hpp"
#include "core/minimize_common.hpp"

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
TOUGH_HD inline std::uint64_t splitmix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
TOUGH_HD inline double uniform(std::uint64_t key) { return static_cast<double>(splitmix(key) >> 11) * 0x1.0p-53; }
}  // namespace detail

/// What a sweep's moves need besides the DOFs: the seed, the sweep's number and temperature, the floor of
/// the step sizes.
struct MonteCarloSweep {
  std::uint64_t seed = 0;
  int sweep = 0;
  double temperature = 0.0;
  double min_step = 0.0;
};

/// The three trial moves of particle i in one sweep (one DOF each, fixed DOFs skipped): x and the step
/// sizes of i are updated in place. Only particle i's entries are written, so particles that share no
/// interface (one colour) move in parallel with exact energy changes.
template <class Law>
TOUGH_HD void monte_carlo_moves(const BrickView<Law>& v, int i, double* x, double* step, const std::uint8_t* fixed,
                                const MonteCarloSweep& s) {
  double qi[3] = {x[3 * i], x[3 * i + 1], x[3 * i + 2]};
  double e_old = v.local_energy(i, x, qi);
  for (int d = 0; d < 3; ++d) {
    if (fixed[3 * i + d]) continue;
    const std::uint64_t key = s.seed ^ (static_cast<std::uint64_t>(s.sweep) * 0x100000001b3ULL +
                                        (static_cast<std::uint64_t>(i) << 2) + static_cast<std::uint64_t>(d)) *
                                           0x9e3779b97f4a7c15ULL;
    double& h = step[3 * i + d];
    const double old = qi[d];
    qi[d] = old + h * (2.0 * detail::uniform(key) - 1.0);
    const double e_new = v.local_energy(i, x, qi);
    const double dE = e_new - e_old;
    bool accept = dE < 0.0;
    if (!accept && s.temperature > 0.0) accept = detail::uniform(key ^ 0x5bd1e995ULL) < std::exp(-dE / s.temperature);
    if (accept) {
      e_old = e_new;
      h *= 1.2;
    } else {
      qi[d] = old;
      h = h * 0.8 > s.min_step ? h * 0.8 : s.min_step;
    }
  }
  x[3 * i] = qi[0];
  x[3 * i + 1] = qi[1];
  x[3 * i + 2] = qi[2];
}

/// The set-up of a Monte Carlo run, the same on every backend: the free particles by colour (CSR), the
/// initial step of every DOF, the step floor and the cost of one sweep in interface evaluations.
struct MonteCarloPlan {
  std::vector<int> colour_offset;  ///< colour c's particles: particles[colour_offset[c] .. colour_offset[c + 1])
  std::vector<int> particles;
  std::vector<double> step;
  double min_step = 0.0;
  long long sweep_cost = 0;
  int colours() const { return static_cast<int>(colour_offset.size()) - 1; }
};

template <class Law>
MonteCarloPlan plan_monte_carlo(const BrickSystem<Law>& sys, const core::FixedDofs& fx, const MonteCarloOptions& mo) {
  MonteCarloPlan p;
  const std::size_t n = sys.num_bricks();
  const auto colour = colour_particles(sys);
  const int colours = n ? *std::max_element(colour.begin(), colour.end()) + 1 : 0;
  std::vector<int> degree(n, 0);  // incident interfaces: the cost of one local energy
  for (std::size_t k = 0; k < sys.num_interfaces(); ++k) {
    ++degree[static_cast<std::size_t>(sys.brick_a(k))];
    ++degree[static_cast<std::size_t>(sys.brick_b(k))];
  }
  p.colour_offset.assign(1, 0);
  for (int c = 0; c < colours; ++c) {
    for (std::size_t i = 0; i < n; ++i) {
      const bool all_fixed = fx.fixed[3 * i] && fx.fixed[3 * i + 1] && fx.fixed[3 * i + 2];
      if (colour[i] != c || all_fixed) continue;
      p.particles.push_back(static_cast<int>(i));
      p.sweep_cost += 2LL * 3 * degree[i];
    }
    p.colour_offset.push_back(static_cast<int>(p.particles.size()));
  }
  // characteristic length for rotation steps: mean interface arm length
  double arm = 0.0;
  for (std::size_t k = 0; k < sys.num_interfaces(); ++k) {
    const auto ig = sys.geometry(k);
    arm += 0.5 * (std::hypot(ig.ra0.x, ig.ra0.y) + std::hypot(ig.ra1.x, ig.ra1.y));
  }
  arm = sys.num_interfaces() ? arm / static_cast<double>(sys.num_interfaces()) : 1.0;
  const double step0 = mo.initial_step > 0.0 ? mo.initial_step : 2e-3 * arm;
  p.step.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    p.step[3 * i] = step0;
    p.step[3 * i + 1] = step0;
    p.step[3 * i + 2] = step0 / arm;
  }
  p.min_step = 1e-15 * arm;
  return p;
}

/// The sweeps and their convergence tests over a backend B with
///   double gradient(std::vector<double>& g);          // at the current x, on the host; returns the energy
///   void move_colour(int c, const MonteCarloSweep& s); // the moves of colour c's particles
/// `iterations` counts sweeps (3 trial moves per free particle each); energy_evaluations counts interface
/// evaluations divided by the number of interfaces.
template <class B>
core::MinimizeStats monte_carlo_loop(B& be, const MonteCarloPlan& plan, std::size_t interfaces,
                                     const core::FixedDofs& fx, const core::MinimizeOptions& opt,
                                     const MonteCarloOptions& mo) {
  const auto t0 = std::chrono::steady_clock::now();
  core::MinimizeStats st;
  std::vector<double> g(fx.fixed.size());
  long long interface_evals = 0;
  for (;;) {
    if (st.iterations % mo.check_every == 0) {
      const double E = be.gradient(g);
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
    for (int c = 0; c < plan.colours(); ++c) be.move_colour(c, MonteCarloSweep{mo.seed, sweep, T, plan.min_step});
    interface_evals += plan.sweep_cost;
  }
  const auto ni = static_cast<double>(std::max<std::size_t>(interfaces, 1));
  st.energy_evaluations += static_cast<long long>(static_cast<double>(interface_evals) / ni);
  st.seconds = core::detail::seconds_since(t0);
  return st;
}

/// Minimises sys's energy over the free DOFs of x on the host (see file comment and monte_carlo_loop).
template <class Law>
core::MinimizeStats monte_carlo(const BrickSystem<Law>& sys, const core::FixedDofs& fx, std::vector<double>& x,
                                const core::MinimizeOptions& opt, const MonteCarloOptions& mo = {}) {
  MonteCarloPlan plan = plan_monte_carlo(sys, fx, mo);
  struct Host {
    const BrickSystem<Law>& sys;
    const MonteCarloPlan& plan;
    std::vector<double>& x;
    std::vector<double>& step;
    const std::uint8_t* fixed;
    BrickView<Law> view;
    double gradient(std::vector<double>& g) { return sys.gradient(x.data(), g.data()); }
    void move_colour(int c, const MonteCarloSweep& s) {
      const int begin = plan.colour_offset[static_cast<std::size_t>(c)];
      const auto count = static_cast<std::size_t>(plan.colour_offset[static_cast<std::size_t>(c) + 1] - begin);
      core::forall(sys.exec(), count, [&](std::size_t m) {
        const int i = plan.particles[static_cast<std::size_t>(begin) + m];
        monte_carlo_moves(view, i, x.data(), step.data(), fixed, s);
      });
    }
  } host{sys, plan, x, plan.step, fx.fixed.data(), sys.view()};
  return monte_carlo_loop(host, plan, sys.num_interfaces(), fx, opt, mo);
}

}  // namespace toughness::brick_mortar
