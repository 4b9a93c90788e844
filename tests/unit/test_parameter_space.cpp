#include <gtest/gtest.h>

#include <stdexcept>

#include "calibration/parameter_space.hpp"

using namespace toughness::calibration;

TEST(ParameterSpace, RoundTripLinearAndLog) {
  const ParameterSpace s({{"/a", 1.0, 3.0, false}, {"/b", 1e6, 1e9, true}});
  const std::vector<double> x{2.5, 1e7};
  const auto u = s.to_unit(x);
  EXPECT_DOUBLE_EQ(u[0], 0.75);
  EXPECT_NEAR(u[1], 1.0 / 3.0, 1e-14);
  const auto back = s.from_unit(u);
  EXPECT_NEAR(back[0], 2.5, 1e-14);
  EXPECT_NEAR(back[1], 1e7, 1e-6);
  EXPECT_DOUBLE_EQ(s.from_unit({-1.0, 2.0})[1], 1e9);  // clamped
}

TEST(ParameterSpace, RejectsBadBounds) {
  EXPECT_THROW(ParameterSpace({{"/a", 2.0, 1.0, false}}), std::invalid_argument);
  EXPECT_THROW(ParameterSpace({{"/a", 0.0, 1.0, true}}), std::invalid_argument);
}
