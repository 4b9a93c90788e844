#pragma once
// What a displacement-controlled load ramp prescribes and reads (load_ramp.hpp); specimens build it.
#include <vector>

namespace toughness::brick_mortar {

struct LoadPattern {
  std::vector<int> dofs;                 ///< prescribed DOFs
  std::vector<double> unit_values;       ///< their values at lambda = 1
  std::vector<double> reaction_weights;  ///< load P = sum w_i (dE/dq)_i over the prescribed DOFs
  double unit_displacement = 1.0;        ///< load-point displacement at lambda = 1
};

}  // namespace toughness::brick_mortar
