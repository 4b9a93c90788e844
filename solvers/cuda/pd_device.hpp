#pragma once
// The peridynamic loops of Simulation with everything that changes per step or iteration on the GPU
// (-DTOUGHNESS_ENABLE_CUDA=ON): velocity Verlet and adaptive dynamic relaxation. Displacements,
// velocities, forces and bond states stay on the device; the prescribed motions, the body forces and the
// constraints are the host loop's; bonds break on the device in the host's point kernels (kernels.hpp,
// one thread per point). At each record step (and the last) the state is copied back and the host's
// Simulation::record appends the row, so the history is the host's to round-off.
#include "peridynamics/simulation.hpp"

namespace toughness::peridynamics::cuda {

/// As sim.run_verlet(exec, opt, progress), on the device; sim's u, v, f, time and the model's bonds hold
/// the final state afterwards. Throws std::runtime_error when no CUDA device is present.
History run_verlet(Simulation& sim, const VerletOptions& opt, const Progress& progress = {});

/// As sim.run_adr(exec, opt, progress), on the device. Its sums (residual, damping) are block-wise on the
/// device, in another order than the host's, so the two agree to round-off, not bitwise. Throws
/// std::runtime_error when no CUDA device is present, std::invalid_argument for the host's refusals.
History run_adr(Simulation& sim, const AdrOptions& opt, const Progress& progress = {});

}  // namespace toughness::peridynamics::cuda
