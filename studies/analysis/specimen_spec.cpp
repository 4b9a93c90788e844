#include "analysis/specimen_spec.hpp"

#include <string>

namespace toughness::studies {

DcbSpec read_dcb_spec(const nlohmann::json& s) {
  DcbSpec out;
  auto& p = out.parameters;
  const specimens::DcbParameters d;
  p.length = s.at("length").get<double>();
  p.arm_height = s.at("arm_height").get<double>();
  p.thickness = s.value("thickness", d.thickness);
  out.crack_from_ratio = s.contains("a_over_h");
  p.crack_length =
      out.crack_from_ratio ? s.at("a_over_h").get<double>() * p.arm_height : s.at("crack_length").get<double>();
  return out;
}

SpecimenSpec read_specimen_spec(const nlohmann::json& s) {
  if (s.value("type", std::string()) == kDcbType) return read_dcb_spec(s);
  return read_standard_spec(s);
}

}  // namespace toughness::studies
