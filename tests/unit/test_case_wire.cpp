// The task farm's messages: a case and a result survive encoding bit for bit, and a damaged message is
// refused with WireError instead of being read as something else.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "campaign/case_wire.hpp"

namespace toughness::studies {
namespace {

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

/// A result with every kind of value the store writes, the awkward doubles included.
CaseResult awkward_result() {
  CaseResult r;
  r.id = "00ff12ab34cd56ef";
  r.index = 207;
  r.status = "failed";
  r.message = "non-finite result G_init = nan: \"quoted\" \u00e9";
  r.parameters = {{"material", {{"name", "m"}, {"E", 4e9}}}, {"list", {1, -2, 3.5}}};
  r.wall_time = 1.0 / 3.0;
  r.set("G_init", 12.345678901234567, "J/m^2");
  r.set("tiny", std::numeric_limits<double>::denorm_min(), "1");
  r.set("neg_zero", -0.0, "1");
  r.set("nan", -std::numeric_limits<double>::quiet_NaN(), "1");
  r.set("inf", -std::numeric_limits<double>::infinity(), "1");
  r.solver_stats = {{"iterations", 17}, {"tangent", "condensed"}};
  const double payload_nan = std::bit_cast<double>(std::uint64_t{0x7ff8dead0000beefULL});
  r.curves.push_back({"lambda", "1", {0.0, 0.1, 1e-300, payload_nan, -0.0, 3.0000000000000004}});
  r.curves.push_back({"empty", "m", {}});
  r.err.push_back({"G_energy", "J/m^2", {1.5, 2.5}});
  r.fields.push_back({"damage", "1", std::vector<double>(1000, 0.25)});
  r.events.push_back({"step", "", {1, 2, 3}});
  return r;
}

void expect_same_columns(const std::vector<Column>& a, const std::vector<Column>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].name, b[k].name);
    EXPECT_EQ(a[k].unit, b[k].unit);
    ASSERT_EQ(a[k].values.size(), b[k].values.size());
    for (std::size_t i = 0; i < a[k].values.size(); ++i) EXPECT_EQ(bits(a[k].values[i]), bits(b[k].values[i]));
  }
}

TEST(CaseWire, ResultRoundTripsBitForBit) {
  const CaseResult r = awkward_result();
  std::uint64_t tag = 0;
  double seconds = 0.0;
  const CaseResult back = decode_result(encode_result(r, 0xfedcba9876543210ULL, 2.75), tag, seconds);
  EXPECT_EQ(tag, 0xfedcba9876543210ULL);
  EXPECT_EQ(seconds, 2.75);
  EXPECT_EQ(back.id, r.id);
  EXPECT_EQ(back.index, r.index);
  EXPECT_EQ(back.status, r.status);
  EXPECT_EQ(back.message, r.message);
  EXPECT_EQ(back.parameters.dump(), r.parameters.dump());
  EXPECT_EQ(bits(back.wall_time), bits(r.wall_time));
  for (const auto& [k, v] : r.summary.items())
    EXPECT_EQ(bits(back.summary.at(k).get<double>()), bits(v.get<double>())) << k;
  EXPECT_EQ(back.units, r.units);
  EXPECT_EQ(back.solver_stats, r.solver_stats);
  expect_same_columns(back.curves, r.curves);
  expect_same_columns(back.err, r.err);
  expect_same_columns(back.solves, r.solves);
  expect_same_columns(back.fields, r.fields);
  expect_same_columns(back.events, r.events);
}

TEST(CaseWire, CaseRoundTrips) {
  CaseSpec c;
  c.index = 12;
  c.id = "abc";
  c.parameters = {{"specimen", {{"width", 8e-5}, {"type", "sent"}}}, {"solver", {{"type", "linear"}}}};
  std::uint64_t tag = 0;
  const CaseSpec back = decode_case(encode_case(c, 42), tag);
  EXPECT_EQ(tag, 42u);
  EXPECT_EQ(back.index, 12u);
  EXPECT_EQ(back.id, "abc");
  EXPECT_EQ(back.parameters.dump(), c.parameters.dump());
}

TEST(CaseWire, DamagedMessagesAreRefused) {
  const Bytes good = encode_result(awkward_result(), 1, 0.0);
  std::uint64_t tag = 0;
  double seconds = 0.0;
  EXPECT_THROW(decode_result(Bytes(good.begin(), good.begin() + static_cast<long>(good.size() / 2)), tag, seconds),
               WireError);
  EXPECT_THROW(decode_result(Bytes{}, tag, seconds), WireError);
  EXPECT_THROW(decode_result(encode_case(CaseSpec{}, 3), tag, seconds), WireError);  // a case is not a result
  EXPECT_THROW(decode_case(Bytes{0x81, 0xa3, 't', 'a', 'g'}, tag), WireError);       // a map cut short
}

}  // namespace
}  // namespace toughness::studies
