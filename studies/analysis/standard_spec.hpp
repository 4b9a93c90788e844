#pragma once
// A standard specimen (specimens/standard.hpp) as a resolved case gives it, read once for every particle
// model's case reader (brick_case.cpp, pd_case.cpp). Absent optional keys take StandardParameters' defaults.
#include <nlohmann/json.hpp>

#include "specimens/standard.hpp"

namespace toughness::studies {

/// The K-field's imposed stress intensity when a case gives none [Pa sqrt(m)] (the schema's default).
inline constexpr double kDefaultStressIntensity = 1e6;

struct StandardSpec {
  specimens::StandardParameters parameters;
  bool crack_from_ratio = false;  ///< the crack was given as a_over_w
  double stress_intensity = kDefaultStressIntensity;
};

/// Reads the resolved `specimen` object of a case of a standard type; throws std::invalid_argument for
/// another type. The K-field's crack defaults to specimens::kfield_crack_length.
StandardSpec read_standard_spec(const nlohmann::json& specimen);

}  // namespace toughness::studies
