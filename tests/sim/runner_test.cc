#include "sim/runner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <sstream>

#include "io/run_folder.h"
#include "test_util.h"

namespace ftlab {
namespace {

namespace fs = std::filesystem;

RunResult RunHold(const std::vector<std::string>& sets, const std::string& out) {
  Scenario s = LoadScenario(test::SourcePath("scenarios/hold.yaml"), sets);
  const RunPlan plan = PlanScenario(s);
  RunOptions o;
  o.out_dir = out;
  return RunScenario(s, plan, o);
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

TEST(Runner, SteppedRunKeepsTheTableThatIsTheCsvAndEndsLikeRunScenario) {
  const std::string out = test::TempDir("stepped"), copy = test::TempDir("stepped_copy");
  Scenario s = LoadScenario(test::SourcePath("scenarios/hold.yaml"), {"duration=0.3", "loads=[]"});
  const RunPlan plan = PlanScenario(s);
  TimeseriesTable table;
  RunOptions o;
  o.out_dir = out;
  o.table = &table;
  ScenarioRun run(s, plan, o);
  long steps = 0;
  while (run.Step()) ++steps;
  EXPECT_EQ(steps, 300);  // 0.3 s at 1 ms
  const RunResult r = run.Finish();
  EXPECT_EQ(r.steps, 300);
  // The table holds every logged row: 0.3 s at 500 Hz, and written out it is the streamed CSV.
  EXPECT_EQ(table.rows(), 150u);
  EXPECT_EQ(table.columns.size(), LogColumns().size());
  WriteTimeseriesCsv(copy + "/timeseries.csv", table);
  EXPECT_EQ(test::ReadFile(copy + "/timeseries.csv"), test::ReadFile(out + "/timeseries.csv"));
  EXPECT_EQ(r.metrics_document, test::ReadFile(out + "/metrics.json"));
  // The same run in one call: the same metrics.
  RunOptions plain;
  plain.write_outputs = false;
  EXPECT_EQ(RunScenario(s, plan, plain).metrics.dump(), r.metrics.dump());
}

TEST(Runner, ARunEndedBeforeItsEndReportsNoMetricsAndWritesNothing) {
  const std::string out = test::TempDir("ended_early");
  Scenario s = LoadScenario(test::SourcePath("scenarios/hold.yaml"));
  const RunPlan plan = PlanScenario(s);
  RunOptions o;
  o.out_dir = out;
  ScenarioRun run(s, plan, o);
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(run.Step());
  const RunResult r = run.Finish();
  EXPECT_EQ(r.status, RunResult::Status::kInterrupted);
  EXPECT_NE(r.diagnostic.find("before the run was done"), std::string::npos) << r.diagnostic;
  EXPECT_TRUE(r.metrics.is_null() || r.metrics.empty());
  EXPECT_TRUE(r.metrics_document.empty());
  EXPECT_FALSE(fs::exists(out + "/timeseries.csv"));
  EXPECT_FALSE(fs::exists(out + "/metrics.json"));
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

// A bound on a metric that is null because its signal never settled fails, the run's failures
// name it with the reason, and metrics.json keeps the reason (docs/metrics.md). follow_line's
// force, its slide started 50 ms after the touch (mid-way through its 0.1 s ramp), never settles
// before the slide starts: the z component of 20 N along RPY(0, 85, 0)'s a steps by
// 20 cos 85 deg = 1.743 N, so its 2% band is 0.0349 N, and it is still ramping then. A metric
// that does not apply stays "does not apply".
TEST(Runner, ABoundOnANeverSettlingMetricFailsAndSaysWhy) {
  const std::string out = test::TempDir("never");
  Scenario s = LoadScenario(test::SourcePath("scenarios/follow_line.yaml"),
                            {"duration=1.0", "phases.0.motion.start_after=0.05",
                             "expect={force_settling_time_s: {max: 0.1}, "
                             "force_recovery_time_s: {max: 0.1}}"});
  const RunPlan plan = PlanScenario(s);
  RunOptions o;
  o.out_dir = out;
  const RunResult r = RunScenario(s, plan, o);
  EXPECT_EQ(r.ExitCode(), 1);
  ASSERT_EQ(r.checks.size(), 2u);
  EXPECT_FALSE(r.checks[0].pass);
  EXPECT_FALSE(r.checks[0].value.has_value());
  const std::string& why = r.checks[0].null_reason;
  EXPECT_NE(why.find("never settles in phase 'follow_line': F_r's z"), std::string::npos) << why;
  const double band = 0.02 * 20.0 * std::cos(85 * M_PI / 180);
  char text[64];
  std::snprintf(text, sizeof(text), "band of %.4g N", band);
  EXPECT_NE(why.find(text), std::string::npos) << why << " | " << text;
  // No load: the recovery does not apply, and says nothing.
  EXPECT_FALSE(r.checks[1].pass);
  EXPECT_TRUE(r.checks[1].null_reason.empty());
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_EQ(r.failures[0], "expect force_settling_time_s is null: " + why);
  std::ifstream f(out + "/metrics.json");
  const nlohmann::json doc = nlohmann::json::parse(f);
  EXPECT_EQ(doc["null_reasons"]["force_settling_time_s"], why);
  EXPECT_EQ(doc["checks"][0]["null_reason"], why);
  EXPECT_FALSE(doc["null_reasons"].contains("force_recovery_time_s"));
  EXPECT_TRUE(doc["metrics"]["force_settling_time_s"].is_null());
}

TEST(Runner, AbsurdLoadDivergesWithExit3AndPublishesItsEvidenceNeverAPass) {
  const std::string out = test::TempDir("diverge");
  // 1e12 N on a 0.55 kg tool: MuJoCo flags the acceleration (and would silently reset the state).
  const RunResult r = RunHold({"loads.0.force=[0, 1e12, 0]"}, out);
  EXPECT_EQ(r.ExitCode(), 3);
  EXPECT_FALSE(r.diagnostic.empty());
  EXPECT_NE(r.diagnostic.find("t = "), std::string::npos) << r.diagnostic;
  // The evidence: the time series up to the fault (the load starts at 0.5 s of 1.5 s), and a
  // metrics.json whose status says why, with no metric values.
  const nlohmann::json doc = nlohmann::json::parse(test::ReadFile(out + "/metrics.json"));
  EXPECT_EQ(doc["status"], "diverged");
  EXPECT_EQ(doc["diagnostic"], r.diagnostic);
  EXPECT_TRUE(doc["metrics"].is_null());
  std::ifstream csv(out + "/timeseries.csv");
  std::string line, last;
  long rows = -1;
  while (std::getline(csv, line)) ++rows, last = line;
  EXPECT_GT(rows, 200);
  EXPECT_LT(rows, 300);  // 0.5 s at 500 Hz, and the few samples to the fault
  EXPECT_LT(std::stod(last.substr(0, last.find(','))), 0.6);
  const nlohmann::json manifest = nlohmann::json::parse(test::ReadFile(out + "/manifest.json"));
  EXPECT_EQ(manifest["status"], "diverged");
  EXPECT_EQ(manifest["exit_code"], 3);
  EXPECT_EQ(VerifyManifest(out), "");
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
    const RunPlan plan = PlanScenario(s);
    RunOptions o;
    o.write_outputs = false;
    const RunResult r = RunScenario(s, plan, o);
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

namespace ftlab {
namespace {

RunResult RunFile(const std::string& rel, const std::vector<std::string>& sets, const std::string& out) {
  Scenario s = LoadScenario(test::SourcePath(rel), sets);
  const RunPlan plan = PlanScenario(s);
  RunOptions o;
  o.out_dir = out;
  o.write_outputs = !out.empty();
  return RunScenario(s, plan, o);
}

TEST(ForceControl, DetunedVariantsFailTheirBounds) {
  // Without feed-forward and with a sluggish integral the torque operation misses its goals.
  const RunResult slow = RunFile("scenarios/fig5_torque.yaml",
                                 {"phases.0.gains.feedforward=false", "phases.0.gains.force.ki=20",
                                  "phases.0.gains.torque.ki=20"}, "");
  EXPECT_EQ(slow.ExitCode(), 1);
  // An aggressive proportional gain on the force makes the contact ring: overshoot.
  const RunResult ringing = RunFile("scenarios/fig4_force.yaml", {"phases.0.gains.force.kp=1"}, "");
  EXPECT_EQ(ringing.ExitCode(), 1);
  bool overshoot_failed = false;
  for (const auto& c : ringing.checks) {
    if (c.bound.metric == "force_overshoot_pct" && !c.pass) overshoot_failed = true;
  }
  EXPECT_TRUE(overshoot_failed);
}

// Unstable gains are physics faults (exit 3, the quantity and the time), never a pass or a mere
// failed bound: an unstable force loop overloads the FT sensor; a joint loop far beyond its
// sampling rate chatters at the torque limits until a joint overspeeds.
TEST(ForceControl, UnstableGainsStopAsFaults) {
  const RunResult force = RunFile("scenarios/fig4_force.yaml", {"phases.0.gains.force.kp=3"}, "");
  EXPECT_EQ(force.ExitCode(), 3);
  EXPECT_NE(force.diagnostic.find("FT sensor overload: |F| = "), std::string::npos) << force.diagnostic;
  EXPECT_NE(force.diagnostic.find("> sensor.force_range 500 at t = "), std::string::npos) << force.diagnostic;
  const RunResult torque = RunFile("scenarios/fig5_torque.yaml",
                                   {"phases.0.gains.torque.ki=1e6", "phases.0.gains.force.ki=1e6"}, "");
  EXPECT_EQ(torque.ExitCode(), 3);
  EXPECT_NE(torque.diagnostic.find("FT sensor overload"), std::string::npos) << torque.diagnostic;
  const RunResult joint = RunFile("scenarios/hold.yaml", {"phases.0.kp=[3e6,3e6,3e6,3e5,3e5,3e5]"}, "");
  EXPECT_EQ(joint.ExitCode(), 3);
  EXPECT_NE(joint.diagnostic.find("overspeed: |qd| = "), std::string::npos) << joint.diagnostic;
  EXPECT_NE(joint.diagnostic.find("rad/s > physics.max_joint_speed 6.28 at t = "), std::string::npos)
      << joint.diagnostic;
  // The guards can be widened (0 = off): the same joint gains then only fail their bounds.
  const RunResult unguarded = RunFile("scenarios/hold.yaml", {"phases.0.kp=[3e6,3e6,3e6,3e5,3e5,3e5]",
                                                              "physics.max_joint_speed=0"}, "");
  EXPECT_EQ(unguarded.ExitCode(), 1);
}

TEST(ForceControl, MetricsRecomputeFromTheTimeSeries) {
  const std::string out = test::TempDir("fig5");
  const RunResult r = RunFile("scenarios/fig5_torque.yaml", {}, out);
  ASSERT_EQ(r.ExitCode(), 0) << r.diagnostic;
  // Independent recomputation from timeseries.csv of the force step 0 -> 10 N along -z at t0 = 0:
  // overshoot (z is the only stepping component) until the load at t_L = 0.05 s (after it, the
  // deviation is the disturbance metric), and the RMS of |F_r - F_p| over the phase.
  std::ifstream csv(out + "/timeseries.csv");
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  auto col = [&](const std::string& n) {
    return std::find(names.begin(), names.end(), n) - names.begin();
  };
  const size_t tt = col("t[s]"), fz = col("F_rz[N]"), dfx = col("dFx[N]"), dfy = col("dFy[N]"),
               dfz = col("dFz[N]");
  double worst = 0, sum2 = 0, settled_from = 0;
  bool outside = false;
  long n = 0;
  while (std::getline(csv, line)) {
    std::vector<double> v;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) v.push_back(std::stod(c));
    if (v[tt] <= 0.05) {
      worst = std::max(worst, -(v[fz] - (-10.0)));  // the step goes to -z
      // 2% band of the 10 N step: settled from the sample after the last one outside it.
      if (std::abs(v[fz] + 10.0) > 0.2) outside = true;
      else if (outside) settled_from = v[tt], outside = false;
    }
    sum2 += v[dfx] * v[dfx] + v[dfy] * v[dfy] + v[dfz] * v[dfz];
    ++n;
  }
  EXPECT_GT(settled_from, 0.005);  // a real transient, not an instant step
  EXPECT_NEAR(r.metrics["force_settling_time_s"].get<double>(), settled_from, 1e-9);
  EXPECT_NEAR(r.metrics["force_overshoot_pct"].get<double>(), 100.0 * std::max(0.0, worst) / 10.0,
              1e-9);
  EXPECT_NEAR(r.metrics["force_error_rms_N"].get<double>(), std::sqrt(sum2 / n), 1e-9);
}

TEST(ForceControl, StiffnessChangesWithinTenfoldKeepTheGoals) {
  // A corner of the README's sweep: the softest surface still settles within 50 ms, no overshoot.
  const RunResult soft = RunFile("scenarios/fig4_force.yaml",
                                 {"environment.contact_time_constant=0.02"}, "");
  EXPECT_EQ(soft.ExitCode(), 0);
  EXPECT_LT(soft.metrics["force_settling_time_s"].get<double>(), 0.05);
}

}  // namespace
}  // namespace ftlab
