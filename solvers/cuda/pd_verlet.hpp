#pragma once
// Velocity Verlet of a peridynamic Simulation with everything that changes per step on the GPU
// (-DTOUGHNESS_ENABLE_CUDA=ON): displacements, velocities, accelerations, forces and bond states stay on
// the device; the prescribed motions, the body forces and the constraints are the host loop's; bonds
// break on the device in the host's point kernels (kernels.hpp, one thread per point). At each record
// step (and the last) the state is copied back and the host's Simulation::record appends the row, so the
// history is the host's to round-off.
#include "peridynamics/simulation.hpp"

namespace toughness::peridynamics::cuda {

/// As sim.run_verlet(exec, opt, progress), on the device; sim's u, v, f, time and the model's bonds hold
/// the final state afterwards. Throws std::runtime_error when no CUDA device is present.
History run_verlet(Simulation& sim, const VerletOptions& opt, const Progress& progress = {});

}  // namespace toughness::peridynamics::cuda
