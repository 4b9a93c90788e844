#include "input/units.hpp"

#include <numbers>
#include <utility>

namespace toughness::studies {

namespace {
using Table = std::vector<std::pair<std::string, double>>;

const Table& table(Dimension d) {
  static const Table none{};
  static const Table length{{"m", 1.0},   {"cm", 1e-2}, {"mm", 1e-3},    {"um", 1e-6},
                            {"µm", 1e-6}, {"nm", 1e-9}, {"micron", 1e-6}};
  static const Table pressure{{"Pa", 1.0}, {"kPa", 1e3}, {"MPa", 1e6}, {"GPa", 1e9}, {"N/m^2", 1.0}};
  static const Table energy{{"J/m^2", 1.0}, {"J/m2", 1.0}, {"N/m", 1.0}, {"kJ/m^2", 1e3}, {"mJ/m^2", 1e-3}};
  static const Table force{{"N", 1.0}, {"mN", 1e-3}, {"uN", 1e-6}, {"kN", 1e3}};
  static const Table angle{{"rad", 1.0}, {"deg", std::numbers::pi / 180.0}};
  static const Table intensity{{"Pa*m^0.5", 1.0}, {"kPa*m^0.5", 1e3}, {"MPa*m^0.5", 1e6}, {"MPa*sqrt(m)", 1e6}};
  switch (d) {
    case Dimension::length:
      return length;
    case Dimension::pressure:
      return pressure;
    case Dimension::energy_per_area:
      return energy;
    case Dimension::force:
      return force;
    case Dimension::angle:
      return angle;
    case Dimension::stress_intensity:
      return intensity;
    default:
      return none;
  }
}
}  // namespace

std::string dimension_phrase(Dimension d) {
  switch (d) {
    case Dimension::length:
      return "a length";
    case Dimension::pressure:
      return "a stress or modulus";
    case Dimension::energy_per_area:
      return "an energy per area";
    case Dimension::force:
      return "a force";
    case Dimension::angle:
      return "an angle";
    case Dimension::stress_intensity:
      return "a stress intensity";
    default:
      return "a number";
  }
}

std::string si_unit(Dimension d) {
  switch (d) {
    case Dimension::length:
      return "m";
    case Dimension::pressure:
      return "Pa";
    case Dimension::energy_per_area:
      return "J/m^2";
    case Dimension::force:
      return "N";
    case Dimension::angle:
      return "rad";
    case Dimension::stress_intensity:
      return "Pa*m^0.5";
    default:
      return "1";
  }
}

std::optional<double> unit_factor(Dimension d, const std::string& unit) {
  for (const auto& [name, f] : table(d))
    if (name == unit) return f;
  return std::nullopt;
}

std::vector<std::string> known_units(Dimension d) {
  std::vector<std::string> out;
  for (const auto& e : table(d)) out.push_back(e.first);
  return out;
}

}  // namespace toughness::studies
