// The lift-off part: its program sample by hand, its metrics from samples made by hand, its keys
// as a scenario reads them, and a shipped scenario that leaves the surface, judged on the
// contact's ground truth.
#include "ops/lift_off/lift_off.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_run_table.h"
#include "test_util.h"

namespace ftlab::ops {
namespace {

// One sample of the part inside a force phase in contact: what the force task gives it.
struct Harness {
  LiftOffProgram program;
  LawInput in;
  double record = 0;
  double F_now = 20.0;  // N: the phase's own program, at its final value
  long k_contact = 100;

  explicit Harness(const LiftOffSpec& spec) : program(spec, 1e-3) {
    in.dt = 1e-3;
    program.Start(ForceStart{});
  }
  // Sample k with the TCP at p; returns the magnitude the part programmed.
  double Step(long k, const Vec3& p) {
    in.k = k;
    in.p_BT = p;
    in.in_contact = true;
    in.regulate = true;
    in.F_p = Vec3(0, 0, -F_now);
    in.v_p.setZero();
    record = 0;
    ForceStep step;
    step.in = &in;
    step.k_contact = k_contact;
    step.F_last = last_;
    step.F_now = F_now;
    step.dir_F = Vec3(0, 0, -1);
    step.record = &record;
    program.Magnitudes(&step);
    in.F_p = Vec3(0, 0, -step.F_now);
    program.Finish(&step);
    last_ = step.F_now;
    return step.F_now;
  }
  double last_ = 20.0;
};

LiftOffSpec Spec(double after) {
  LiftOffSpec s;
  s.after = after;
  s.ramp_time = 0.005;  // 5 samples
  s.speed = 0.02;
  s.distance = 0.001;
  return s;
}

// after 10 ms: samples 100..109 untouched; the ramp 110..114 is the quintic from 20 N
// (s(u) = 10u^3 - 15u^4 + 6u^5; u = 2/5 gives 0.31744); from 115 the law is in free space,
// retracting along +z at 0.02 m/s until 1 mm out, then still.
TEST(LiftOff, ProgramsTheRampThenTheRetractionByHand) {
  Harness h(Spec(0.010));
  const Vec3 p(0.4, 0.1, 0.2);
  for (long k = 100; k < 110; ++k) {
    EXPECT_EQ(h.Step(k, p), 20.0) << k;
    EXPECT_EQ(h.record, 0) << k;
    EXPECT_FALSE(h.program.RulesMagnitudes(k)) << k;
  }
  EXPECT_TRUE(h.program.RulesMagnitudes(110));
  EXPECT_EQ(h.Step(110, p), 20.0);
  EXPECT_EQ(h.record, 1);
  h.Step(111, p);
  EXPECT_NEAR(h.Step(112, p), 20.0 * (1 - 0.31744), 1e-12);
  EXPECT_TRUE(h.in.in_contact);
  h.Step(113, p);
  h.Step(114, p);
  EXPECT_EQ(h.record, 1);
  EXPECT_EQ(h.Step(115, p), 0.0);
  EXPECT_EQ(h.record, 2);
  EXPECT_FALSE(h.in.in_contact);
  EXPECT_FALSE(h.in.regulate);
  EXPECT_EQ(h.in.F_p, Vec3::Zero());
  EXPECT_EQ(h.in.v_p, Vec3(0, 0, 0.02));
  h.Step(116, p + Vec3(0, 0, 0.0009));
  EXPECT_EQ(h.in.v_p, Vec3(0, 0, 0.02));
  h.Step(117, p + Vec3(0, 0, 0.0011));  // out past `distance`: it stops
  EXPECT_EQ(h.in.v_p, Vec3::Zero());
  EXPECT_EQ(h.record, 2);
}

// after 0 without motion: the lift-off starts the sample after the touch, ramping from what was
// programmed there, and retracts along the force axis's opposite (before, it started at the
// touch's own sample unseen: a ramp from 0 and a retraction along the base's x).
TEST(LiftOff, AfterZeroStartsTheSampleAfterTheTouch) {
  Harness h(Spec(0.0));
  const Vec3 p(0.4, 0.1, 0.2);
  EXPECT_EQ(h.Step(100, p), 20.0);
  EXPECT_EQ(h.record, 0);
  EXPECT_EQ(h.Step(101, p), 20.0);
  EXPECT_EQ(h.record, 1);
  for (long k = 102; k <= 106; ++k) h.Step(k, p);
  EXPECT_EQ(h.record, 2);
  EXPECT_EQ(h.in.v_p, Vec3(0, 0, 0.02));
}

Sample ForceSample(long k, const Vec3& p, double normal_force, double F) {
  Sample s;
  s.k = k;
  s.t = k * 1e-3;
  s.kind = TaskKind::kForceTorque;
  s.p_BT = p;
  s.F_p = Vec3(0, 0, -F);
  s.contact.normal_force = normal_force;
  return s;
}

// Lift-off from sample 10 at p0 = 0, outward +z: in contact until 14 (slid 0.3 mm sideways at
// 13), out from 15 on: release (14 + 1 - 10) * 1 ms = 5 ms; clearance the last z.
TEST(LiftOff, MetricsFromSamplesByHand) {
  LiftOffAccumulator acc;
  const double idle = 0, releasing = 1, retracting = 2;
  for (long k = 0; k < 10; ++k) acc.Add(ForceSample(k, Vec3(0.1, 0, 0), 20, 20), &idle, 1e-3);
  EXPECT_TRUE(acc.Failures().empty());
  EXPECT_FALSE(acc.Result().release_time_s);
  for (long k = 10; k < 15; ++k) {
    const Vec3 p(0, k == 13 ? 3e-4 : 0, 0);
    acc.Add(ForceSample(k, p, 5, 20.0 - k), &releasing, 1e-3);
  }
  for (long k = 15; k < 20; ++k)
    acc.Add(ForceSample(k, Vec3(0, 0, 1e-3 * (k - 14)), 0, 0), &retracting, 1e-3);
  const LiftOffMetrics m = acc.Result();
  ASSERT_TRUE(m.release_time_s);
  EXPECT_NEAR(*m.release_time_s, 5e-3, 1e-15);
  EXPECT_NEAR(*m.slip_max_m, 3e-4, 1e-15);
  EXPECT_NEAR(*m.clearance_m, 5e-3, 1e-15);
  EXPECT_TRUE(acc.EndsStep(&releasing));
  EXPECT_FALSE(acc.EndsStep(&idle));
  nlohmann::json out;
  acc.Put(&out);
  EXPECT_NEAR(out.at("lift_off_release_time_s").get<double>(), 5e-3, 1e-15);
  EXPECT_EQ(out.size(), 3u);
  // Still in contact at the end: null, and one line of failure.
  LiftOffAccumulator stuck;
  for (long k = 10; k < 20; ++k) stuck.Add(ForceSample(k, Vec3::Zero(), 5, 20), &releasing, 1e-3);
  EXPECT_TRUE(stuck.Result().never_released);
  ASSERT_EQ(stuck.Failures().size(), 1u);
  EXPECT_NE(stuck.Failures()[0].find("the lift-off from t = 0.0100 s never left the surface"),
            std::string::npos)
      << stuck.Failures()[0];
  nlohmann::json none;
  LiftOffAccumulator().Put(&none);
  EXPECT_TRUE(none.at("lift_off_clearance_m").is_null());
}

std::string LoadError(const std::string& file, const std::vector<std::string>& sets) {
  try {
    LoadScenario(test::SourcePath(file), sets);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

// lift_off: needs a force, not after a screw (the weld holds the tool), positive speed and
// distance; defaults stated; an unknown key names all four.
TEST(LiftOff, KeysAreCheckedWhereAScenarioReadsThem) {
  const Scenario s =
      LoadScenario(test::SourcePath("scenarios/follow_line.yaml"), {"phases.0.lift_off={}"});
  const auto& parts = s.phases[0].spec->Parts();
  ASSERT_EQ(parts.size(), 2u);  // the line's motion, then the lift-off (registration order)
  EXPECT_EQ(parts[0].registered->part->Key().name, "motion");
  EXPECT_EQ(parts[1].registered->part, &LiftOffPart());
  const auto& lo = SpecAs<LiftOffSpec>(*parts[1].spec);
  EXPECT_EQ(lo.after, 0.1);
  EXPECT_EQ(lo.distance, 0.01);
  for (const char* bad : {"phases.0.lift_off={speed: 0}", "phases.0.lift_off={distance: -0.01}",
                          "phases.0.lift_off={after: -1}", "phases.0.lift_off={ramp_time: nan}",
                          "phases.0.lift_off={height: 0.01}"}) {
    const std::string e = LoadError("scenarios/follow_line.yaml", {bad});
    EXPECT_NE(e.find("phases.0.lift_off."), std::string::npos) << bad << ": " << e;
  }
  EXPECT_NE(LoadError("scenarios/follow_line.yaml", {"phases.0.lift_off={rampe_time: 1}"})
                .find("did you mean 'ramp_time'? (valid keys: after, ramp_time, speed, distance)"),
            std::string::npos)
      << LoadError("scenarios/follow_line.yaml", {"phases.0.lift_off={rampe_time: 1}"});
  EXPECT_NE(LoadError("scenarios/screw.yaml", {"phases.0.lift_off={}"})
                .find("phases.0.lift_off: cannot follow screw:"),
            std::string::npos)
      << LoadError("scenarios/screw.yaml", {"phases.0.lift_off={}"});
  const std::vector<std::string> no_force = {"phases.0.motion=null", "phases.0.force.magnitude=0",
                                             "phases.0.approach=null", "phases.0.lift_off={}"};
  EXPECT_NE(LoadError("scenarios/follow_line.yaml", no_force)
                .find("phases.0.lift_off: needs a force setpoint"),
            std::string::npos)
      << LoadError("scenarios/follow_line.yaml", no_force);
  // A position phase has no lift_off key.
  EXPECT_NE(
      LoadError("scenarios/fig3_positioning.yaml", {"phases.0.lift_off={}"}).find("unknown key"),
      std::string::npos);
}

// Leaving the surface (the same scenario's lift_off: 0.2 s after the line's end, a 0.2 s ramp of
// the force to 0, then 1 cm out along the normal at 1 cm/s): the logged program is the quintic
// from 25 N to 0, the contact's own normal force is gone once the ramp ends and stays gone, the
// tool hardly slides while the force goes, and it ends 1 cm out along -a.
TEST(LiftOff, ReleasesTheForceAndLeavesAlongTheNormal) {
  const test::Table tab = test::RunTable("examples/scenarios/follow_line_program.yaml");
  const Vec3 out(-std::sin(85 * M_PI / 180), 0, -std::cos(85 * M_PI / 180));  // -a
  size_t k0 = 0;
  while (k0 < tab.t.rows() && tab.At(k0, "lift_off") == 0) ++k0;
  ASSERT_LT(k0 + 1000, tab.t.rows());
  EXPECT_NEAR(tab.At3(k0, "F_px", "F_py", "F_pz").norm(), 25.0, 1e-9);
  EXPECT_NEAR(tab.At3(k0 + 100, "F_px", "F_py", "F_pz").norm(), 12.5, 1e-9);
  EXPECT_EQ(tab.At(k0 + 199, "lift_off"), 1);
  EXPECT_EQ(tab.At(k0 + 200, "lift_off"), 2);
  EXPECT_EQ(tab.At3(k0 + 200, "F_px", "F_py", "F_pz").norm(), 0.0);
  const Vec3 p0 = tab.At3(k0, "tcp_x", "tcp_y", "tcp_z");
  double slip = 0;
  for (size_t i = k0; i < tab.t.rows(); ++i) {
    const Vec3 d = tab.At3(i, "tcp_x", "tcp_y", "tcp_z") - p0;
    if (tab.At(i, "F_contact_n") >= 0.1) slip = std::max(slip, (d - d.dot(out) * out).norm());
    if (i >= k0 + 205) EXPECT_LT(tab.At(i, "F_contact_n"), 0.1) << "t " << tab.At(i, "t");
  }
  EXPECT_LT(slip, 2e-4);  // m (measured 2.2e-5: the law holds the wrench alone while it goes)
  const Vec3 d_end = tab.At3(tab.t.rows() - 1, "tcp_x", "tcp_y", "tcp_z") - p0;
  EXPECT_GT(d_end.dot(out), 0.01);
  EXPECT_LT(d_end.dot(out), 0.011);
  // A lift-off the phase ends before it is done is a failure of the run, with one line.
  Scenario s = LoadScenario(test::SourcePath("examples/scenarios/follow_line_program.yaml"),
                            {"phases.0.lift_off.after=1.7"});
  const RunPlan plan = PlanScenario(s);
  RunOptions o;
  o.write_outputs = false;
  const RunResult r = RunScenario(s, plan, o);
  EXPECT_EQ(r.ExitCode(), 1);
  ASSERT_EQ(r.failures.size(), 2u);
  EXPECT_NE(r.failures[0].find("never left the surface"), std::string::npos) << r.failures[0];
  EXPECT_TRUE(r.metrics.at("lift_off_release_time_s").is_null());
  // The scenario's bound on the release time names the same reason, not "does not apply".
  EXPECT_EQ(r.failures[1], "expect lift_off_release_time_s is null: " + r.failures[0]);
  EXPECT_EQ(r.null_reasons.at("lift_off_release_time_s"), r.failures[0]);
}

}  // namespace
}  // namespace ftlab::ops
