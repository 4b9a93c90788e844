#pragma once
// The specimen of a resolved case, typed: a standard specimen (specimens::standard_types(), read by
// read_standard_spec) or a DCB. The case readers turn the manifest's specimen type into this variant once;
// the studies then branch on the alternative (and a standard specimen's StandardType), never on the name.
#include <nlohmann/json.hpp>
#include <variant>

#include "analysis/standard_spec.hpp"
#include "specimens/dcb.hpp"

namespace toughness::studies {

/// The DCB's specimen type in a manifest: the one type beside the standard ones.
inline constexpr const char* kDcbType = "dcb";

struct DcbSpec {
  specimens::DcbParameters parameters;
  bool crack_from_ratio = false;  ///< the crack was given as a_over_h
};

/// A case's specimen. Default-constructed: the default standard specimen (StandardParameters' type).
using SpecimenSpec = std::variant<StandardSpec, DcbSpec>;

/// Reads the resolved `specimen` object of a DCB case. Absent optional keys take DcbParameters' defaults.
DcbSpec read_dcb_spec(const nlohmann::json& specimen);

/// Reads the resolved `specimen` object of a case: a DCB when its type is kDcbType, otherwise a standard
/// specimen (read_standard_spec, which throws std::invalid_argument for an unknown type).
SpecimenSpec read_specimen_spec(const nlohmann::json& specimen);

}  // namespace toughness::studies
