// The screwing part: its program sample by hand, its metrics from samples made by hand, its keys
// and its hinge as a scenario reads and plans them, and the shipped screw scenario judged on the
// nut's ground truth.
#include "ops/screw/screw.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "test_run_table.h"
#include "test_util.h"

namespace ftlab::ops {
namespace {

Mat3 Rz(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

// The tool turns 0.1 rad about the torque axis z a sample: the count passes 0.35 rad at the
// fourth turn, and from that sample the torque ramps (quintic, 3 samples) from 2 N*m to 0:
// s(1/3) = (10 - 5 + 2/3) / 27 = 0.209877. A turn about x is no turn about z.
TEST(Screw, CountsTheTurnAboutTheTorqueAxisAndReleasesByHand) {
  ScrewSpec spec;
  spec.angle = 0.35;
  spec.release_time = 0.003;
  ScrewProgram program(spec, 1e-3);
  program.Start(ForceStart{});
  LawInput in;
  double record[4] = {0, 0, 0, 0};
  auto step = [&](long k, const Mat3& R) {
    in.k = k;
    in.R_BT = R;
    ForceStep st;
    st.in = &in;
    st.F_last = st.T_last = 2.0;
    st.F_now = 5.0;
    st.T_now = 2.0;
    st.dir_T = Vec3::UnitZ();
    st.record = record;
    program.Magnitudes(&st);
    EXPECT_EQ(st.F_now, 5.0);  // the force is not the screw's
    return st.T_now;
  };
  EXPECT_EQ(step(0, Mat3::Identity()), 2.0);
  EXPECT_EQ(record[0], 0.0);
  const Mat3 tilt = Eigen::AngleAxisd(0.2, Vec3::UnitX()).toRotationMatrix();
  EXPECT_EQ(step(1, tilt), 2.0);
  EXPECT_NEAR(record[0], 0.0, 1e-15);
  step(2, Mat3::Identity());
  for (long k = 3; k <= 5; ++k) {
    EXPECT_EQ(step(k, Rz(0.1 * (k - 2))), 2.0);
    EXPECT_EQ(record[1], 0.0) << k;
  }
  EXPECT_NEAR(record[0], 0.3, 1e-12);
  EXPECT_EQ(step(6, Rz(0.4)), 2.0);  // the release's sample: the ramp starts at 2
  EXPECT_NEAR(record[0], 0.4, 1e-12);
  EXPECT_EQ(record[1], 1.0);
  EXPECT_NEAR(step(7, Rz(0.5)), 2.0 * (1 - 17.0 / 81.0), 1e-12);
  step(8, Rz(0.6));
  EXPECT_EQ(step(9, Rz(0.7)), 0.0);
  EXPECT_EQ(record[1], 1.0);
}

Sample TurnSample(long k, int phase) {
  Sample s;
  s.k = k;
  s.phase = phase;
  s.kind = TaskKind::kForceTorque;
  s.T_p = Vec3(0, 0, 2);
  s.F_p = Vec3(0, 0, -15);
  s.feedback.t = Vec3(0, 0, 2.1);
  s.feedback.f = Vec3(0, 0, -14.7);
  return s;
}

// Phase 1 turns at 2 N*m: 3 samples turning at qd = -2 rad/s with T_r 5% and F_r 2% off, one too
// slow, one released, one at another torque; the hinge from 0.5 to 0.5 - pi: half a turn.
TEST(Screw, MetricsFromSamplesByHand) {
  ScrewAccumulator acc({0.0, 2.0});
  const double nan = std::nan("");
  double idle[4] = {nan, 0, nan, nan};
  acc.Add(TurnSample(0, 0), idle, 1e-3);  // no hinge: another force phase
  EXPECT_FALSE(acc.Result().turns);
  for (long k = 1; k <= 3; ++k) {
    double rec[4] = {0.1 * k, 0, 0.5 - 0.1 * (k - 1), -2.0};
    acc.Add(TurnSample(k, 1), rec, 1e-3);
  }
  double slow[4] = {0.4, 0, 0.2, -0.05};
  acc.Add(TurnSample(4, 1), slow, 1e-3);
  Sample other = TurnSample(5, 1);
  other.T_p = Vec3(0, 0, 1.5);
  double rec5[4] = {0.5, 0, 0.1, -2.0};
  acc.Add(other, rec5, 1e-3);
  double released[4] = {0.6, 1, 0.5 - M_PI, -2.0};
  acc.Add(TurnSample(6, 1), released, 1e-3);
  const ScrewMetrics m = acc.Result();
  EXPECT_NEAR(*m.turns, 0.5, 1e-12);
  EXPECT_NEAR(*m.torque_error_rms_pct, 5.0, 1e-9);
  EXPECT_NEAR(*m.torque_error_max_pct, 5.0, 1e-9);
  EXPECT_NEAR(*m.force_error_rms_pct, 2.0, 1e-9);
  EXPECT_TRUE(acc.EndsStep(released));
  EXPECT_FALSE(acc.EndsStep(slow));
  nlohmann::json out;
  acc.Put(&out);
  EXPECT_EQ(out.size(), 4u);
  EXPECT_NEAR(out.at("screw_turns").get<double>(), 0.5, 1e-12);
  nlohmann::json none;
  ScrewAccumulator({0.0}).Put(&none);
  EXPECT_TRUE(none.at("screw_force_error_rms_pct").is_null());
}

// A screw phase's keys: it needs a torque, a hinge outside the arm, and no motion.
TEST(Screw, KeysAndTheHingeAreCheckedWhereAScenarioIsReadAndPlanned) {
  const std::string screw = test::SourcePath("scenarios/screw.yaml");
  auto error = [&](const std::vector<std::string>& sets) {
    try {
      Scenario s = LoadScenario(screw, sets);
      PlanScenario(s);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error({}), "");
  for (const char* joint : {"wrist_3", "nut", "no_such_joint"}) {
    const std::string e = error({std::string("phases.0.screw.joint=") + joint});
    EXPECT_NE(e.find(std::string("phases.0.screw.joint: '") + joint + "' is not a hinge joint of"),
              std::string::npos)
        << e;
  }
  EXPECT_NE(error({"phases.0.torque.magnitude=0"}).find("phases.0.screw: needs a torque setpoint"),
            std::string::npos);
  EXPECT_NE(error({"phases.0.screw.angle=0"})
                .find("phases.0.screw.angle: expected a finite number in (0, 3600]"),
            std::string::npos)
      << error({"phases.0.screw.angle=0"});
  EXPECT_NE(error({"phases.0.motion={path: [{line: [0.01, 0, 0]}]}"})
                .find("phases.0.screw: cannot be combined with motion"),
            std::string::npos)
      << error({"phases.0.motion={path: [{line: [0.01, 0, 0]}]}"});
}

// Screwing against the nut's hinge in the MJCF (damping b = 0.5 N*m*s/rad, friction torque
// tau_f = 1 N*m): at the programmed 2 N*m the ground truth turns it at (2 - tau_f) / b = 2 rad/s,
// the tool exerts 2 N*m about a on it and presses 15 N, the controller's own count of the tool's
// turn follows the nut, and the torque is released after one turn.
TEST(Screw, TurnsTheNutAtTheSpeedItsHingeSets) {
  const test::Table tab = test::RunTable("scenarios/screw.yaml");
  const double b = 0.5, tau_f = 1.0, T = 2.0;
  const Vec3 a(0, 0, -1);
  long steady = 0;
  double speed_err = 0, torque_err = 0, force_err = 0, count_err = 0, q_end = 0, t_load = -1;
  bool released = false;
  for (size_t i = 0; i < tab.t.rows(); ++i) {
    const double q = tab.At(i, "screw_q"), qd = tab.At(i, "screw_qd");
    q_end = q;
    count_err = std::max(count_err, std::abs(tab.At(i, "screw_angle") + q));  // nut turns about -z
    if (tab.At(i, "screw_released") == 1.0 && !released) {
      released = true;
      EXPECT_GE(tab.At(i, "screw_angle"), 2 * M_PI);
      EXPECT_LT(tab.At(i, "screw_angle"), 2 * M_PI + 0.01);
    }
    // Steady turning: the program at 2 N*m for 0.5 s, no load for 0.1 s, not released.
    const double t = tab.At(i, "t");
    if (tab.At3(i, "load_F_Wx", "load_F_Wy", "load_F_Wz").norm() > 0 ||
        tab.At3(i, "load_T_Wx", "load_T_Wy", "load_T_Wz").norm() > 0) {
      t_load = t;
    }
    if (released || t - t_load < 0.1 || t < 1.0 || tab.At3(i, "T_px", "T_py", "T_pz").norm() != T) {
      continue;
    }
    ++steady;
    speed_err = std::max(speed_err, std::abs(-qd - (T - tau_f) / b));
    torque_err =
        std::max(torque_err, std::abs(tab.At3(i, "T_truex", "T_truey", "T_truez").dot(a) - T));
    force_err =
        std::max(force_err, std::abs(tab.At3(i, "F_truex", "F_truey", "F_truez").dot(a) - 15));
  }
  EXPECT_TRUE(released);
  EXPECT_GT(steady, 1000);
  EXPECT_LT(speed_err, 0.02);   // rad/s of 2 (1%)
  EXPECT_LT(torque_err, 0.02);  // N*m of 2 (1%)
  EXPECT_LT(force_err, 0.15);   // N of 15 (1%)
  EXPECT_LT(count_err, 0.02);   // rad: the weld's twist under 2 N*m
  EXPECT_GT(-q_end / (2 * M_PI), 1.0);
  EXPECT_LT(-q_end / (2 * M_PI), 1.1);  // the nut turns on while the torque ramps down
  std::printf(
      "screw: speed error %.2g rad/s, torque %.2g N*m, force %.2g N, count %.2g rad, "
      "turns %.4f\n",
      speed_err, torque_err, force_err, count_err, -q_end / (2 * M_PI));
}

}  // namespace
}  // namespace ftlab::ops
