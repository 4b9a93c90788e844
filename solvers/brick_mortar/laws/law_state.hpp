#pragma once
// History carried by one Gauss point of a mortar interface between load steps. Each law gives the three
// numbers its own meaning (see the law's header); a law without history ignores them. Within a load step
// the state is frozen, so the energy a minimiser sees is one fixed, differentiable function of the DOFs
// (the incremental potential); `updated` advances the state once the step has converged.
#include "core/exec.hpp"

namespace toughness::brick_mortar {

struct LawState {
  double a = 0.0;
  double b = 0.0;
  double c = 0.0;
};

}  // namespace toughness::brick_mortar
