#pragma once
// What a displacement-controlled load prescribes and reads: the prescribed DOFs and their values at
// lambda = 1, and the reaction as a weighted sum over them. Specimens build it for any particle model;
// the brick ramp (brick_mortar/load_ramp.hpp) and the linear solves (linear_solve.hpp) use it.
#include <vector>

namespace toughness::core {

struct LoadPattern {
  std::vector<int> dofs;                 ///< prescribed DOFs
  std::vector<double> unit_values;       ///< their values at lambda = 1
  std::vector<double> reaction_weights;  ///< load P = sum w_i (dE/dq)_i over the prescribed DOFs
  double unit_displacement = 1.0;        ///< load-point displacement at lambda = 1
};

}  // namespace toughness::core
