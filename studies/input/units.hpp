#pragma once
// Physical quantities in manifests: a bare number is SI; {"value": x, "unit": "um"} converts to SI.
#include <optional>
#include <string>
#include <vector>

namespace toughness::studies {

enum class Dimension { dimensionless, length, pressure, energy_per_area, force, angle, stress_intensity };

/// Name of the dimension for messages ("a length").
std::string dimension_phrase(Dimension d);
/// SI unit symbol of the dimension ("m", "Pa", ...).
std::string si_unit(Dimension d);
/// Factor to SI of `unit` in dimension d, or nullopt if the unit is not one of d's.
std::optional<double> unit_factor(Dimension d, const std::string& unit);
/// Accepted unit symbols of d, for error messages.
std::vector<std::string> known_units(Dimension d);

}  // namespace toughness::studies
