// The motion part: its keys as a scenario reads them, and its program sample by hand against a
// trapezoid worked out here (its runs on the shipped follow_* scenarios are judged in
// tests/sim/contact_stage_test.cc, and its metrics recomputed from the CSV).
#include "ops/motion/motion.h"

#include <gtest/gtest.h>

#include "scenario/scenario.h"
#include "test_run_table.h"
#include "test_util.h"

namespace ftlab::ops {
namespace {

// Phase k's motion as read.
const MotionSpec& Motion(const Scenario& s, size_t k) {
  for (const PartUse& use : s.phases[k].spec->Parts()) {
    if (use.registered->part == &MotionPart()) return SpecAs<MotionSpec>(*use.spec);
  }
  throw std::logic_error("phase without motion");
}

// A sensed surface's keys: checked with their place, and only one line can be followed on it.
TEST(Motion, SensedSurfaceKeysAreChecked) {
  const std::string curve = test::SourcePath("scenarios/follow_curve.yaml");
  const Scenario s = LoadScenario(curve);
  const MotionSpec& mo = Motion(s, 0);
  EXPECT_TRUE(mo.sensed_surface);
  EXPECT_EQ(mo.normal.time_constant, 0.1);  // the default
  auto error = [&](const std::string& set) { return test::LoadError(curve, set); };
  EXPECT_NE(error("phases.0.motion.surface=curved").find("phases.0.motion.surface"),
            std::string::npos);
  EXPECT_NE(error("phases.0.motion.normal_time_constant=0")
                .find("phases.0.motion.normal_time_constant: expected a finite number in (0, 10]"),
            std::string::npos)
      << error("phases.0.motion.normal_time_constant=0");
  for (const char* path : {"[{line: [0, 0.04, 0]}, {line: [0, 0.04, 0]}]",
                           "[{arc: {center: [0, 0.05, 0], angle: 30}}]"}) {
    const std::string e = error(std::string("phases.0.motion.path=") + path);
    EXPECT_NE(e.find("phases.0.motion.path: with surface: sensed expected one line segment"),
              std::string::npos)
        << e;
  }
  EXPECT_EQ(error("phases.0.motion.surface=plane"), "");  // the same path on a plane is fine
}

// The force program along the path: steps in increasing arclength within the path's length
// (follow_line's 10 cm line), positive magnitudes, ramp times defaulting to force.ramp_time.
TEST(Motion, ForceProgramAlongThePathIsChecked) {
  const std::string line = test::SourcePath("scenarios/follow_line.yaml");
  const std::string key = "phases.0.motion.force_program=";
  const Scenario s = LoadScenario(line, {key + "[{at: 0, magnitude: 25}, {at: 0.1, magnitude: 30, "
                                               "ramp_time: 0.2}]"});
  const auto& fp = Motion(s, 0).force_program;
  ASSERT_EQ(fp.size(), 2u);
  EXPECT_EQ(fp[0].at, 0.0);
  EXPECT_EQ(fp[0].ramp_time, 0.1);  // follow_line's force.ramp_time
  EXPECT_EQ(fp[1].magnitude, 30.0);
  auto error = [&](const std::string& program) {
    try {
      LoadScenario(line, {key + program});
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string beyond = error("[{at: 0.1001, magnitude: 25}]");
  EXPECT_NE(beyond.find("phases.0.motion.force_program.0.at: is beyond the path's length 0.1 m"),
            std::string::npos)
      << beyond;
  for (const char* order : {"[{at: 0.05, magnitude: 25}, {at: 0.05, magnitude: 30}]",
                            "[{at: 0.05, magnitude: 25}, {at: 0.02, magnitude: 30}]"}) {
    const std::string e = error(order);
    EXPECT_NE(e.find("phases.0.motion.force_program.1.at: expected an arclength beyond the "
                     "previous step's 0.05 m"),
              std::string::npos)
        << e;
  }
  for (const char* bad :
       {"[{at: 0.05, magnitude: 0}]", "[{at: 0.05, magnitude: -5}]", "[{at: 0.05}]",
        "[{at: -0.01, magnitude: 25}]", "[{at: 0.05, magnitude: 25, ramp_time: -1}]",
        "[{at: 0.05, magnitude: 25, ramp: 1}]"}) {
    const std::string e = error(bad);
    EXPECT_NE(e.find("phases.0.motion.force_program.0."), std::string::npos) << bad << ": " << e;
  }
}

// A 1 cm line along x at 2 cm/s and 0.2 m/s² (the trapezoid by hand: 0.1 s and 1 mm to cruise
// speed, 8 mm at it in 0.4 s, 0.1 s to stop: 0.6 s), 10 ms after a touch at sample 100, pressing
// along -z: until then the law holds the wrench alone (no path: follow_path off) while the tool
// sinks 0.1 mm and moves 0.2 mm; the path starts where the tool is at its first sample (111), is
// at a t²/2 = 0.25 mm from there 50 ms into the motion, cruises between 0.1 and 0.5 s, and ends
// 1 cm along x; the force program's step at 5 mm ramps F_p from 20 N to 30 N over 10 samples.
TEST(Motion, ProgramsTheHoldThePathAndItsForceStepByHand) {
  MotionSpec spec;
  PathSegment line;
  line.kind = PathSegment::Kind::kLine;
  line.offset = Vec3(0.01, 0, 0);
  spec.path = {line};
  spec.speed = 0.02;
  spec.acceleration = 0.2;
  spec.start_after = 0.01;
  spec.force_program = {{0.005, 30.0, 0.01}};
  MotionProgram program(spec);
  ForceStart start;
  start.dir_F = Vec3(0, 0, -1);
  program.Start(start);
  const Vec3 p0(0.4, 0.0, 0.2);
  LawInput in;
  in.dt = 1e-3;
  in.p_BT = p0;
  double rec[6];
  auto step = [&](long k) {
    in.k = k;
    in.F_p = Vec3(0, 0, -20);
    ForceStep st;
    st.in = &in;
    st.k_contact = 100;
    st.F_now = 20.0;
    st.dir_F = start.dir_F;
    st.touched_now = k == 100;
    st.record = rec;
    program.Finish(&st);
    return st;
  };
  const Vec3 p1 = p0 + Vec3(0.0002, 0, -0.0001);  // where the landing leaves it
  for (long k = 100; k <= 110; ++k) {
    if (k == 105) in.p_BT = p1;
    const ForceStep st = step(k);
    EXPECT_EQ(in.v_p, Vec3::Zero()) << k;
    EXPECT_EQ(rec[1], 0.0) << k;  // path_v
    EXPECT_FALSE(in.follow_path) << k;
    EXPECT_EQ(in.force_axis, start.dir_F);
    EXPECT_NEAR(st.program_end, 0.01 + 0.6, 1e-12);
  }
  const ForceStep first = step(111);
  EXPECT_TRUE(in.follow_path);
  EXPECT_NEAR((in.p_p - p1 - Vec3(0.5 * 0.2 * 1e-6, 0, 0)).norm(), 0.0, 1e-15);  // a t²/2, 1 ms
  EXPECT_EQ(first.p_ref, in.p_p);
  in.p_BT = p1 + Vec3(0.0001, 0, 0);  // the tool's later places do not move the path
  const ForceStep at50ms = step(160);
  EXPECT_TRUE(in.follow_path);
  EXPECT_NEAR(in.p_p.x() - p1.x(), 0.5 * 0.2 * 0.05 * 0.05, 1e-12);
  EXPECT_NEAR(rec[0], 0.00025, 1e-12);     // path_s
  EXPECT_NEAR(rec[1], 0.2 * 0.05, 1e-12);  // path_v: a t
  EXPECT_EQ(rec[2], 0.0);                  // not yet at cruise speed
  EXPECT_EQ(at50ms.F_now, 20.0);
  step(410);  // 0.3 s into the motion (samples from the touch less 10): 1 mm + 4 mm, cruising
  EXPECT_NEAR(rec[0], 0.005, 1e-12);
  EXPECT_EQ(rec[2], 1.0);
  EXPECT_NEAR(in.v_p.x(), 0.02, 1e-12);
  const ForceStep ramp = step(415);     // the step at 5 mm began at sample 410: 5 of 10 samples
  EXPECT_NEAR(ramp.F_now, 25.0, 1e-9);  // the quintic's middle, by symmetry
  EXPECT_NEAR(in.F_p.z(), -25.0, 1e-9);
  EXPECT_EQ(step(430).F_now, 30.0);
  step(720);  // past the end (0.6 s after the motion's start at sample 110)
  EXPECT_NEAR((in.p_p - p1 - Vec3(0.01, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(in.v_p, Vec3::Zero());
  EXPECT_EQ(rec[2], 0.0);
  EXPECT_NEAR(rec[0], 0.01, 1e-12);
}

}  // namespace
}  // namespace ftlab::ops
