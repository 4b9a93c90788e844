// Manifest parsing, validation errors (with their JSON paths), sweep expansion and case ids.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "campaign/manifest.hpp"

using namespace toughness::studies;

namespace {

json base() {
  return json::parse(R"({
    "campaign": {"name": "t"},
    "materials": [{"name": "m", "brick": {"length": {"value": 5, "unit": "um"}, "thickness": {"value": 0.5, "unit": "um"}},
                   "mortar": {"youngs_modulus": {"value": 4, "unit": "GPa"}, "poisson_ratio": 0.35,
                              "bed_thickness": {"value": 25, "unit": "nm"}}}],
    "specimens": [{"name": "s", "type": "sent", "width": {"value": 60, "unit": "um"},
                   "height": {"value": 10, "unit": "um"}, "a_over_w": 0.3}],
    "loading": {"opening": {"value": 10, "unit": "nm"}}
  })");
}

std::vector<Diagnostic> errors_of(const json& j) {
  try {
    parse_manifest(j.dump(), "test.json");
  } catch (const InputError& e) {
    return e.diagnostics();
  }
  return {};
}

bool has_pointer(const std::vector<Diagnostic>& d, const std::string& ptr) {
  return std::any_of(d.begin(), d.end(), [&](const Diagnostic& x) { return x.pointer == ptr; });
}

}  // namespace

TEST(Manifest, ValidBaseResolvesUnitsAndDefaults) {
  const Manifest m = parse_manifest(base().dump(), "test.json");
  ASSERT_EQ(m.cases.size(), 1u);
  const json& p = m.cases[0].parameters;
  EXPECT_DOUBLE_EQ(p["material"]["brick"]["length"].get<double>(), 5e-6);
  EXPECT_DOUBLE_EQ(p["material"]["mortar"]["youngs_modulus"].get<double>(), 4e9);
  // head_thickness defaults to bed_thickness, overlap to 0.5, thickness to 1 m, solver to linear/2 points
  EXPECT_DOUBLE_EQ(p["material"]["mortar"]["head_thickness"].get<double>(), 25e-9);
  EXPECT_DOUBLE_EQ(p["material"]["overlap"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(p["specimen"]["thickness"].get<double>(), 1.0);
  EXPECT_EQ(p["solver"]["type"], "linear");
  EXPECT_EQ(p["solver"]["gauss_points"], 2);
  EXPECT_EQ(m.name, "t");
}

TEST(Manifest, CartesianAndRangeCounts) {
  json j = base();
  j["specimens"][0]["a_over_w"] = json::parse(R"({"range": {"start": 0.2, "stop": 0.5, "num": 4}})");
  j["materials"][0]["overlap"] = json::parse(R"({"sweep": [0.3, 0.5, 0.7]})");
  j["loading"]["opening"] = json::parse(R"({"sweep": [1e-9, 2e-9]})");
  const Manifest m = parse_manifest(j.dump(), "t.json");
  EXPECT_EQ(m.cases.size(), 4u * 3u * 2u);
  EXPECT_EQ(m.swept_parameters.size(), 3u);
  // first sweep slowest, last fastest
  EXPECT_DOUBLE_EQ(m.cases[0].parameters["material"]["overlap"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(m.cases[1].parameters["loading"]["opening"].get<double>(), 2e-9);
  EXPECT_NEAR(m.cases[2].parameters["specimen"]["a_over_w"].get<double>(), 0.3, 1e-15);
  // a second specimen multiplies
  j["specimens"].push_back(j["specimens"][0]);
  j["specimens"][1]["name"] = "s2";
  EXPECT_EQ(parse_manifest(j.dump(), "t.json").cases.size(), 2u * 4u * 3u * 2u);
}

TEST(Manifest, ZipGroupAdvancesTogether) {
  json j = base();
  j["specimens"][0]["a_over_w"] = json::parse(R"({"sweep": [0.2, 0.3, 0.4], "zip": "g"})");
  j["specimens"][0]["height"] = json::parse(R"({"sweep": [1e-5, 1.2e-5, 1.4e-5], "zip": "g"})");
  const Manifest m = parse_manifest(j.dump(), "t.json");
  ASSERT_EQ(m.cases.size(), 3u);
  EXPECT_DOUBLE_EQ(m.cases[2].parameters["specimen"]["height"].get<double>(), 1.4e-5);
  EXPECT_DOUBLE_EQ(m.cases[2].parameters["specimen"]["a_over_w"].get<double>(), 0.4);
  j["specimens"][0]["height"]["sweep"].push_back(1.6e-5);
  const auto d = errors_of(j);
  // the mismatch is reported at the later member of the group, naming the earlier one
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].pointer, "/specimens/0/a_over_w");
  EXPECT_NE(d[0].expected.find("/specimens/0/height"), std::string::npos) << d[0].message();
}

TEST(Manifest, SweepItemErrorNamesItsPath) {
  json j = base();
  j["specimens"][0].erase("a_over_w");
  j["specimens"][0]["crack_length"] = json::parse(R"({"sweep": [1e-5, 2e-5, {"value": -3, "unit": "um"}]})");
  const auto d = errors_of(j);
  ASSERT_FALSE(d.empty());
  EXPECT_TRUE(has_pointer(d, "/specimens/0/crack_length/sweep/2"));
  EXPECT_NE(d[0].message().find("test.json: /specimens/0/crack_length/sweep/2: expected a positive length"),
            std::string::npos)
      << d[0].message();
}

TEST(Manifest, UnknownKeySuggestsNearest) {
  json j = base();
  j["specimens"][0]["widht"] = 1.0;
  const auto d = errors_of(j);
  ASSERT_TRUE(has_pointer(d, "/specimens/0/widht"));
  const auto it =
      std::find_if(d.begin(), d.end(), [](const Diagnostic& x) { return x.pointer == "/specimens/0/widht"; });
  EXPECT_NE(it->found.find("did you mean \"width\""), std::string::npos) << it->found;
  j = base();
  j["loadng"] = json::object();
  EXPECT_TRUE(has_pointer(errors_of(j), "/loadng"));
}

TEST(Manifest, RejectsNonFiniteNegativeAndEmpty) {
  json j = base();
  j["materials"][0]["brick"]["length"] = -5e-6;               // negative size
  j["materials"][0]["mortar"]["poisson_ratio"] = "NaN";       // not a number
  j["loading"]["opening"] = json::parse(R"({"sweep": []})");  // empty sweep
  j["materials"][0]["overlap"] = 1.5;                         // outside (0, 1)
  j["specimens"][0]["height"] = 1e-5;
  std::string text = j.dump();
  const auto d = errors_of(j);
  // all reported at once
  EXPECT_TRUE(has_pointer(d, "/materials/0/brick/length"));
  EXPECT_TRUE(has_pointer(d, "/materials/0/mortar/poisson_ratio"));
  EXPECT_TRUE(has_pointer(d, "/loading/opening/sweep"));
  EXPECT_TRUE(has_pointer(d, "/materials/0/overlap"));
  // overflowing literal parses to infinity and must be rejected
  const auto pos = text.find("\"height\":1e-05");
  ASSERT_NE(pos, std::string::npos) << text;
  text.replace(pos, std::string("\"height\":1e-05").size(), "\"height\":1e999");
  try {
    parse_manifest(text, "t.json");
    ADD_FAILURE() << "infinite height accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("overflow"), std::string::npos) << e.what();
  }
}

TEST(Manifest, UnitsAndTypes) {
  json j = base();
  j["materials"][0]["brick"]["length"] = json::parse(R"({"value": 5, "unit": "inch"})");
  j["specimens"][0]["type"] = "sentt";
  const auto d = errors_of(j);
  EXPECT_TRUE(has_pointer(d, "/materials/0/brick/length/unit"));
  EXPECT_TRUE(has_pointer(d, "/specimens/0/type"));
}

TEST(Manifest, CrossFieldChecksPointAtTheSweepItem) {
  json j = base();
  j["specimens"][0]["a_over_w"] = json::parse(R"({"sweep": [0.3, 0.95]})");  // 0.95 W leaves no ligament
  const auto d = errors_of(j);
  EXPECT_TRUE(has_pointer(d, "/specimens/0/a_over_w/sweep/1")) << (d.empty() ? "none" : d[0].message());
  j = base();
  j["specimens"][0]["crack_length"] = 1e-5;  // both crack_length and a_over_w
  EXPECT_TRUE(has_pointer(errors_of(j), "/specimens/0"));
}

TEST(Manifest, DuplicateCasesAreErrors) {
  json j = base();
  j["specimens"][0]["a_over_w"] = json::parse(R"({"sweep": [0.3, 0.3]})");
  EXPECT_FALSE(errors_of(j).empty());
}

TEST(Manifest, SyntaxErrorGivesLine) {
  try {
    parse_manifest("{\n  \"campaign\": {\"name\": \"x\"},\n  oops\n}", "bad.json");
    FAIL();
  } catch (const InputError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u);
    EXPECT_NE(e.diagnostics()[0].found.find("line 3"), std::string::npos) << e.diagnostics()[0].found;
  }
}

TEST(CaseId, StableAndSensitive) {
  const Manifest a = parse_manifest(base().dump(), "t.json");
  const Manifest b = parse_manifest(base().dump(2), "other.json");  // formatting and file do not matter
  EXPECT_EQ(a.cases[0].id, b.cases[0].id);
  EXPECT_EQ(a.cases[0].id.size(), 16u);
  // the same value written in other units is the same case
  json u = base();
  u["specimens"][0]["width"] = json::parse(R"({"value": 0.06, "unit": "mm"})");
  EXPECT_EQ(parse_manifest(u.dump(), "t.json").cases[0].id, a.cases[0].id);
  // any parameter change gives a new id
  for (const char* ptr : {"/materials/0/overlap", "/specimens/0/a_over_w", "/loading/opening/value"}) {
    json c = base();
    const json::json_pointer jp(ptr);
    c[jp] = c.contains(jp) ? c[jp].get<double>() * 1.01 : 0.51;
    EXPECT_NE(parse_manifest(c.dump(), "t.json").cases[0].id, a.cases[0].id) << ptr;
  }
}

TEST(Manifest, NestingDeeperThanTheCapIsAnInputError) {
  for (const std::size_t depth : {kMaxJsonDepth + 1, std::size_t{100000}}) {
    const std::string text = std::string(depth, '[') + std::string(depth, ']');
    try {
      parse_manifest(text, "deep.json");
      ADD_FAILURE() << "depth " << depth << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("levels of nested"), std::string::npos) << e.what();
    }
  }
  // at the cap the document parses (and is then refused only for not being a manifest)
  const std::string ok = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  EXPECT_NO_THROW(parse_json_text(ok, "ok.json"));
}

TEST(Manifest, RangeCountsOutsideTheLimitAreRefused) {
  for (const char* num : {"18446744073709551616", "1e9", "-1", "2.5", "100001"}) {
    json j = base();
    j["specimens"][0]["a_over_w"] =
        json::parse(std::string(R"({"range": {"start": 0.2, "stop": 0.6, "num": )") + num + "}}");
    EXPECT_TRUE(has_pointer(errors_of(j), "/specimens/0/a_over_w/range/num")) << num;
  }
}

TEST(Manifest, TheCaseCountMatchesTheExpansionAndIsCappedBeforeIt) {
  json j = base();
  j["materials"].push_back(j["materials"][0]);
  j["materials"][1]["name"] = "m2";
  j["specimens"][0]["height"] = json::parse(R"({"sweep": [1e-5, 1.2e-5, 1.4e-5], "zip": "size"})");
  j["specimens"][0]["width"] = json::parse(R"({"sweep": [6e-5, 7e-5, 8e-5], "zip": "size"})");
  j["specimens"][0]["a_over_w"] = json::parse(R"({"sweep": [0.3, 0.4]})");
  EXPECT_EQ(parse_manifest(j.dump(), "t.json", 12).cases.size(), 12u);  // 2 materials x 3 (zip) x 2
  try {
    parse_manifest(j.dump(), "t.json", 11);
    ADD_FAILURE() << "12 cases accepted under a cap of 11";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at most 11 cases"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("found 12 cases"), std::string::npos) << e.what();
  }
}

namespace {

/// A manifest with a swept bed thickness that head_thickness follows by default, a zip group, two
/// materials and a swept opening: every kind of slot the expansion overwrites.
json slotted() {
  json j = base();
  j["materials"][0]["mortar"]["bed_thickness"] = json::parse(R"({"sweep": [20e-9, 25e-9, 30e-9]})");
  j["materials"].push_back(j["materials"][0]);
  j["materials"][1]["name"] = "m2";
  j["materials"][1]["overlap"] = 0.4;
  j["specimens"][0]["height"] = json::parse(R"({"sweep": [10e-6, 12e-6], "zip": "z"})");
  j["specimens"][0]["a_over_w"] = json::parse(R"({"sweep": [0.3, 0.35], "zip": "z"})");
  j["loading"]["opening"] = json::parse(R"({"sweep": [1e-8, 2e-8]})");
  return j;
}

}  // namespace

TEST(Manifest, CaseIdsFromTheDumpPiecesEqualTheFullDumpHash) {
  // the expansion hashes fixed pieces of the dump and the swept values; case_id dumps the whole tree
  json j = slotted();
  const Manifest m = parse_manifest(j.dump(), "t.json");
  ASSERT_EQ(m.cases.size(), 2u * 3u * 2u * 2u);
  std::set<std::string> ids;
  for (const auto& c : m.cases) {
    EXPECT_EQ(c.id, case_id(c.parameters)) << c.label();
    EXPECT_EQ(c.parameters["material"]["mortar"]["head_thickness"],
              c.parameters["material"]["mortar"]["bed_thickness"]);
    ids.insert(c.id);
  }
  EXPECT_EQ(ids.size(), m.cases.size());
  // a name that holds the expansion's slot marker takes the whole-dump path, with the same ids
  j["materials"][0]["name"] = "\u0001slot 0\u0001";
  const Manifest odd = parse_manifest(j.dump(), "t.json");
  for (const auto& c : odd.cases) EXPECT_EQ(c.id, case_id(c.parameters)) << c.label();
}

TEST(Manifest, CountingChecksLikeKeepingWithoutKeepingTheCases) {
  const json j = slotted();
  const Manifest kept = parse_manifest(j.dump(), "t.json");
  const Manifest counted = parse_manifest(j.dump(), "t.json", kMaxCases, CaseList::count);
  EXPECT_EQ(counted.case_count, kept.cases.size());
  EXPECT_EQ(kept.case_count, kept.cases.size());
  EXPECT_TRUE(counted.cases.empty());
  EXPECT_EQ(counted.swept_parameters, kept.swept_parameters);
  json bad = j;
  bad["specimens"][0]["a_over_w"] = json::parse(R"({"sweep": [0.3, 1.2], "zip": "z"})");
  std::string keep_msg, count_msg;
  try {
    parse_manifest(bad.dump(), "t.json");
  } catch (const InputError& e) {
    keep_msg = e.what();
  }
  try {
    parse_manifest(bad.dump(), "t.json", kMaxCases, CaseList::count);
  } catch (const InputError& e) {
    count_msg = e.what();
  }
  EXPECT_FALSE(keep_msg.empty());
  EXPECT_EQ(count_msg, keep_msg);
}

TEST(Manifest, ProblemsAreListedUpToACapThenCounted) {
  // 2000 cases, each with its own crack length beyond the width: one distinct problem per case
  json j = base();
  j["specimens"][0]["crack_length"] = json::parse(R"({"range": {"start": 61, "stop": 80, "num": 2000, "unit": "um"}})");
  j["specimens"][0].erase("a_over_w");
  std::vector<Diagnostic> d;
  try {
    parse_manifest(j.dump(), "t.json", kMaxCases, CaseList::count);
  } catch (const InputError& e) {
    d = e.diagnostics();
  }
  ASSERT_EQ(d.size(), 101u);
  EXPECT_NE(d.front().found.find("case 0:"), std::string::npos) << d.front().message();
  EXPECT_EQ(d.back().expected, "at most 100 problems listed");
  EXPECT_EQ(d.back().found, "1900 more");
}
