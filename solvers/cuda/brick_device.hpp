#pragma once
// The brick model with its lattice on the GPU (-DTOUGHNESS_ENABLE_CUDA=ON): energies and gradient of every
// law, FIRE and the seed's Monte Carlo. The kernels call the host's bodies (brick_view.hpp: per interface
// and per brick; monte_carlo.hpp: one particle's moves; fire.hpp: FIRE's per-DOF updates), so
//  - the per-interface energies and the gradient are the host's bitwise where no libm function enters (no
//    fused multiply-add on either side; joint rotations below 0.1 rad take the Taylor series of
//    core::Rotation; every law but the exponential cohesive one is rational and square roots), else to
//    round-off;
//  - a Monte Carlo run without annealing makes the host's moves, sweep for sweep, bitwise (only the total
//    energy of a convergence test is summed in another order);
//  - FIRE's sums (power, norms) are block-tree sums, so FIRE agrees with the host's to round-off.
// Each call uploads the system (geometry, laws, history), runs on the device and copies x back.
#include <vector>

#include "brick_mortar/assembly.hpp"
#include "brick_mortar/device_minimizers.hpp"
#include "brick_mortar/monte_carlo.hpp"
#include "core/fire.hpp"

namespace toughness::brick_mortar::cuda {

/// True when a CUDA device and driver are usable.
bool device_available();

/// Energy of each active interface of sys at q, on the GPU.
template <class Law>
std::vector<double> interface_energies(const BrickSystem<Law>& sys, const std::vector<double>& q);

/// sys's energy at q (returned) and its gradient (into g), on the GPU.
template <class Law>
double gradient(const BrickSystem<Law>& sys, const std::vector<double>& q, std::vector<double>& g);

/// As core::fire(sys, fx, x, opt, fo), on the GPU. Throws std::runtime_error when no device is present.
template <class Law>
core::MinimizeStats fire(const BrickSystem<Law>& sys, const core::FixedDofs& fx, std::vector<double>& x,
                         const core::MinimizeOptions& opt, const core::FireOptions& fo = {});

/// As brick_mortar::monte_carlo(sys, fx, x, opt, mo), on the GPU: one thread per particle of a colour.
/// Throws std::runtime_error when no device is present.
template <class Law>
core::MinimizeStats monte_carlo(const BrickSystem<Law>& sys, const core::FixedDofs& fx, std::vector<double>& x,
                                const core::MinimizeOptions& opt, const MonteCarloOptions& mo = {});

/// The hooks of this file's fire and monte_carlo for the shipped laws, active: a load ramp given them
/// (RampOptions::device) runs its FIRE or Monte Carlo solves on the GPU.
DeviceMinimizers device_minimizers();

}  // namespace toughness::brick_mortar::cuda
