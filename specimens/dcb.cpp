#include "specimens/dcb.hpp"

#include <cmath>
#include <stdexcept>

#include "specimens/format.hpp"

namespace toughness::specimens {

std::vector<SpecimenProblem> check_dcb(const brick_mortar::Architecture& arch, const DcbParameters& p) {
  std::vector<SpecimenProblem> out;
  if (const auto m = arch.check(); !m.empty()) return {{"architecture", m}};
  if (!(p.length > 0.0)) out.push_back({"length", "length must be positive, got " + fmt(p.length)});
  if (!(p.arm_height > 0.0)) out.push_back({"arm_height", "arm height must be positive, got " + fmt(p.arm_height)});
  if (!(p.thickness > 0.0)) out.push_back({"thickness", "thickness must be positive, got " + fmt(p.thickness)});
  if (!out.empty()) return out;
  const double rows_held = std::floor((p.arm_height + 0.5 * arch.bed_thickness) / arch.row_pitch() * (1 + 1e-12));
  if (!(rows_held < 1e9))  // (and before the count is made an int)
    return {{"arm_height", "arm height " + fmt(p.arm_height) + " m holds " + fmt(rows_held) +
                               " brick rows; at most 10^9 can be built (check the unit)"}};
  const int rows = static_cast<int>(rows_held);
  if (rows < 2)
    out.push_back({"arm_height", "arm height " + fmt(p.arm_height) + " m holds " + std::to_string(rows) +
                                     " brick rows; at least 2 are needed"});
  if (!(p.crack_length > 0.0))
    out.push_back({"crack_length", "crack length must be positive, got " + fmt(p.crack_length)});
  else if (p.crack_length + 2.0 * arch.period() > p.length)
    out.push_back({"crack_length", "crack length " + fmt(p.crack_length) +
                                       " m leaves less than two brick periods of ligament in length " + fmt(p.length) +
                                       " m"});
  return out;
}

namespace {

/// The pin of one arm: the particle of a whole brick (a partial brick at the outline may be a sliver) in
/// rows first_row .. last_row nearest (x, y); with `same_x` only particles centred at x are candidates.
int pin_particle(const brick_mortar::BrickLattice& lat, int first_row, int last_row, double x, double y, bool same_x) {
  const auto& b = lat.particles;
  const double L = lat.arch.brick_length;
  int best = -1;
  double d2 = 1e300;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.row[i] < first_row || b.row[i] > last_row || b.length[i] * lat.arch.segments < L * (1.0 - 1e-9)) continue;
    if (same_x && std::abs(b.cx[i] - x) > 1e-9 * L) continue;
    const double d = (b.cx[i] - x) * (b.cx[i] - x) + (b.cy[i] - y) * (b.cy[i] - y);
    if (d < d2) {
      d2 = d;
      best = static_cast<int>(i);
    }
  }
  if (best < 0) throw std::invalid_argument("DCB specimen: no whole brick for the pin of an arm");
  return best;
}

}  // namespace

DcbSpecimen build_dcb(const brick_mortar::Architecture& arch, const DcbParameters& p) {
  throw_if_problems("DCB specimen", check_dcb(arch, p));
  const int arm_rows =
      static_cast<int>(std::floor((p.arm_height + 0.5 * arch.bed_thickness) / arch.row_pitch() * (1 + 1e-12)));
  DcbSpecimen s;
  s.base.thickness = p.thickness;
  auto& lat = s.base.lattice;
  lat = brick_mortar::build_running_bond(arch, p.length, 2 * arm_rows * arch.row_pitch() - arch.bed_thickness);
  if (lat.rows != 2 * arm_rows) throw std::logic_error("DCB: unexpected row count");
  s.arm_height = arm_rows * arch.row_pitch() - 0.5 * arch.bed_thickness;
  s.base.crack_line_row = arm_rows - 1;
  s.base.crack_length = brick_mortar::cut_bed_joint_crack(lat, s.base.crack_line_row, p.crack_length);
  if (s.base.crack_length <= 0.0) throw std::invalid_argument("DCB specimen: the crack cuts no interface");
  // mid-height of the lower arm's bricks (rows 0 .. arm_rows - 1); the upper arm mirrors it
  const double y_mid = 0.5 * ((arm_rows - 1) * arch.row_pitch() + arch.brick_thickness);
  // the upper pin on the lower pin's vertical line (rows of one parity share their brick positions)
  const int bottom = pin_particle(lat, 0, arm_rows - 1, 0.0, y_mid, false);
  const double x_pin = lat.particles.cx[static_cast<std::size_t>(bottom)];
  const int top = pin_particle(lat, arm_rows, 2 * arm_rows - 1, x_pin, lat.height - y_mid, true);
  s.base.bottom_grip = {bottom};
  s.base.top_grip = {top};
  s.load_line = x_pin;
  const auto& b = lat.particles;
  double best = -1.0;
  for (std::size_t i = 0; i < b.size(); ++i)
    if (b.row[i] == arm_rows && b.cx[i] > best) {
      best = b.cx[i];
      s.anchor = static_cast<int>(i);
    }
  return s;
}

core::Constraints dcb_constraints(const DcbSpecimen& s, double delta) {
  const int bottom = s.base.bottom_grip.at(0), top = s.base.top_grip.at(0);
  return {{3 * bottom + 1, 3 * top + 1, 3 * s.anchor, 3 * s.anchor + 1}, {-0.5 * delta, 0.5 * delta, 0.0, 0.0}};
}

core::LoadPattern dcb_load_pattern(const DcbSpecimen& s, double delta) {
  const auto bc = dcb_constraints(s, delta);
  core::LoadPattern load;
  load.dofs = bc.dofs;
  load.unit_values = bc.values;
  load.unit_displacement = delta;
  load.reaction_weights = {-0.5, 0.5, 0.0, 0.0};
  return load;
}

double dcb_reaction(const DcbSpecimen& s, const std::vector<double>& reactions) {
  const auto w = dcb_load_pattern(s, 1.0).reaction_weights;
  double P = 0.0;
  for (std::size_t k = 0; k < w.size(); ++k) P += w[k] * reactions[k];
  return P;
}

}  // namespace toughness::specimens
