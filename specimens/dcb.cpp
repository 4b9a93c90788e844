#include "specimens/dcb.hpp"

#include "specimens/format.hpp"

#include <cmath>
#include <stdexcept>

namespace toughness::specimens {

std::vector<SpecimenProblem> check_dcb(const brick_mortar::Architecture& arch, const DcbParameters& p) {
  std::vector<SpecimenProblem> out;
  if (const auto m = arch.check(); !m.empty()) return {{"architecture", m}};
  if (!(p.length > 0.0)) out.push_back({"length", "length must be positive, got " + fmt(p.length)});
  if (!(p.arm_height > 0.0)) out.push_back({"arm_height", "arm height must be positive, got " + fmt(p.arm_height)});
  if (!(p.thickness > 0.0)) out.push_back({"thickness", "thickness must be positive, got " + fmt(p.thickness)});
  if (!out.empty()) return out;
  const int rows = static_cast<int>(std::floor((p.arm_height + 0.5 * arch.bed_thickness) / arch.row_pitch() * (1 + 1e-12)));
  if (rows < 2)
    out.push_back({"arm_height", "arm height " + fmt(p.arm_height) + " m holds " + std::to_string(rows) +
                                     " brick rows; at least 2 are needed"});
  if (!(p.crack_length > 0.0)) out.push_back({"crack_length", "crack length must be positive, got " + fmt(p.crack_length)});
  else if (p.crack_length + 2.0 * arch.period() > p.length)
    out.push_back({"crack_length", "crack length " + fmt(p.crack_length) + " m leaves less than two brick periods of ligament in length " + fmt(p.length) + " m"});
  return out;
}

DcbSpecimen build_dcb(const brick_mortar::Architecture& arch, const DcbParameters& p) {
  throw_if_problems("DCB specimen", check_dcb(arch, p));
  const int arm_rows = static_cast<int>(std::floor((p.arm_height + 0.5 * arch.bed_thickness) / arch.row_pitch() * (1 + 1e-12)));
  DcbSpecimen s;
  s.base.thickness = p.thickness;
  s.base.lattice = brick_mortar::build_running_bond(arch, p.length, 2 * arm_rows * arch.row_pitch() - arch.bed_thickness);
  if (s.base.lattice.rows != 2 * arm_rows) throw std::logic_error("DCB: unexpected row count");
  s.arm_height = arm_rows * arch.row_pitch() - 0.5 * arch.bed_thickness;
  s.base.crack_line_row = arm_rows - 1;
  s.base.crack_length = brick_mortar::cut_bed_joint_crack(s.base.lattice, s.base.crack_line_row, p.crack_length);
  if (s.base.crack_length <= 0.0) throw std::invalid_argument("DCB specimen: the crack cuts no interface");
  const double span = p.load_span > 0.0 ? p.load_span : arch.brick_length;
  const auto& b = s.base.lattice.bricks;
  double best = -1.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.cx[i] < span) (b.row[i] >= arm_rows ? s.base.top_grip : s.base.bottom_grip).push_back(static_cast<int>(i));
    if (b.row[i] == arm_rows && b.cx[i] > best) {
      best = b.cx[i];
      s.anchor = static_cast<int>(i);
    }
  }
  if (s.base.top_grip.empty() || s.base.bottom_grip.empty()) throw std::invalid_argument("DCB specimen: no load bricks");
  return s;
}

brick_mortar::Constraints dcb_constraints(const DcbSpecimen& s, double delta) {
  brick_mortar::Constraints c;
  for (int b : s.base.bottom_grip) {
    c.dofs.push_back(3 * b + 1);
    c.values.push_back(-0.5 * delta);
  }
  for (int b : s.base.top_grip) {
    c.dofs.push_back(3 * b + 1);
    c.values.push_back(0.5 * delta);
  }
  c.dofs.push_back(3 * s.anchor);
  c.values.push_back(0.0);
  return c;
}

brick_mortar::LoadPattern dcb_load_pattern(const DcbSpecimen& s, double delta) {
  const auto bc = dcb_constraints(s, delta);
  brick_mortar::LoadPattern load;
  load.dofs = bc.dofs;
  load.unit_values = bc.values;
  load.unit_displacement = delta;
  load.reaction_weights.assign(bc.dofs.size(), 0.0);
  for (std::size_t k = 0; k < s.base.top_grip.size(); ++k) load.reaction_weights[s.base.bottom_grip.size() + k] = 1.0;
  return load;
}

double dcb_reaction(const DcbSpecimen& s, const std::vector<double>& reactions) {
  double P = 0.0;
  for (std::size_t k = 0; k < s.base.top_grip.size(); ++k) P += reactions[s.base.bottom_grip.size() + k];
  return P;
}

}  // namespace toughness::specimens
