#pragma once
// Single-edge-notched tension (SENT) with clamped grips, built as a rigid-brick lattice. The exemplar
// specimen: every generator reads parameters -> outline -> pre-crack -> lattice -> boundary sets ->
// load protocol -> observables, in that order.
//
// Outline: the rectangle [0, W] x [0, H], brick rows parallel to x (orientation 0). Pre-crack: the bed
// joint at mid-height, cut from the left edge to x = a. Grips: the bottom and top brick rows are clamped
// (u = 0, theta = 0) and pulled apart by the opening Delta (v = -Delta/2 and +Delta/2). Observables:
// load-point displacement Delta and reaction P, the sum of the top grip's vertical reactions.
#include <string>
#include <vector>

#include "brick_mortar/lattice.hpp"
#include "core/linear_solve.hpp"
#include "core/load_pattern.hpp"

namespace toughness::specimens {

struct SentParameters {
  double width = 0.0;         ///< W
  double height = 0.0;        ///< H (rounded down to whole brick rows)
  double thickness = 1.0;     ///< B, out of plane
  double crack_length = 0.0;  ///< a, requested; the cut follows the lattice (see BrickSpecimen::crack_length)
};

struct BrickSpecimen {
  brick_mortar::BrickLattice lattice;
  double thickness = 1.0;
  double crack_length = 0.0;  ///< as cut: right end of the last removed bed-joint interface
  int crack_line_row = 0;     ///< the crack runs along the bed joint above this row
  std::vector<int> top_grip;  ///< bricks of the top row
  std::vector<int> bottom_grip;
};

/// A problem with one parameter: `field` names it ("width", "height", "thickness", "crack_length", or
/// "architecture"); `message` says what is wrong.
struct SpecimenProblem {
  std::string field;
  std::string message;
};

/// Problems with the parameters; empty when a specimen can be built. Cheap: builds nothing.
std::vector<SpecimenProblem> check_sent(const brick_mortar::Architecture& arch, const SentParameters& p);

/// Throws std::invalid_argument with the problems of check_sent when the parameters are unusable.
BrickSpecimen build_sent(const brick_mortar::Architecture& arch, const SentParameters& p);

/// The grips' prescribed DOFs for opening `delta`: u = theta = 0 on both grips, v = +-delta/2.
core::Constraints sent_grip_constraints(const BrickSpecimen& s, double delta);

/// The grips as a load ramp sees them: the constraints of sent_grip_constraints at lambda = 1, the load P
/// read as the top grip's vertical force, the load-point displacement = delta.
core::LoadPattern sent_load_pattern(const BrickSpecimen& s, double delta);

/// Reaction P: the sum of the vertical reactions of the top grip (a solution of sent_grip_constraints).
double sent_reaction(const BrickSpecimen& s, const std::vector<double>& reactions);

}  // namespace toughness::specimens
