// The built-in control laws against hand-derived commands.
#include "control/builtin_laws.h"
#include "control/laws.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ftlab {
namespace {

constexpr double kTol = 1e-12;

Vec6 V6(double a, double b, double c, double d, double e, double f) {
  return (Vec6() << a, b, c, d, e, f).finished();
}

TEST(JointPdLaw, KpErrorMinusKdRatePlusBiasClamped) {
  JointPdGains g;
  g.kp = Vec6::Constant(100.0);
  g.kd = Vec6::Constant(10.0);
  JointPdLaw law(g);
  LawInput in;
  in.q = V6(0, 0.1, 0, 0, 0, 0);
  in.qd = V6(0, 0, 1, 0, 0, 0);
  in.q_p = V6(0.5, 0.1, 0, 0, 0, 0);
  in.bias = V6(1, 2, 3, 4, 5, 6);
  in.torque_limit = Vec6::Constant(40.0);
  const LawOutput out = law.Update(in);
  EXPECT_EQ(out.kind, LawOutput::Kind::kJointTorque);
  // Joint 1: 100 * 0.5 + 1 = 51 -> clamped to 40; joint 3: -10 * 1 + 3 = -7; others: bias.
  EXPECT_NEAR(out.value[0], 40.0, kTol);
  EXPECT_NEAR(out.value[1], 2.0, kTol);
  EXPECT_NEAR(out.value[2], -7.0, kTol);
  EXPECT_NEAR(out.value[5], 6.0, kTol);
  EXPECT_EQ(law.name(), "joint_pd");
}

TEST(JointPidLaw, OnTheProgramOnlyTheInverseDynamicsFeedForwardActs) {
  PositionGains g;
  g.bandwidth = 20.0;  // kd = 3 w = 60 1/s
  JointPidLaw law(g, 1e-3);
  LawInput in;
  in.M = 2.0 * Mat6::Identity();
  in.bias = Vec6::Constant(0.5);
  in.q = in.q_p = V6(0.1, 0.2, 0.3, 0.4, 0.5, 0.6);
  in.qd_p = Vec6::Constant(0.01);
  in.qdd_p = Vec6::Constant(3.0);
  law.Reset(in);
  const LawOutput out = law.Update(in);
  // No error: tau = M (qdd_p + kd qd_p) + bias = 2 (3 + 60 * 0.01) + 0.5 = 7.7 on every joint.
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(out.value[i], 7.7, 1e-9) << i;
}

TEST(ForceTorquePidLaw, ApproachIsVelocityControlWithOrientationHold) {
  FtLawParams p;
  p.translational_damping = 200;
  p.rotational_damping = 5;
  p.orientation_stiffness = 500;
  ForceTorquePidLaw law(p);
  LawInput in;
  in.in_contact = false;
  in.v_p = Vec3(0.01, 0, 0);
  in.twist << 0.002, 0, 0, 0, 0.1, 0;
  in.R_hold = Eigen::AngleAxisd(0.02, Vec3::UnitZ()).toRotationMatrix();
  law.Reset(in);
  const LawOutput out = law.Update(in);
  EXPECT_EQ(out.kind, LawOutput::Kind::kTcpWrench);
  // U_F = 200 (0.01 - 0.002) x = 1.6 N; U_T = -5 * 0.1 y + 500 * 0.02 z.
  EXPECT_NEAR((out.value.head<3>() - Vec3(1.6, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((out.value.tail<3>() - Vec3(0, -0.5, 10.0)).norm(), 0.0, 1e-12);
}

// With K_a, the lag behind the planned advance: stalled (v = 0) for 3 samples of 1 ms at
// v_p = 0.01 m/s, the lag is 3e-5 m and U_F = D v_p + K_a 3e-5 = 2 + 0.15 N; a reset clears it.
TEST(ForceTorquePidLaw, ApproachStiffnessPushesWithTheLagBehindThePlannedAdvance) {
  FtLawParams p;
  p.translational_damping = 200;
  p.approach_stiffness = 5000;
  ForceTorquePidLaw law(p);
  LawInput in;
  in.in_contact = false;
  in.dt = 0.001;
  in.v_p = Vec3(0.01, 0, 0);
  in.twist.setZero();
  law.Reset(in);
  law.Update(in);
  law.Update(in);
  EXPECT_NEAR(law.Update(in).value[0], 2.0 + 5000 * 3e-5, 1e-12);
  law.Reset(in);
  EXPECT_NEAR(law.Update(in).value[0], 2.0 + 5000 * 1e-5, 1e-12);
}

// With K_q, each joint pushes with a critically damped PD on its own lag behind the planned
// advance: qd_p = J^-1 (v_p; 0), lag = (qd_p - qd) dt after one sample, tau = K_q lag +
// 2 sqrt(K_q M_jj) (qd_p - qd); the wrench commanded is the one whose J^T is tau.
TEST(ForceTorquePidLaw, ApproachJointStiffnessPushesEachJointWithItsOwnLag) {
  FtLawParams p;
  p.translational_damping = 0;
  p.rotational_damping = 0;
  p.approach_joint_stiffness = 5000;
  ForceTorquePidLaw law(p);
  LawInput in;
  in.in_contact = false;
  in.dt = 0.001;
  in.v_p = Vec3(0.01, -0.004, 0.002);
  in.J << 0.1, 0.4, 0.2, 0, 0, 0.05,  //
      0.5, 0.1, 0.3, 0.1, 0, 0,         //
      0, 0.2, 0.1, 0.05, 0.1, 0,        //
      0, 1, 1, 1, 0, 0.1,               //
      1, 0, 0, 0, 1, 0,                 //
      0, 0, 0, 0, 0.1, 1;
  in.M = Vec6(2.0, 1.5, 0.8, 0.1, 0.05, 0.01).asDiagonal();
  in.qd << 0.001, 0, -0.002, 0, 0.003, 0;
  law.Reset(in);
  const LawOutput out = law.Update(in);
  Vec6 twist_p;
  twist_p << in.v_p, Vec3::Zero();
  const Vec6 qd_p = in.J.inverse() * twist_p;
  Vec6 tau;
  for (int j = 0; j < 6; ++j) {
    const double e = qd_p[j] - in.qd[j];
    tau[j] = 5000 * e * 0.001 + 2 * std::sqrt(5000 * in.M(j, j)) * e;
  }
  EXPECT_NEAR((in.J.transpose() * out.value - tau).norm(), 0.0, 1e-9);
  // The lag accumulates: a second sample adds the same lag again.
  const LawOutput second = law.Update(in);
  for (int j = 0; j < 6; ++j) tau[j] += 5000 * (qd_p[j] - in.qd[j]) * 0.001;
  EXPECT_NEAR((in.J.transpose() * second.value - tau).norm(), 0.0, 1e-9);
}

TEST(ForceTorquePidLaw, InContactWithoutModelTheFeedForwardIsTheSetpoint) {
  FtLawParams p;
  p.gains.reference_time_constant = p.gains.response_time_constant = 0.0;
  p.translational_damping = 100;
  p.rotational_damping = 2;
  ForceTorquePidLaw law(p);
  LawInput in;
  in.in_contact = true;
  in.regulate = false;  // PIDs paused: feed-forward and damping only
  in.F_p = Vec3(0, 0, -10);
  in.T_p = Vec3(0.5, 0, 0);
  in.feedback.f = Vec3(0, 0, -3);
  in.twist << 0, 0, 0.01, 0, 0, 0.2;
  law.Reset(in);
  const LawOutput out = law.Update(in);
  EXPECT_NEAR((out.value.head<3>() - Vec3(0, 0, -10 - 100 * 0.01)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((out.value.tail<3>() - Vec3(0.5, 0, -2 * 0.2)).norm(), 0.0, 1e-12);
}

TEST(ForceTorquePidLaw, ResetStartsTheReferenceModelAtTheGivenWrench) {
  FtLawParams p;  // default model: tau_c = 3 ms, tau_d = 4 ms
  p.translational_damping = p.rotational_damping = 0;
  ForceTorquePidLaw law(p);
  LawInput in;
  in.in_contact = true;
  in.regulate = false;
  in.F_p = in.feedback.f = Vec3(3, -4, 12);
  law.Reset(in);
  // Started at rest at F_p, the model's shaped feed-forward is F_p itself: no transient.
  const LawOutput out = law.Update(in);
  EXPECT_NEAR((out.value.head<3>() - Vec3(3, -4, 12)).norm(), 0.0, 1e-9);
}

// Force control with motion: along the force axis the force regulator (here its feed-forward
// and PI on the projected feedback), normal to it the path's PD + I; neither sees the other's
// error (complementary directions), by hand for n = z.
TEST(ForceTorquePidLaw, WithMotionTheForceAxisAndTheMotionDirectionsAreComplementary) {
  FtLawParams p;
  p.gains.reference_time_constant = p.gains.response_time_constant = 0.0;
  p.gains.force.ki = 100;
  p.gains.force.ts = 1e-3;
  p.translational_damping = 200;
  p.rotational_damping = 0;
  p.path_stiffness = 1e4;
  p.path_integral = 10;
  p.inertial_decoupling = false;  // the hand formulas below are without it (the next test's)
  ForceTorquePidLaw law(p);
  LawInput in;
  in.dt = 1e-3;
  in.in_contact = true;
  in.regulate = true;
  in.follow_path = true;
  in.force_axis = Vec3(0, 0, -1);  // pressing down
  in.F_p = Vec3(0, 0, -20);
  in.feedback.f = Vec3(6, -3, -18);  // 2 N short along n, and 6.7 N of friction
  in.p_p = Vec3(0.6, 0.1, 0.45);
  in.p_BT = Vec3(0.6 - 1e-4, 0.1 + 2e-4, 0.4503);  // 0.1 mm behind, 0.2 mm aside, 0.3 mm up
  in.v_p = Vec3(0.02, 0, 0);
  in.twist << 0.019, 0.001, -0.002, 0, 0, 0;
  law.Reset(in);
  const Vec3 U = law.Update(in).value.head<3>();
  // Along n (-z): the feed-forward 20 N plus ki Ts e = 100 * 1e-3 * 2 = 0.2 N more push, and
  // the damping -200 v_z = +0.4 N (against the tool's downward velocity): U_z = -20.2 + 0.4.
  EXPECT_NEAR(U.z(), -20.2 - 200 * (-0.002), 1e-9);
  // Normal to it: K (e + K_i Ts e_across) + D (v_p - v) per axis; the integral acts across the
  // path only (it moves along x), and the friction is no input.
  const double ex = 1e-4, ey = -2e-4;
  EXPECT_NEAR(U.x(), 1e4 * ex + 200 * (0.02 - 0.019), 1e-9);
  EXPECT_NEAR(U.y(), 1e4 * (ey + 10 * 1e-3 * ey) + 200 * (0 - 0.001), 1e-9);
  // Complementary: a force error changes only U_z, a path error only U_x, U_y.
  ForceTorquePidLaw a(p), b(p);
  LawInput f = in, q = in;
  f.feedback.f.z() = -10;  // 10 N short
  q.p_p.x() += 1e-3;       // 1 mm further along
  a.Reset(f);
  b.Reset(q);
  const Vec3 Uf = a.Update(f).value.head<3>(), Uq = b.Update(q).value.head<3>();
  EXPECT_NEAR(Uf.x(), U.x(), 1e-12);
  EXPECT_NEAR(Uf.y(), U.y(), 1e-12);
  EXPECT_LT(Uf.z(), U.z() - 0.5);
  EXPECT_NEAR(Uq.z(), U.z(), 1e-12);
  EXPECT_NEAR(Uq.y(), U.y(), 1e-12);
  EXPECT_NEAR(Uq.x() - U.x(), 1e4 * 1e-3, 1e-9);
  // At rest (v_p = 0) the integral takes the whole error.
  ForceTorquePidLaw r(p);
  LawInput still = in;
  still.v_p.setZero();
  r.Reset(still);
  const Vec3 Ur = r.Update(still).value.head<3>();
  EXPECT_NEAR(Ur.x(), 1e4 * (ex + 10 * 1e-3 * ex) + 200 * (0 - 0.019), 1e-9);
}

// The inertial decoupling, against the constrained dynamics solved on their own: an arm (random
// J, random inertia M) whose TCP a surface holds still along n, driven by J^T of the law's
// command less the contact's sensed share outside n (friction, torque), presses the surface with
// the Lagrange multiplier of that constraint. With the decoupling that push is the regulator's
// own normal command (the command without it, along n), whatever the motion directions command;
// without it the motion's acceleration adds to it. The decoupling changes U along n only.
TEST(ForceTorquePidLaw, InertialDecouplingLeavesTheSurfaceTheRegulatorsNormalCommand) {
  FtLawParams p;
  p.gains.reference_time_constant = p.gains.response_time_constant = 0.0;
  p.gains.force.ki = 100;
  p.gains.force.ts = 1e-3;
  p.path_stiffness = 1e4;
  p.orientation_stiffness = 300;
  LawInput in;
  in.dt = 1e-3;
  in.in_contact = in.regulate = in.follow_path = true;
  const Vec3 n = Vec3(0.1, -0.2, -1).normalized();
  in.force_axis = n;
  in.F_p = 20 * n;
  in.feedback.f = 19 * n + Vec3(6, 3, 0).cross(n);  // 1 N short, friction across n
  in.feedback.t = Vec3(0.05, -0.02, 0.01);
  in.p_p = Vec3(0.6, 0.1, 0.45);
  in.p_BT = in.p_p + Vec3(-3e-4, 2e-4, 1e-4);
  in.v_p = Vec3(0.02, 0, 0);
  in.twist << 0.015, 0.002, -0.001, 0.01, -0.02, 0.0;
  in.R_hold = Eigen::AngleAxisd(0.02, Vec3::UnitY()).toRotationMatrix();
  std::srand(7);
  in.J = Mat6::Identity() + 0.3 * Mat6::Random();
  const Mat6 A = Mat6::Random();
  in.M = A * A.transpose() + 0.5 * Mat6::Identity();
  FtLawParams p_off = p;
  p_off.inertial_decoupling = false;
  ForceTorquePidLaw on(p), off(p_off);
  on.Reset(in);
  off.Reset(in);
  const Vec6 U_on = on.Update(in).value, U_off = off.Update(in).value;
  const Vec3 dU = U_on.head<3>() - U_off.head<3>();
  EXPECT_NEAR((dU - dU.dot(n) * n).norm(), 0.0, 1e-12);
  EXPECT_NEAR((U_on.tail<3>() - U_off.tail<3>()).norm(), 0.0, 1e-12);
  EXPECT_GT(std::abs(dU.dot(n)), 1e-3);  // it does act here
  // KKT: M qdd - J^T c lambda = J^T (U - W_t),  c^T J qdd = 0, c = (n; 0), W_t the sensed wrench
  // outside n. lambda is the surface's push back on the tool along -n: the tool presses with it.
  auto press = [&](const Vec6& U) {
    Vec6 c, W_t;
    c << n, Vec3::Zero();
    W_t << in.feedback.f - in.feedback.f.dot(n) * n, in.feedback.t;
    Eigen::Matrix<double, 7, 7> K = Eigen::Matrix<double, 7, 7>::Zero();
    Eigen::Matrix<double, 7, 1> rhs = Eigen::Matrix<double, 7, 1>::Zero();
    K.topLeftCorner<6, 6>() = in.M;
    K.topRightCorner<6, 1>() = in.J.transpose() * c;
    K.bottomLeftCorner<1, 6>() = c.transpose() * in.J;
    rhs.head<6>() = in.J.transpose() * (U - W_t);
    return Eigen::Matrix<double, 7, 1>(K.fullPivLu().solve(rhs))(6);
  };
  EXPECT_NEAR(press(U_on), U_off.head<3>().dot(n), 1e-9);
  EXPECT_GT(std::abs(press(U_off) - U_off.head<3>().dot(n)), 1e-3);
  // A contact that barely holds (sensed push below |F_p| / 2 = 10 N): no decoupling.
  LawInput loose = in;
  loose.feedback.f = 9.9 * n + Vec3(6, 3, 0).cross(n);
  ForceTorquePidLaw on2(p), off2(p_off);
  on2.Reset(loose);
  off2.Reset(loose);
  EXPECT_EQ(on2.Update(loose).value, off2.Update(loose).value);
}

TEST(Laws, NamesAreTheScenarioKeys) {
  EXPECT_EQ(BuiltInLawFor("joint_pd"), "joint_pd");
  EXPECT_EQ(BuiltInLawFor("move"), "joint_pid");
  EXPECT_EQ(BuiltInLawFor("hold"), "joint_pid");
  EXPECT_EQ(BuiltInLawFor("force_torque"), "ft_pid");
  EXPECT_EQ(JointPidLaw(PositionGains{}, 1e-3).name(), "joint_pid");
  EXPECT_EQ(ForceTorquePidLaw(FtLawParams{}).name(), "ft_pid");
}

}  // namespace
}  // namespace ftlab
