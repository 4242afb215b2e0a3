#include "sim/runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_util.h"

namespace ftlab {
namespace {

namespace fs = std::filesystem;

RunResult RunHold(const std::vector<std::string>& sets, const std::string& out) {
  Scenario s = LoadScenario(test::SourcePath("scenarios/hold.yaml"), sets);
  const ArmModel arm = PrepareScenario(&s);
  RunOptions o;
  o.out_dir = out;
  return RunScenario(s, arm, o);
}

TEST(Runner, HoldProducesAllOutputsAndMeetsItsBounds) {
  const std::string out = test::TempDir("hold");
  const RunResult r = RunHold({}, out);
  EXPECT_EQ(r.ExitCode(), 0) << r.diagnostic;
  for (const char* f : {"timeseries.csv", "metrics.json", "scenario.yaml"}) {
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
    EXPECT_FALSE(fs::exists(out + "/" + f + std::string(".partial"))) << f;
  }
  // One row per controller sample: 1.5 s at 500 Hz, plus the header.
  std::ifstream csv(out + "/timeseries.csv");
  std::string line, header;
  std::getline(csv, header);
  EXPECT_EQ(header.substr(0, 14), "t[s],phase,q1[");
  long rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 750);
  // The resolved scenario loads again and gives the same run.
  const Scenario again = LoadScenario(out + "/scenario.yaml");
  EXPECT_EQ(again.duration, 1.5);
  EXPECT_EQ(again.loads.size(), 1u);
}

TEST(Runner, SameScenarioGivesIdenticalMetrics) {
  const RunResult a = RunHold({}, test::TempDir("det_a"));
  const RunResult b = RunHold({}, test::TempDir("det_b"));
  EXPECT_EQ(a.metrics.dump(), b.metrics.dump());
}

TEST(Runner, HoldRejectsTheLoadLikeASpring) {
  // 20 N along world y against the joint stiffness: the TCP moves, then returns after the push.
  const RunResult r = RunHold({}, test::TempDir("spring"));
  const double peak = r.metrics["tcp_disturbance_peak_m"].get<double>();
  EXPECT_GT(peak, 1e-4);
  EXPECT_LT(r.metrics["tcp_drift_final_m"].get<double>(), 1e-2 * peak);
  // Without the load the peak metric does not apply: null, never 0.
  const RunResult none = RunHold({"loads=[]"}, test::TempDir("noload"));
  EXPECT_TRUE(none.metrics["tcp_disturbance_peak_m"].is_null());
}

TEST(Runner, ImpossibleBoundFailsWithExit1) {
  const RunResult r = RunHold({"expect.tcp_drift_max_m={max: 1.0e-9}"}, test::TempDir("fail"));
  EXPECT_EQ(r.ExitCode(), 1);
  bool found = false;
  for (const auto& c : r.checks) {
    if (c.bound.metric == "tcp_drift_max_m") found = !c.pass;
  }
  EXPECT_TRUE(found);
}

TEST(Runner, AbsurdLoadDivergesWithExit3AndNoResults) {
  const std::string out = test::TempDir("diverge");
  // 1e12 N on a 0.55 kg tool: MuJoCo flags the acceleration (and would silently reset the state).
  const RunResult r = RunHold({"loads.0.force=[0, 1e12, 0]"}, out);
  EXPECT_EQ(r.ExitCode(), 3);
  EXPECT_FALSE(r.diagnostic.empty());
  EXPECT_NE(r.diagnostic.find("t = "), std::string::npos) << r.diagnostic;
  for (const char* f : {"timeseries.csv", "metrics.json", "scenario.yaml"}) {
    EXPECT_FALSE(fs::exists(out + "/" + f)) << f;
  }
}

}  // namespace
}  // namespace ftlab

namespace ftlab {
namespace {

// Regression: every shipped scenario meets its expect: bounds (and has some).
TEST(Regression, EveryShippedScenarioMeetsItsBounds) {
  int count = 0;
  for (const auto& e : fs::directory_iterator(test::SourcePath("scenarios"))) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    Scenario s = LoadScenario(e.path().string());
    EXPECT_FALSE(s.expect.empty());
    const ArmModel arm = PrepareScenario(&s);
    RunOptions o;
    o.write_outputs = false;
    const RunResult r = RunScenario(s, arm, o);
    EXPECT_EQ(r.ExitCode(), 0) << r.diagnostic;
    for (const auto& c : r.checks) {
      EXPECT_TRUE(c.pass) << c.bound.metric << " = " << (c.value ? *c.value : NAN);
    }
    ++count;
  }
  EXPECT_GE(count, 2);
}

}  // namespace
}  // namespace ftlab
