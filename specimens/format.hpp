#pragma once
// Numbers in specimen error messages: six significant digits.
#include <sstream>
#include <string>

namespace toughness::specimens {

inline std::string fmt(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

}  // namespace toughness::specimens
