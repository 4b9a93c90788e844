#pragma once
// Double cantilever beam (DCB) along a bed joint, built as a brick lattice: the outline [0, L] x [0, 2h],
// the pre-crack along the middle bed joint from the left end to a, and the two arms opened at their left
// ends. Load points: the bricks of each arm whose centres lie within `load_span` of the left end get
// v = +-Delta/2 (rotation and u free); one brick at the right end of the middle row gets u = 0 against
// the remaining rigid translation. Observables: Delta and P, the upper load bricks' vertical reactions.
#include <vector>

#include "specimens/sent.hpp"

namespace toughness::specimens {

struct DcbParameters {
  double length = 0.0;        ///< L
  double arm_height = 0.0;    ///< h, each arm (the specimen is 2h high; rounded to whole rows)
  double thickness = 1.0;     ///< B
  double crack_length = 0.0;  ///< a, from the left end
  double load_span = 0.0;     ///< load points: bricks with centre x < load_span (0: one brick length)
};

struct DcbSpecimen {
  BrickSpecimen base;             ///< lattice, crack (top_grip / bottom_grip hold the load bricks)
  double arm_height = 0.0;        ///< as built
  int anchor = -1;                ///< the brick with u = 0
};

std::vector<SpecimenProblem> check_dcb(const brick_mortar::Architecture& arch, const DcbParameters& p);
DcbSpecimen build_dcb(const brick_mortar::Architecture& arch, const DcbParameters& p);
brick_mortar::Constraints dcb_constraints(const DcbSpecimen& s, double delta);
/// The load points as a load ramp sees them: dcb_constraints at lambda = 1, P read as the upper load
/// bricks' vertical force, load-point displacement Delta.
brick_mortar::LoadPattern dcb_load_pattern(const DcbSpecimen& s, double delta);
/// P: the sum of the upper load bricks' vertical reactions (a solution of dcb_constraints).
double dcb_reaction(const DcbSpecimen& s, const std::vector<double>& reactions);

}  // namespace toughness::specimens
