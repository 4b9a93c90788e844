#include "analysis/standard_spec.hpp"

#include <stdexcept>
#include <string>

namespace toughness::studies {

StandardSpec read_standard_spec(const nlohmann::json& s) {
  StandardSpec out;
  auto& st = out.parameters;
  const specimens::StandardParameters d;
  const std::string type = s.value("type", std::string(specimens::standard_type_name(d.type)));
  if (!specimens::parse_standard_type(type, st.type)) throw std::invalid_argument("unknown specimen type " + type);
  st.width = s.at("width").get<double>();
  const char* height_key = specimens::standard_type_info(st.type).height_key;
  st.height = *height_key ? s.value(height_key, d.height) : d.height;
  st.span = s.value("span", d.span);
  st.inner_span = s.value("inner_span", d.inner_span);
  st.thickness = s.value("thickness", d.thickness);
  st.orientation = s.value("orientation", d.orientation);
  st.phase_angle = s.value("phase_angle", d.phase_angle);
  st.pinned = s.value("grips", std::string("clamped")) == "pinned";
  out.stress_intensity = s.value("stress_intensity", kDefaultStressIntensity);
  out.crack_from_ratio = s.contains("a_over_w");
  st.crack_length = out.crack_from_ratio ? s.at("a_over_w").get<double>() * st.width : s.value("crack_length", 0.0);
  if (st.type == specimens::StandardType::kfield) st.crack_length = specimens::kfield_crack_length(st);
  return out;
}

}  // namespace toughness::studies
