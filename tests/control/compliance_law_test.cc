// The baseline compliance law (control/compliance_law.h) against hand-derived commands and a
// hand-written contact that shares no code with it.
#include "control/compliance_law.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ftlab {
namespace {

// A "cartesian" arm: J = I, so joint i is TCP coordinate i; M = m I; no bias.
LawInput CartesianArm(double m) {
  LawInput in;
  in.dt = 1e-3;
  in.M = m * Mat6::Identity();
  in.J = Mat6::Identity();
  return in;
}

TEST(ComplianceLaw, OneSampleOfTheVirtualArmAndItsTracking) {
  ComplianceParams p;
  p.force_kp = 7;
  p.force_ki = 0;
  p.damping = 500;
  p.orientation_stiffness = 0;
  p.position_bandwidth = 100;
  ComplianceLaw law(p);
  LawInput in = CartesianArm(2.0);
  in.in_contact = true;
  in.F_p = Vec3(10, 0, 0);
  law.Reset(in);
  const LawOutput out = law.Update(in);
  // W_x = 7 * 10 = 70 N -> qdd_c = 35, qd_c = 0.035, q_c = 3.5e-5 (semi-implicit Euler);
  // tau_x = 2 (100^2 * 3.5e-5 + 2 * 100 * 0.035) = 2 (0.35 + 7) = 14.7.
  EXPECT_EQ(out.kind, LawOutput::Kind::kJointTorque);
  EXPECT_NEAR(out.value[0], 14.7, 1e-9);
  for (int i = 1; i < 6; ++i) EXPECT_NEAR(out.value[i], 0.0, 1e-12) << i;
  EXPECT_EQ(law.name(), "compliance");
}

TEST(ComplianceLaw, AtTheSetpointAndAtRestItCommandsTheBiasOnly) {
  ComplianceLaw law(ComplianceParams{});
  LawInput in = CartesianArm(3.0);
  in.in_contact = true;
  in.F_p = Vec3(5, -2, 1);
  in.T_p = Vec3(0.1, 0.2, 0.3);
  in.feedback.f = in.F_p;
  in.feedback.t = in.T_p;
  in.bias = Vec6::Constant(0.25);
  law.Reset(in);
  for (int k = 0; k < 10; ++k) {
    const LawOutput out = law.Update(in);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(out.value[i], 0.25, 1e-12) << k << " " << i;
  }
}

TEST(ComplianceLaw, WithMotionForceAndPathActOnComplementaryDirections) {
  ComplianceParams p;
  p.orientation_stiffness = 0;
  p.force_kp = 1;
  p.force_ki = 0;
  p.path_stiffness = 1000;
  LawInput in = CartesianArm(1.0);
  in.in_contact = true;
  in.follow_path = true;
  in.force_axis = Vec3(1, 0, 0);
  // A force error only across the force axis, and a path error only along it: neither acts.
  in.F_p = Vec3(0, 3, 0);
  in.p_p = Vec3(0.01, 0, 0);
  {
    ComplianceLaw law(p);
    law.Reset(in);
    EXPECT_NEAR(law.Update(in).value.norm(), 0.0, 1e-12);
  }
  // A force error along it and a path error across it: each acts on its own direction only.
  in.F_p = Vec3(3, 0, 0);
  in.p_p = Vec3(0, 0.002, 0);
  ComplianceLaw law(p);
  law.Reset(in);
  const Vec6 tau = law.Update(in).value;
  // x: W = 3 -> qd_c = 3e-3, q_c = 3e-6; y: W = 1000 * 0.002 = 2 -> qd_c = 2e-3, q_c = 2e-6.
  const double w = p.position_bandwidth;
  EXPECT_NEAR(tau[0], w * w * 3e-6 + 2 * w * 3e-3, 1e-12);
  EXPECT_NEAR(tau[1], w * w * 2e-6 + 2 * w * 2e-3, 1e-12);
  for (int i = 2; i < 6; ++i) EXPECT_NEAR(tau[i], 0.0, 1e-12) << i;
}

TEST(ComplianceLaw, TorquesAreClampedToTheLimits) {
  ComplianceParams p;
  p.force_kp = 1000;
  ComplianceLaw law(p);
  LawInput in = CartesianArm(1.0);
  in.in_contact = true;
  in.F_p = Vec3(100, -100, 0);
  in.torque_limit = Vec6::Constant(3.0);
  law.Reset(in);
  const Vec6 tau = law.Update(in).value;
  EXPECT_DOUBLE_EQ(tau[0], 3.0);
  EXPECT_DOUBLE_EQ(tau[1], -3.0);
}

// A 1-D mass pressed against a spring wall, integrated here with its own explicit steps: the
// proportional force loop alone drives the contact force to the setpoint (the virtual arm
// integrates the force error), without overshoot at a damping above the critical one.
TEST(ComplianceLaw, AProportionalLoopReachesTheForceOnASpringWall) {
  ComplianceParams p;
  p.force_kp = 2;
  p.force_ki = 0;
  p.damping = 400;
  p.orientation_stiffness = 0;
  p.position_bandwidth = 100;
  const double m = 2.0, k_wall = 2e4, x_wall = 0.0, dt = 1e-4;  // the plant at 10 kHz
  ComplianceLaw law(p);
  LawInput in = CartesianArm(m);
  in.in_contact = true;
  in.F_p = Vec3(20, 0, 0);
  double x = 0.0, v = 0.0, f_max = 0.0;
  law.Reset(in);
  for (int k = 0; k < 3000; ++k) {
    const double f = x > x_wall ? k_wall * (x - x_wall) : 0.0;
    in.q[0] = in.p_BT[0] = x;
    in.qd[0] = in.twist[0] = v;
    in.feedback.f = Vec3(f, 0, 0);
    const double tau = law.Update(in).value[0];
    for (int s = 0; s < 10; ++s) {  // the plant at 10x the controller's rate, torque held
      const double fs = x > x_wall ? k_wall * (x - x_wall) : 0.0;
      v += dt * (tau - fs) / m;
      x += dt * v;
    }
    f_max = std::max(f_max, k_wall * std::max(x - x_wall, 0.0));
  }
  EXPECT_NEAR(k_wall * x, 20.0, 1e-6);
  EXPECT_LT(f_max, 20.0 * 1.005);
}

TEST(ComplianceLaw, TheFactoryDeclaresTheParametersWithTheStructsDefaults) {
  const LawFactory f = ComplianceLawFactory();
  const ComplianceParams d;
  EXPECT_EQ(f.name, "compliance");
  ASSERT_EQ(f.tasks, std::vector<std::string>{"force_torque"});
  LawParams values;
  for (const LawParam& lp : f.params) {
    EXPECT_GE(lp.def, lp.min) << lp.name;
    EXPECT_LE(lp.def, lp.max) << lp.name;
    values[lp.name] = lp.def;
  }
  EXPECT_EQ(values.at("force_kp"), d.force_kp);
  EXPECT_EQ(values.at("torque_ki"), d.torque_ki);
  EXPECT_EQ(values.at("damping"), d.damping);
  EXPECT_EQ(values.at("position_bandwidth"), d.position_bandwidth);
  EXPECT_EQ(values.size(), 9u);
  EXPECT_NE(f.make(values, 1e-3), nullptr);
}

}  // namespace
}  // namespace ftlab
