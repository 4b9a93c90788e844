#pragma once
// The solver part of a case, shared by every particle model's case reader: the solver type, the load
// ramp's stop rule, tangent and initiation criterion, and the one home of the solver defaults (the
// schema in campaign/manifest.cpp takes them from here).
#include <array>

#include "input/solver_names.hpp"

namespace toughness::studies {

enum class SolverType { linear, newton, fire, monte_carlo };
/// Where a load ramp ends: at the first complete interface failure, at the full opening, or once the
/// load has dropped after its peak.
enum class StopRule { first_failure, full_opening, load_drop };
/// Which point of a ramp defines initiation.
enum class Initiation { first_failure, peak_load, crack_advance };
/// Where a load ramp's FIRE or Monte Carlo minimiser runs: the host's cores or a CUDA GPU
/// (solvers/cuda/brick_device.hpp). Newton and the linear solver run on the host.
enum class ComputeDevice { cpu, cuda };

struct SolverSpec {
  SolverType type = SolverType::linear;
  int gauss_points = 2;
  StopRule stop = StopRule::first_failure;
  brick_mortar::Tangent tangent = brick_mortar::Tangent::condensed;  ///< newton's tangent (load_ramp.hpp)
  Initiation initiation = Initiation::first_failure;
  double crack_advance = 0.0;  ///< [m] the crack advance that defines initiation (initiation = crack_advance)
  double force_tolerance = 1e-6, initial_increment = 0.02, max_increment = 0.1;
  int max_iterations = 40;  ///< per equilibrium solve (Newton) or per load step (fire, monte_carlo)
  /// Absent from a case's parameters unless given, so that the hashes of host cases stay as they are.
  ComputeDevice device = ComputeDevice::cpu;
  /// Newton converges in tens of iterations; FIRE and Monte Carlo relax in up to a million moves.
  static int default_max_iterations(SolverType type) {
    return type == SolverType::fire || type == SolverType::monte_carlo ? 1000000 : 40;
  }
};

template <>
struct EnumTable<SolverType> {
  static constexpr std::array<EnumName<SolverType>, 4> values{{{SolverType::linear, "linear"},
                                                               {SolverType::newton, "newton"},
                                                               {SolverType::fire, "fire"},
                                                               {SolverType::monte_carlo, "monte_carlo"}}};
};
template <>
struct EnumTable<StopRule> {
  static constexpr std::array<EnumName<StopRule>, 3> values{{{StopRule::first_failure, "first_failure"},
                                                             {StopRule::full_opening, "full_opening"},
                                                             {StopRule::load_drop, "load_drop"}}};
};
template <>
struct EnumTable<Initiation> {
  static constexpr std::array<EnumName<Initiation>, 3> values{{{Initiation::first_failure, "first_failure"},
                                                               {Initiation::peak_load, "peak_load"},
                                                               {Initiation::crack_advance, "crack_advance"}}};
};
template <>
struct EnumTable<ComputeDevice> {
  static constexpr std::array<EnumName<ComputeDevice>, 2> values{
      {{ComputeDevice::cpu, "cpu"}, {ComputeDevice::cuda, "cuda"}}};
};
}  // namespace toughness::studies
