#pragma once
// Host entry points of the CUDA build (-DTOUGHNESS_ENABLE_CUDA=ON).
#include <vector>

#include "brick_mortar/assembly.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"

namespace toughness::brick_mortar::cuda {

/// True when a CUDA device and driver are usable.
bool device_available();

/// Energy of each active interface of `system`, computed on the GPU by the shared kernel.
std::vector<double> interface_energies(const BrickSystem<LinearElasticMortar>& system,
                                       const MortarLaws<LinearElasticMortar>& laws, int gauss_points,
                                       const BrickLattice& lattice, const std::vector<double>& q);

}  // namespace toughness::brick_mortar::cuda
