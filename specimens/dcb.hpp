#pragma once
// Double cantilever beam (DCB) along a bed joint, built as a brick lattice: the outline [0, L] x [0, 2h],
// the pre-crack along the middle bed joint from the left end to a, and each arm opened through a pin
// (docs/decisions.md, point supports and pins): the particle of a whole brick nearest the arm's end at
// mid-height gets v = +-Delta/2, its u and rotation free, so the arm's end turns as a pinned arm does;
// the upper pin is the one on the lower pin's vertical line.
// A far anchor, the last particle of the lowest row of the upper arm at the right end, gets u = v = 0
// against the rigid motions the two pins leave (both pins lie on one vertical line, so they alone would
// leave the rotation about it free). The anchor carries no load: the pins' forces are vertical and on one
// line, so the equilibrium of the whole specimen makes them equal and opposite and the anchor's
// reactions zero. Observables: Delta and P, the work conjugate of Delta.
#include <vector>

#include "specimens/sent.hpp"

namespace toughness::specimens {

struct DcbParameters {
  double length = 0.0;        ///< L
  double arm_height = 0.0;    ///< h, each arm (the specimen is 2h high; rounded to whole rows)
  double thickness = 1.0;     ///< B
  double crack_length = 0.0;  ///< a, from the left end
};

struct DcbSpecimen {
  BrickSpecimen base;       ///< lattice, crack (top_grip / bottom_grip hold the pin particle of each arm)
  double arm_height = 0.0;  ///< as built
  double load_line = 0.0;   ///< x of the pins: the load's lever arm about the crack tip is a - load_line
  int anchor = -1;          ///< the particle with u = v = 0
};

std::vector<SpecimenProblem> check_dcb(const brick_mortar::Architecture& arch, const DcbParameters& p);
DcbSpecimen build_dcb(const brick_mortar::Architecture& arch, const DcbParameters& p);
core::Constraints dcb_constraints(const DcbSpecimen& s, double delta);
/// The pins as a load ramp sees them: dcb_constraints at lambda = 1, P read as the work conjugate of the
/// opening Delta (the pins' vertical reactions R_top / 2 - R_bottom / 2).
core::LoadPattern dcb_load_pattern(const DcbSpecimen& s, double delta);
/// P of a solution of dcb_constraints from its reactions (in constraint order).
double dcb_reaction(const DcbSpecimen& s, const std::vector<double>& reactions);

}  // namespace toughness::specimens
