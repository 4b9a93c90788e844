#pragma once
// Hooks through which a load ramp (load_ramp.hpp) runs its FIRE or Monte Carlo solves elsewhere than the
// host's loops: solvers/cuda/brick_device.hpp fills them with the GPU's. Kept apart from load_ramp.hpp so
// that CUDA translation units, which compile the kernels' headers only, can include it.
#include <type_traits>
#include <vector>

#include "brick_mortar/assembly.hpp"
#include "brick_mortar/laws/bilinear_cohesive.hpp"
#include "brick_mortar/laws/epp_shear.hpp"
#include "brick_mortar/laws/exponential_cohesive.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"
#include "brick_mortar/monte_carlo.hpp"
#include "core/fire.hpp"

namespace toughness::brick_mortar {

/// A law's FIRE and Monte Carlo run elsewhere than the host's loops, with the host's signatures.
template <class Law>
struct MinimizerHooks {
  core::MinimizeStats (*fire)(const BrickSystem<Law>&, const core::FixedDofs&, std::vector<double>&,
                              const core::MinimizeOptions&, const core::FireOptions&) = nullptr;
  core::MinimizeStats (*monte_carlo)(const BrickSystem<Law>&, const core::FixedDofs&, std::vector<double>&,
                                     const core::MinimizeOptions&, const MonteCarloOptions&) = nullptr;
};

/// FIRE and Monte Carlo on a device for the shipped laws (solvers/cuda/brick_device.hpp: device_minimizers).
/// The ramp calls them in place of the host's when `active`; a law without hooks is refused then.
struct DeviceMinimizers {
  bool active = false;
  MinimizerHooks<LinearElasticMortar> linear;
  MinimizerHooks<BilinearCohesiveMortar> bilinear;
  MinimizerHooks<ExponentialCohesiveMortar> exponential;
  MinimizerHooks<EppShearMortar> epp_shear;
  template <class Law>
  const MinimizerHooks<Law>* of() const {
    if constexpr (std::is_same_v<Law, LinearElasticMortar>) return &linear;
    if constexpr (std::is_same_v<Law, BilinearCohesiveMortar>) return &bilinear;
    if constexpr (std::is_same_v<Law, ExponentialCohesiveMortar>) return &exponential;
    if constexpr (std::is_same_v<Law, EppShearMortar>) return &epp_shear;
    return nullptr;
  }
};

}  // namespace toughness::brick_mortar
