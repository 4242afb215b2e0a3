// The motion part's keys as a scenario reads them (its program and metrics run in the shipped
// follow_* scenarios: tests/sim/contact_stage_test.cc, and the metrics recomputed from the CSV).
#include "ops/motion/motion.h"

#include <gtest/gtest.h>

#include "scenario/scenario.h"
#include "test_util.h"

namespace ftlab::ops {
namespace {

// Phase k's motion as read.
const MotionSpec& Motion(const Scenario& s, size_t k) {
  for (const PartUse& use : std::get<ForceTorquePhase>(s.phases[k].spec).parts) {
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
  auto error = [&](const std::string& set) {
    try {
      LoadScenario(curve, {set});
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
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
  EXPECT_EQ(fp[0].ramp_time, 0.015);  // follow_line's force.ramp_time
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

}  // namespace
}  // namespace ftlab::ops
