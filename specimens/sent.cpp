#include "sent.hpp"

#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

#include "specimens/format.hpp"

namespace toughness::specimens {

std::vector<SpecimenProblem> check_sent(const brick_mortar::Architecture& arch, const SentParameters& p) {
  std::vector<SpecimenProblem> out;
  if (const auto m = arch.check(); !m.empty()) out.push_back({"architecture", m});
  if (!out.empty()) return out;
  if (!(p.width > 0.0)) out.push_back({"width", "width must be positive, got " + fmt(p.width)});
  if (!(p.height > 0.0)) out.push_back({"height", "height must be positive, got " + fmt(p.height)});
  if (!(p.thickness > 0.0)) out.push_back({"thickness", "thickness must be positive, got " + fmt(p.thickness)});
  if (!out.empty()) return out;
  const double period = arch.period();
  const int rows = static_cast<int>(std::floor((p.height + arch.bed_thickness) / arch.row_pitch() * (1.0 + 1e-12)));
  if (rows < 4)
    out.push_back({"height", "height " + fmt(p.height) + " m holds " + std::to_string(rows) +
                                 " brick rows; at least 4 are needed (row pitch t + h = " + fmt(arch.row_pitch()) +
                                 " m)"});
  if (p.width < 4.0 * period)
    out.push_back(
        {"width", "width " + fmt(p.width) + " m is less than 4 brick periods (L + t1 = " + fmt(period) + " m)"});
  if (!(p.crack_length > 0.0))
    out.push_back({"crack_length", "crack length must be positive, got " + fmt(p.crack_length)});
  else if (p.crack_length + 2.0 * period > p.width)
    out.push_back({"crack_length", "crack length " + fmt(p.crack_length) + " m leaves less than two brick periods (" +
                                       fmt(2.0 * period) + " m) of ligament in width " + fmt(p.width) + " m"});
  return out;
}

BrickSpecimen build_sent(const brick_mortar::Architecture& arch, const SentParameters& p) {
  // parameters
  throw_if_problems("SENT specimen", check_sent(arch, p));
  // outline and lattice
  BrickSpecimen s;
  s.thickness = p.thickness;
  s.lattice = brick_mortar::build_running_bond(arch, p.width, p.height);
  // pre-crack along the mid-height bed joint
  s.crack_line_row = s.lattice.rows / 2 - 1;
  s.crack_length = brick_mortar::cut_bed_joint_crack(s.lattice, s.crack_line_row, p.crack_length);
  if (s.crack_length <= 0.0) throw std::invalid_argument("SENT specimen: the crack cuts no interface");
  // boundary sets
  const auto& rows = s.lattice.particles.row;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i] == 0) s.bottom_grip.push_back(static_cast<int>(i));
    if (rows[i] == s.lattice.rows - 1) s.top_grip.push_back(static_cast<int>(i));
  }
  return s;
}

core::Constraints sent_grip_constraints(const BrickSpecimen& s, double delta) {
  core::Constraints c;
  auto grip = [&](const std::vector<int>& bricks, double v) {
    for (int b : bricks) {
      c.dofs.insert(c.dofs.end(), {3 * b, 3 * b + 1, 3 * b + 2});
      c.values.insert(c.values.end(), {0.0, v, 0.0});
    }
  };
  grip(s.bottom_grip, -0.5 * delta);
  grip(s.top_grip, 0.5 * delta);
  return c;
}

double sent_reaction(const BrickSpecimen& s, const std::vector<double>& reactions) {
  // The top grip's entries follow the bottom grip's, three per brick, v second.
  const std::size_t first = 3 * s.bottom_grip.size();
  double P = 0.0;
  for (std::size_t k = 0; k < s.top_grip.size(); ++k) P += reactions[first + 3 * k + 1];
  return P;
}

core::LoadPattern sent_load_pattern(const BrickSpecimen& s, double delta) {
  const auto bc = sent_grip_constraints(s, delta);
  core::LoadPattern load;
  load.dofs = bc.dofs;
  load.unit_values = bc.values;
  load.unit_displacement = delta;
  load.reaction_weights.assign(bc.dofs.size(), 0.0);
  std::vector<std::uint8_t> top(s.lattice.particles.size(), 0);
  for (int b : s.top_grip) top[static_cast<std::size_t>(b)] = 1;
  for (std::size_t i = 0; i < bc.dofs.size(); ++i)
    if (bc.dofs[i] % 3 == 1 && top[static_cast<std::size_t>(bc.dofs[i] / 3)]) load.reaction_weights[i] = 1.0;
  return load;
}

}  // namespace toughness::specimens
