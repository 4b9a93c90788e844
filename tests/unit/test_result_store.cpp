// HDF5 round trip of the result store: parts, assembly, summary, resume bookkeeping.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "campaign/manifest.hpp"
#include "campaign/result_store.hpp"
#include "campaign/runner.hpp"

using namespace toughness::studies;
namespace fs = std::filesystem;

namespace {
Manifest small_manifest() {
  return parse_manifest(R"({
    "campaign": {"name": "store"},
    "materials": [{"name": "m", "brick": {"length": 5e-6, "thickness": 5e-7},
                   "mortar": {"youngs_modulus": 4e9, "poisson_ratio": 0.35, "bed_thickness": 2.5e-8}}],
    "specimens": [{"name": "s", "type": "sent", "width": 6e-5, "height": 1e-5, "a_over_w": {"sweep": [0.2, 0.3, 0.4]}}],
    "loading": {"opening": 1e-8}
  })",
                        "store.json");
}

CaseResult result_for(const CaseSpec& c, double g) {
  CaseResult r;
  r.id = c.id;
  r.index = c.index;
  r.parameters = c.parameters;
  r.wall_time = 0.25;
  r.set("G_energy", g, "J/m^2");
  r.set("a_over_w", c.parameters["specimen"]["a_over_w"].get<double>(), "1");
  r.curves = {{"reaction", "N", {0.0, 1.0, 2.0}}};
  r.fields = {{"brick_x", "m", {1e-6, 2e-6}}};
  return r;
}
}  // namespace

TEST(ResultStore, RoundTripAndResume) {
  const fs::path dir = fs::temp_directory_path() / ("toughness-store-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string path = (dir / "r.h5").string();
  const Manifest m = small_manifest();
  {
    ResultStore store(path);
    store.write(result_for(m.cases[0], 1.5));
    CaseResult failed;
    failed.id = m.cases[2].id;
    failed.index = 2;
    failed.parameters = m.cases[2].parameters;
    failed.status = "failed";
    failed.message = "boom";
    store.write(failed);
    const auto counts = store.assemble(m);
    EXPECT_EQ(counts.done, 1u);
    EXPECT_EQ(counts.failed, 1u);
    EXPECT_EQ(counts.missing, 1u);
  }
  // a crash leftover is cleaned up and does not count as recorded
  { std::ofstream(dir / "r.h5.parts" / "deadbeef.h5.tmp") << "partial"; }
  ResultStore again(path);
  EXPECT_FALSE(fs::exists(dir / "r.h5.parts" / "deadbeef.h5.tmp"));
  const auto rec = again.recorded();
  ASSERT_EQ(rec.size(), 2u);
  EXPECT_EQ(rec.at(m.cases[0].id), "done");
  EXPECT_EQ(rec.at(m.cases[2].id), "failed");

  const json rows = read_summary(path);
  ASSERT_EQ(rows.size(), 2u);  // manifest order, missing case absent
  EXPECT_EQ(rows[0]["id"], m.cases[0].id);
  EXPECT_EQ(rows[0]["status"], "done");
  EXPECT_DOUBLE_EQ(rows[0]["G_energy"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(rows[0]["specimen.a_over_w"].get<double>(), 0.2);
  EXPECT_EQ(rows[1]["index"], 2);
  EXPECT_EQ(rows[1]["message"], "boom");
  EXPECT_TRUE(rows[1]["G_energy"].is_null());  // NaN for a failed case

  const json c = read_case(path, m.cases[0].id);
  EXPECT_EQ(c["parameters"], m.cases[0].parameters);
  EXPECT_EQ(c["datasets"]["curves"], json::array({"reaction"}));
  const json prov = read_provenance(path);
  EXPECT_EQ(prov["campaign"], "store");
  EXPECT_EQ(prov["manifest_hash"], m.hash);
  EXPECT_EQ(prov["n_cases"], 3);
  fs::remove_all(dir);
}

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("toughness-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}
RunOptions quiet_options(int jobs) {
  RunOptions o;
  o.jobs = jobs;
  o.quiet = true;
  return o;
}
}  // namespace

TEST(StoreLock, ASecondHolderIsRefused) {
  const fs::path dir = fresh_dir("lock");
  const std::string path = (dir / "r.h5").string();
  {
    ResultStore store(path);
    EXPECT_THROW(ResultStore other(path), StoreBusy);
    EXPECT_THROW(StoreLock lock(path), StoreBusy);
  }
  EXPECT_NO_THROW(StoreLock lock(path));  // released with the store
  fs::remove_all(dir);
}

TEST(Runner, AnyExceptionOfACaseIsAFailedCaseWithItsReason) {
  const fs::path dir = fresh_dir("throw");
  const Manifest m = small_manifest();
  const RunSummary s = run_campaign(m, (dir / "r.h5").string(), quiet_options(2), [](const CaseSpec& c, auto&) {
    if (c.index == 1) throw 42;
    if (c.index == 2) throw std::bad_alloc();
    return result_for(c, 1.0);
  });
  EXPECT_EQ(s.failed_total, 2u);
  EXPECT_EQ(s.done_total, 1u);
  const json rows = read_summary((dir / "r.h5").string());
  EXPECT_EQ(rows[1]["message"], "unknown exception");
  EXPECT_EQ(rows[2]["message"], "out of memory");
  fs::remove_all(dir);
}

TEST(Runner, AFailedWriteEndsTheRunWithAWriteError) {
  const fs::path dir = fresh_dir("write");
  const Manifest m = small_manifest();
  const fs::path parts = dir / "r.h5.parts";
  auto sabotage = [&](const CaseSpec& c, auto&) {
    std::error_code ec;  // a file where the parts folder was: every part write fails
    fs::remove_all(parts, ec);
    std::ofstream(parts) << "not a folder";
    return result_for(c, 1.0);
  };
  EXPECT_THROW(run_campaign(m, (dir / "r.h5").string(), quiet_options(2), sabotage), WriteError);
  fs::remove_all(dir);
}

TEST(Runner, ANonFiniteResultIsAFailedCaseWithItsReason) {
  const fs::path dir = fresh_dir("inf");
  const Manifest m = small_manifest();
  const RunSummary s = run_campaign(m, (dir / "r.h5").string(), quiet_options(1), [](const CaseSpec& c, auto&) {
    return result_for(c, c.index == 1 ? std::numeric_limits<double>::infinity() : 1.0);
  });
  EXPECT_EQ(s.failed_total, 1u);
  const json rows = read_summary((dir / "r.h5").string());
  EXPECT_EQ(rows[1]["status"], "failed");
  EXPECT_NE(rows[1]["message"].get<std::string>().find("non-finite result G_energy"), std::string::npos)
      << rows[1]["message"];
  fs::remove_all(dir);
}

TEST(ResultStore, AssemblyNeverFailsOnStoredValues) {
  const fs::path dir = fresh_dir("stored");
  const std::string path = (dir / "r.h5").string();
  const Manifest m = small_manifest();
  ResultStore store(path);
  CaseResult inf = result_for(m.cases[0], std::numeric_limits<double>::infinity());  // stored as null
  inf.summary["note"] = "text where a number belongs";
  store.write(inf);
  store.write(result_for(m.cases[1], 2.0));
  const auto counts = store.assemble(m);
  EXPECT_EQ(counts.done, 2u);
  const json rows = read_summary(path);
  EXPECT_TRUE(rows[0]["G_energy"].is_null());
  EXPECT_DOUBLE_EQ(rows[1]["G_energy"].get<double>(), 2.0);
  fs::remove_all(dir);
}
