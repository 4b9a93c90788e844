#pragma once
// Reading values out of input JSON, shared by the manifest validator and the `toughness pd` reader: how a
// value is shown in a message, JSON-pointer key escaping, and physical quantities in SI.
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "input/units.hpp"

namespace toughness::studies {

/// A value as an error message shows it ("string \"abc\"", "object {...}", a number), at most 80 chars.
std::string show_json(const nlohmann::json& v);

/// v with `digits` significant digits (%g style): 12 for messages and labels.
std::string number_text(double v, int digits = 12);

/// A key escaped for a JSON pointer (~ -> ~0, / -> ~1).
std::string escape_pointer_key(const std::string& k);

/// Receives one problem: (JSON pointer, what was expected, what was found).
using ErrorSink = std::function<void(const std::string&, const std::string&, const std::string&)>;

/// Largest bare angle accepted (radians, one turn): a bare 30 meant as degrees is an error.
inline constexpr double kMaxBareAngle = 2.0 * 3.14159265358979323846;

/// A quantity at `ptr` in SI: a bare number (SI already) or, for dimensions with units, {"value": x,
/// "unit": "..."}, rounded to 15 significant digits so that one quantity written in different units
/// (60 um, 0.06 mm) gives one double. Reports every problem to `error` and returns nullopt. Range checks
/// are the caller's, except that a bare angle must lie in [-kMaxBareAngle, kMaxBareAngle].
/// Smallest bare (unit-less, so SI) pressure that is not suspicious: moduli and strengths of solids are
/// MPa to TPa, and 4000 written for 4000 MPa reads as 4 kPa.
inline constexpr double kMinPlausibleBarePressure = 1e5;

/// A warning for a bare number of dimension `dim` whose SI magnitude is implausible ("" when none):
/// a positive pressure below kMinPlausibleBarePressure.
std::string implausible_bare_value(const nlohmann::json& v, Dimension dim);

std::optional<double> quantity_to_si(const nlohmann::json& v, Dimension dim, const std::string& ptr,
                                     const ErrorSink& error, bool integer = false);

}  // namespace toughness::studies
