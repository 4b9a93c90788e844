#include "parameter_space.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace toughness::calibration {

ParameterSpace::ParameterSpace(std::vector<FreeParameter> parameters) : parameters_(std::move(parameters)) {
  for (const auto& p : parameters_) {
    if (!std::isfinite(p.lower) || !std::isfinite(p.upper) || !(p.lower < p.upper))
      throw std::invalid_argument(p.pointer + ": expected finite bounds with lower < upper");
    if (p.log_scale && !(p.lower > 0.0))
      throw std::invalid_argument(p.pointer + ": a log-scaled parameter needs a positive lower bound");
  }
}

std::vector<double> ParameterSpace::to_unit(const std::vector<double>& x) const {
  if (x.size() != parameters_.size()) throw std::invalid_argument("parameter vector has the wrong size");
  std::vector<double> u(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto& p = parameters_[i];
    u[i] = p.log_scale ? (std::log(x[i]) - std::log(p.lower)) / (std::log(p.upper) - std::log(p.lower))
                       : (x[i] - p.lower) / (p.upper - p.lower);
  }
  return u;
}

std::vector<double> ParameterSpace::from_unit(const std::vector<double>& u) const {
  if (u.size() != parameters_.size()) throw std::invalid_argument("parameter vector has the wrong size");
  std::vector<double> x(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) {
    const auto& p = parameters_[i];
    const double c = std::clamp(u[i], 0.0, 1.0);
    if (c == 0.0 || c == 1.0) {  // the bounds themselves, exactly
      x[i] = c == 0.0 ? p.lower : p.upper;
      continue;
    }
    x[i] = p.log_scale ? std::exp(std::log(p.lower) + c * (std::log(p.upper) - std::log(p.lower)))
                       : p.lower + c * (p.upper - p.lower);
  }
  return x;
}

}  // namespace toughness::calibration
