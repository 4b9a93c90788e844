#pragma once
// Host entry points of the peridynamic kernels on a GPU (-DTOUGHNESS_ENABLE_CUDA=ON).
#include "peridynamics/forces.hpp"

namespace toughness::peridynamics::cuda {

bool device_available();

/// Internal force density of `model` at displacement u under `law`, computed on the GPU by the same
/// per-point kernels (kernels.hpp) the host gather runs, one thread per point. No bond breaks.
Field3 forces(const PdModel& model, const PdLaw& law, const Field3& u);

}  // namespace toughness::peridynamics::cuda
