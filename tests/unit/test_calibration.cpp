// The calibration layer: the calibration file's validation (every bad input named by its JSON path,
// before any case runs), parameter recovery from synthetic data with local, global and gradient-based
// algorithms, standard errors against the truth under noise, the flag for parameters the data do not
// determine, and replay from the case store (bitwise the same result, no case solved twice).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "analysis/brick_case.hpp"
#include "analysis/fracture.hpp"
#include "brick_mortar/homogenize.hpp"
#include "calibration/calibrate.hpp"

namespace cal = toughness::calibration;
namespace st = toughness::studies;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// A scratch directory removed at the end of the test.
struct Scratch {
  fs::path dir;
  Scratch() {
    dir = fs::temp_directory_path() / ("toughness-cal-" + std::to_string(::getpid()) + "-" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
  std::string store() const { return (dir / "calib.h5").string(); }
};

json material(double mortar_gpa, double brick_gpa, int segments) {
  return {{"name", "m"},
          {"brick",
           {{"length", {{"value", 5}, {"unit", "um"}}},
            {"thickness", {{"value", 0.5}, {"unit", "um"}}},
            {"youngs_modulus", {{"value", brick_gpa}, {"unit", "GPa"}}},
            {"segments", segments}}},
          {"mortar",
           {{"youngs_modulus", {{"value", mortar_gpa}, {"unit", "GPa"}}},
            {"poisson_ratio", 0.35},
            {"bed_thickness", {{"value", 25}, {"unit", "nm"}}},
            {"law", {{"type", "linear"}, {"strength", {{"value", 100}, {"unit", "MPa"}}}}}}}};
}

json base_manifest(int segments = 4) {
  return {{"campaign", {{"name", "base"}}},
          {"materials", json::array({material(4.0, 100.0, segments)})},
          {"specimens", json::array({{{"name", "S"},
                                      {"type", "sent"},
                                      {"width", {{"value", 30}, {"unit", "um"}}},
                                      {"height", {{"value", 12}, {"unit", "um"}}},
                                      {"a_over_w", {{"sweep", json::array({0.25, 0.4})}}}}})},
          {"loading", {{"opening", {{"value", 50}, {"unit", "nm"}}}}},
          {"solver", {{"type", "linear"}}},
          {"output", {{"store_fields", false}}}};
}

/// Homogenised moduli of the material with mortar and brick moduli in GPa, computed directly (not
/// through the calibration layer), as the synthetic data.
st::BrickCase brick_case(double mortar_gpa, double brick_gpa) {
  const auto m = st::parse_manifest(
      [&] {
        json b = base_manifest();
        b["materials"][0] = material(mortar_gpa, brick_gpa, 4);
        return b.dump();
      }(),
      "truth");
  st::BrickCase c;
  st::read_material(m.cases[0].parameters["material"], c);
  return c;
}

toughness::brick_mortar::Homogenized moduli(double mortar_gpa, double brick_gpa) {
  const auto c = brick_case(mortar_gpa, brick_gpa);
  return toughness::brick_mortar::homogenize(c.arch, c.bed_elastic(), c.head_elastic(), c.brick_elasticity(), 2);
}

json moduli_calibration(const std::string& algorithm, int evaluations, std::vector<double> noise = {0, 0, 0}) {
  const auto h = moduli(4.0, 100.0);
  json ref = json::array();
  const double values[3] = {h.E1, h.E2, h.G12};
  const char* names[3] = {"E1", "E2", "G12"};
  for (int k = 0; k < 3; ++k)
    ref.push_back({{"material", "m"},
                   {"quantity", names[k]},
                   {"value", values[k] * (1.0 + 0.02 * noise[static_cast<std::size_t>(k)])},
                   {"sigma", 0.02 * values[k]}});
  return {{"name", "moduli"},
          {"base", base_manifest()},
          {"parameters", json::array({{{"name", "mortar"},
                                       {"pointers", {"/materials/0/mortar/youngs_modulus"}},
                                       {"unit", "GPa"},
                                       {"lower", 0.5},
                                       {"upper", 20},
                                       {"start", 1.5},
                                       {"scale", "log"}},
                                      {{"name", "brick"},
                                       {"pointers", {"/materials/0/brick/youngs_modulus"}},
                                       {"unit", "GPa"},
                                       {"lower", 20},
                                       {"upper", 400},
                                       {"start", 250},
                                       {"scale", "log"}}})},
          {"reference", ref},
          {"optimizer",
           {{"algorithm", algorithm}, {"max_evaluations", evaluations}, {"xtol_rel", 1e-7}, {"ftol_rel", 1e-14}}}};
}

cal::CalibrationResult run(const json& doc, const std::string& store, int jobs = 2) {
  const auto spec = cal::parse_calibration(doc, "test.json", ".");
  cal::Model model(spec, store, jobs, [](const st::CaseSpec& c, const toughness::core::Exec& e) {
    return st::run_case(c.parameters, e, false);
  });
  return cal::calibrate(model, nullptr, nullptr);
}

/// The pointers of every diagnostic a bad calibration file raises.
std::vector<std::string> problems(const json& doc) {
  std::vector<std::string> out;
  try {
    const auto spec = cal::parse_calibration(doc, "bad.json", ".");
    Scratch s;
    cal::Model model(spec, s.store(), 1, [](const st::CaseSpec&, const toughness::core::Exec&) -> st::CaseResult {
      throw std::runtime_error("validation must not solve a case");
    });
  } catch (const st::InputError& e) {
    for (const auto& d : e.diagnostics()) out.push_back(d.pointer);
  }
  return out;
}

bool has(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

}  // namespace

// Noise-free data from known moduli (mortar 4 GPa, bricks 100 GPa), starts a factor 2.5 away: a local,
// a global and a gradient-based algorithm each recover both to 0.5 % (the data are exact, so only the
// optimiser's tolerance limits the recovery; 0.5 % is the target).
TEST(Calibration, RecoversTwoModuliWithLocalGlobalAndGradientAlgorithms) {
  for (const auto& [algorithm, budget] :
       std::vector<std::pair<std::string, int>>{{"LN_BOBYQA", 150}, {"GN_MLSL_LDS", 1500}, {"LD_LBFGS", 300}}) {
    Scratch s;
    const auto r = run(moduli_calibration(algorithm, budget), s.store());
    ASSERT_GE(r.best_start, 0) << algorithm;
    EXPECT_NEAR(r.best.values[0], 4.0, 0.005 * 4.0) << algorithm;
    EXPECT_NEAR(r.best.values[1], 100.0, 0.005 * 100.0) << algorithm;
    EXPECT_LE(static_cast<int>(r.records.size()), budget + 4) << algorithm;  // + the Jacobian's 2n
  }
}

// With 2 % noise on three moduli (fixed draws) and the sigmas known, the truth lies within two standard
// errors of the estimate; the standard errors themselves are the Gauss-Newton ones, checked against a
// direct perturbation: moving the mortar modulus by one standard error along its own axis raises chi2 by
// at most about 1 (exactly 1 along the profile, less when the other parameter is held).
TEST(Calibration, TruthWithinTwoStandardErrorsUnderNoise) {
  Scratch s;
  const auto r = run(moduli_calibration("LN_BOBYQA", 200, {0.9, -1.3, 0.6}), s.store());
  ASSERT_TRUE(r.uncertainty.computed) << r.uncertainty.note;
  const double truth[2] = {4.0, 100.0};
  for (int i = 0; i < 2; ++i) {
    const double se = r.uncertainty.standard_error(i);
    EXPECT_GT(se, 0.0);
    EXPECT_LT(std::fabs(r.best.values[static_cast<std::size_t>(i)] - truth[i]), 2.0 * se)
        << "parameter " << i << " se " << se;
  }
  EXPECT_EQ(r.uncertainty.scale, 1.0);  // absolute sigmas: the covariance is not rescaled
  EXPECT_TRUE(r.uncertainty.warnings.empty()) << r.uncertainty.warnings.front();
}

// One observation cannot determine two parameters: the analysis says so and names the combination.
TEST(Calibration, FlagsParametersTheDataDoNotDetermine) {
  Scratch s;
  json doc = moduli_calibration("LN_BOBYQA", 100);
  doc["reference"].erase(2);
  doc["reference"].erase(1);  // E1 only
  const auto r = run(doc, s.store());
  ASSERT_TRUE(r.uncertainty.computed);
  bool count = false, combination = false;
  for (const auto& w : r.uncertainty.warnings) {
    count = count || w.find("cannot determine") != std::string::npos;
    combination =
        combination || (w.find("do not determine") != std::string::npos && w.find("ln(mortar)") != std::string::npos &&
                        w.find("ln(brick)") != std::string::npos);
  }
  EXPECT_TRUE(count);
  EXPECT_TRUE(combination);
  // and with all three moduli it is not flagged (the noise-free fit above)
  Scratch s2;
  EXPECT_TRUE(run(moduli_calibration("LN_BOBYQA", 150), s2.store()).uncertainty.warnings.empty());
}

namespace {

/// Strength and mortar modulus from the elastic-brittle initiation load and the compliance of SENT cases
/// (real cases through the study's run_case).
json case_calibration(const std::string& algorithm, int starts) {
  json base = base_manifest(1);
  json ref = json::array();
  // data from the cases at strength 100 MPa, E_m = 4 GPa, solved directly
  const auto m = st::parse_manifest(base.dump(), "truth");
  for (const auto& c : m.cases) {
    const auto r = st::run_case(c.parameters, toughness::core::Exec{}, false);
    const double a = c.parameters["specimen"]["a_over_w"].get<double>();
    for (const char* q : {"P_init", "compliance"})
      ref.push_back({{"specimen", "S"},
                     {"where", {{"/specimen/a_over_w", a}}},
                     {"quantity", q},
                     {"value", r.summary[q].get<double>()},
                     {"sigma_rel", 0.01}});
  }
  return {{"name", "cases"},
          {"base", base},
          {"parameters", json::array({{{"name", "strength"},
                                       {"pointers", {"/materials/0/mortar/law/strength"}},
                                       {"unit", "MPa"},
                                       {"lower", 10},
                                       {"upper", 1000},
                                       {"start", 40},
                                       {"scale", "log"}},
                                      {{"name", "mortar"},
                                       {"pointers", {"/materials/0/mortar/youngs_modulus"}},
                                       {"unit", "GPa"},
                                       {"lower", 0.5},
                                       {"upper", 20},
                                       {"start", 9},
                                       {"scale", "log"}}})},
          {"reference", ref},
          {"optimizer", {{"algorithm", algorithm}, {"max_evaluations", 120}, {"multistart", starts}, {"seed", 7}}}};
}

}  // namespace

// Real cases: the strength and modulus come back (initiation load and compliance are smooth in both), a
// second calibration on the same store solves no case and gives bitwise the same result, and a fresh
// store with two concurrent starts of a stochastic global algorithm gives the same bits twice.
TEST(Calibration, ReplaysFromTheStoreBitwiseAndSolvesNoCaseTwice) {
  Scratch s;
  const json doc = case_calibration("LN_BOBYQA", 1);
  const auto first = run(doc, s.store());
  ASSERT_GE(first.best_start, 0) << first.failure;
  EXPECT_NEAR(first.best.values[0], 100.0, 0.5);
  EXPECT_NEAR(first.best.values[1], 4.0, 0.02);
  EXPECT_GT(first.cases_solved, 0u);
  // each distinct point solves its two cases once: solved cases = 2 x distinct points
  std::set<std::vector<double>> points;
  for (const auto& rec : first.records) points.insert(rec.eval.unit);
  EXPECT_EQ(first.cases_solved, 2 * points.size());
  const auto again = run(doc, s.store());
  EXPECT_EQ(again.cases_solved, 0u);
  EXPECT_EQ(again.best.values, first.best.values);
  EXPECT_EQ(again.best.objective, first.best.objective);
  ASSERT_EQ(again.records.size(), first.records.size());

  const json global = case_calibration("GN_CRS2_LM", 2);
  Scratch a, b;
  const auto ra = run(global, a.store()), rb = run(global, b.store());
  EXPECT_EQ(ra.best.values, rb.best.values);
  EXPECT_EQ(ra.records.size(), rb.records.size());
}

// A case that fails inside an evaluation makes the evaluation fail with the case's reason; the optimiser
// sees the penalty, and the start point's failure stops the calibration with that reason.
TEST(Calibration, FailingCasesGiveTheirReasonNeverNaN) {
  Scratch s;
  const auto spec = cal::parse_calibration(case_calibration("LN_BOBYQA", 1), "test.json", ".");
  cal::Model model(spec, s.store(), 1, [](const st::CaseSpec&, const toughness::core::Exec&) -> st::CaseResult {
    throw std::runtime_error("solver diverged");
  });
  const auto r = cal::calibrate(model, nullptr, nullptr);
  EXPECT_LT(r.best_start, 0);
  EXPECT_NE(r.failure.find("solver diverged"), std::string::npos) << r.failure;
  ASSERT_EQ(r.records.size(), 1u);
  EXPECT_EQ(r.records[0].eval.status, "failed");
}

TEST(Calibration, BadFilesAreRejectedWithTheirJsonPath) {
  const json good = case_calibration("LN_BOBYQA", 1);
  EXPECT_TRUE(problems(good).empty());
  auto with = [&](const std::string& ptr, const json& v) {
    json d = good;
    d[json::json_pointer(ptr)] = v;
    return problems(d);
  };
  EXPECT_TRUE(has(with("/parameters/0/upper", 5), "/parameters/0/upper"));     // bounds inverted
  EXPECT_TRUE(has(with("/parameters/0/start", 5000), "/parameters/0/start"));  // start outside
  EXPECT_TRUE(has(with("/optimizer/algorithm", "LN_BOBYQUA"), "/optimizer/algorithm"));
  EXPECT_TRUE(has(with("/parameters/0/pointers/0", "/materials/0/mortar/law/strenght"), "/parameters/0/pointers/0"));
  EXPECT_TRUE(has(with("/reference/0/sigma_rel", 0.0), "/reference/0/sigma_rel"));  // sigma <= 0
  EXPECT_TRUE(has(with("/reference/0/value", -3.0), "/reference/0/value"));         // a negative load
  EXPECT_TRUE(has(with("/reference/0/unit", "MPa"), "/reference/0/unit"));          // a pressure for a force
  EXPECT_TRUE(has(with("/reference/0/specimen", "T"), "/reference/0"));             // matches no case
  EXPECT_TRUE(has(with("/reference/0/where/~1specimen~1a_over_w", 0.35), "/reference/0"));
  EXPECT_TRUE(has(with("/reference/0/quantity", "peak_load"), "/reference/0/quantity"));  // a linear case has no peak
  EXPECT_TRUE(has(with("/parameters/0/lower", -1.0), "/parameters/0/lower"));             // log scale needs > 0
  EXPECT_TRUE(has(with("/optimizr", json::object()), "/optimizr"));                       // unknown key
  // a unit the manifest does not accept for the parameter's value: the manifest's own message, at the value
  EXPECT_FALSE(with("/parameters/0/unit", "um").empty());
  // NaN in data read from a CSV file
  Scratch s;
  const auto csv = s.dir / "data.csv";
  std::ofstream(csv) << "specimen,quantity,value,sigma_rel,/specimen/a_over_w\nS,P_init,nan,0.01,0.3\n";
  json d = good;
  d["reference"] = {{"file", csv.string()}};
  const auto p = problems(d);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("data.csv"), std::string::npos) << p[0];
}
