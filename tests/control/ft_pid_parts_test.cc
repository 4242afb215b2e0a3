// ft_pid's modes as parts, each on its own against hand-derived commands, and the law that
// composes them: one regulator shared by the contact and the motion.
#include <gtest/gtest.h>

#include <cmath>

#include "control/laws.h"

namespace ftlab {
namespace {

// A path-following sample's input: 1 ms samples, J = M = I (the decoupling sees no coupling),
// the PIDs paused (feed-forward only), the force along `axis`.
LawInput PathInput(const Vec3& axis) {
  LawInput in;
  in.dt = 1e-3;
  in.force_axis = axis;
  in.J = Mat6::Identity();
  in.M = Mat6::Identity();
  in.regulate = false;
  return in;
}

FtLawParams PlainParams() {
  FtLawParams p;
  p.gains.reference_time_constant = p.gains.response_time_constant = 0.0;  // plain eq. 13
  p.gains.force.ki = 100;
  p.gains.force.ts = 1e-3;
  p.gains.torque.ki = 0;
  p.translational_damping = 200;
  p.rotational_damping = 5;
  p.orientation_stiffness = 0;
  return p;
}

// D_r = 5, K_o = 500, w = 0.1 y, R_hold a 0.02 rad turn about z from R = I:
// -5 * 0.1 y + 500 * 0.02 z.
TEST(FtPidParts, FreeRotationIsTheDampingAndTheOrientationHold) {
  FtLawParams p;
  p.rotational_damping = 5;
  p.orientation_stiffness = 500;
  LawInput in;
  in.twist << 0, 0, 0, 0, 0.1, 0;
  in.R_hold = Eigen::AngleAxisd(0.02, Vec3::UnitZ()).toRotationMatrix();
  EXPECT_NEAR((ft_pid::FreeRotation(p, in) - Vec3(0, -0.5, 10.0)).norm(), 0.0, 1e-12);
}

// With the held orientation's rate w_p the damping acts on w_p - w: 5 (0.3 z - 0.1 y).
TEST(FtPidParts, FreeRotationDampsTheRateRelativeToTheReference) {
  FtLawParams p;
  p.rotational_damping = 5;
  p.orientation_stiffness = 0;
  LawInput in;
  in.twist << 0, 0, 0, 0, 0.1, 0;
  EXPECT_NEAR((ft_pid::FreeRotation(p, in, Vec3(0, 0, 0.3)) - Vec3(0, -0.5, 1.5)).norm(), 0.0,
              1e-12);
}

// The path's mode takes w_p from R_hold's last two samples: R_hold turning about z at 0.4 rad/s
// (1 ms samples), the tool turning with it at the same rate and on it: no rotational command at
// the second sample (at the first there is no rate yet: D_r w = 5 * 0.4 against the turn). A
// sample skipped (k jumps by 2) starts the rate again.
TEST(FtPidParts, PathFollowingDampsTheToolsTurnRelativeToTheHeldOrientation) {
  FtLawParams p = PlainParams();
  p.orientation_stiffness = 500;
  ForceTorqueRegulator reg(p.gains);
  ft_pid::PathFollowing path;
  LawInput in = PathInput(Vec3::UnitX());
  in.twist << 0, 0, 0, 0, 0, 0.4;
  reg.Reset(in.F_p, in.T_p);
  Vec3 U_F, U_T;
  auto at = [&](long k) {
    in.k = k;
    in.R_hold = Eigen::AngleAxisd(0.4 * k * 1e-3, Vec3::UnitZ()).toRotationMatrix();
    in.R_BT = in.R_hold;
    path.Update(p, in, &reg, &U_F, &U_T);
    return U_T;
  };
  EXPECT_NEAR((at(10) - Vec3(0, 0, -5 * 0.4)).norm(), 0, 1e-12);
  EXPECT_NEAR(at(11).norm(), 0, 1e-9);
  EXPECT_NEAR((at(13) - Vec3(0, 0, -5 * 0.4)).norm(), 0, 1e-12);
  EXPECT_NEAR(at(14).norm(), 0, 1e-9);
  path.Reset();
  EXPECT_NEAR((at(15) - Vec3(0, 0, -5 * 0.4)).norm(), 0, 1e-12);
}

// Stalled at v = 0 behind v_p = 0.02 x: D_t v_p = 4 N, and with K_a = 1000 after two 1 ms
// samples the lag is 4e-5 m, +0.04 N; Reset clears the lag.
TEST(FtPidParts, ApproachPushIntegratesTheLagAndResetClearsIt) {
  FtLawParams p = PlainParams();
  p.approach_stiffness = 1000;
  ft_pid::ApproachPush push;
  LawInput in;
  in.dt = 1e-3;
  in.v_p = Vec3(0.02, 0, 0);
  Vec3 U_F, U_T;
  push.Update(p, in, &U_F, &U_T);
  EXPECT_NEAR(U_F.x(), 4.0 + 1000 * 2e-5, 1e-12);
  push.Update(p, in, &U_F, &U_T);
  EXPECT_NEAR(U_F.x(), 4.0 + 1000 * 4e-5, 1e-12);
  EXPECT_NEAR(U_F.tail<2>().norm() + U_T.norm(), 0.0, 1e-15);
  push.Reset();
  push.Update(p, in, &U_F, &U_T);
  EXPECT_NEAR(U_F.x(), 4.0 + 1000 * 2e-5, 1e-12);
}

// In contact, still: feed-forward F_p plus the integral ki ts (F_p - F_r) per sample, less D_t v.
// F_p = -10 z, F_r = -6 z, ki = 100, ts = 1 ms: the integral adds -0.4 N a sample (the first
// sample already carries one step), and D_t v = 200 * 0.01 N.
TEST(FtPidParts, HoldContactIsTheRegulatorPlusTheDamping) {
  const FtLawParams p = PlainParams();
  ForceTorqueRegulator reg(p.gains);
  LawInput in;
  in.F_p = Vec3(0, 0, -10);
  in.feedback.f = Vec3(0, 0, -6);
  in.twist << 0, 0, 0.01, 0, 0, 0;
  reg.Reset(in.F_p, in.T_p);
  Vec3 U_F, U_T;
  ft_pid::HoldContact(p, in, &reg, &U_F, &U_T);
  const double first = U_F.z();
  ft_pid::HoldContact(p, in, &reg, &U_F, &U_T);
  // The integral's step per sample: ki ts e = 100 * 1e-3 * (-4) = -0.4 N.
  EXPECT_NEAR(U_F.z() - first, -0.4, 1e-12);
  EXPECT_NEAR(first, -10 - 0.4 - 200 * 0.01, 1e-12);
  EXPECT_NEAR(U_F.head<2>().norm(), 0.0, 1e-15);
}

// With motion along x on a surface with normal n = z: across n the path's PD, K_p e + D_t
// (v_p - v); along n the regulator's command less D_t v_n. With J = M = I the decoupling is 0.
TEST(FtPidParts, PathFollowingSplitsTheAxesByHand) {
  FtLawParams p = PlainParams();
  p.path_stiffness = 1e4;
  p.path_integral = 0;
  ForceTorqueRegulator reg(p.gains);
  ft_pid::PathFollowing path;
  LawInput in = PathInput(Vec3::UnitZ());
  in.F_p = Vec3(0, 0, -10);
  in.feedback.f = Vec3(1, 0, -10);  // friction along x is no error of either loop
  in.p_p = Vec3(0.001, -0.0005, 0.3);
  in.p_BT = Vec3(0, 0, 0.2);
  in.v_p = Vec3(0.01, 0, 0);
  in.twist << 0.004, 0, 0.001, 0, 0, 0;
  reg.Reset(in.F_p, in.T_p);
  Vec3 U_F, U_T;
  path.Update(p, in, &reg, &U_F, &U_T);
  EXPECT_NEAR(U_F.x(), 1e4 * 0.001 + 200 * (0.01 - 0.004), 1e-9);
  EXPECT_NEAR(U_F.y(), 1e4 * -0.0005, 1e-9);
  EXPECT_NEAR(U_F.z(), -10 - 200 * 0.001, 1e-9);  // the 0.1 m normal offset is no path error
}

// The decoupling by hand: J's linear block couples z to x (J_zx = a), M = I, so L = J J^T has
// L_xz = a, L_zz = 1 + a^2; c = z; the net wrench outside the axis W = (P_t (U_F - F_r); 0)
// pushes along n by a W_x / (1 + a^2), which the command takes away.
TEST(FtPidParts, InertialDecouplingTakesAwayTheCoupledPush) {
  FtLawParams p = PlainParams();
  p.path_stiffness = 1e4;
  p.path_integral = 0;
  p.translational_damping = 0;
  p.rotational_damping = 0;
  const double a = 0.5;
  LawInput in = PathInput(Vec3::UnitZ());
  in.J(2, 0) = a;
  in.F_p = Vec3(0, 0, -10);
  in.feedback.f = Vec3(0, 0, 10);  // the sensed push along n (the tool on the surface)
  in.p_p = Vec3(0.001, 0, 0);
  Vec3 U_F_off, U_F_on, U_T;
  {
    p.inertial_decoupling = false;
    ForceTorqueRegulator reg(p.gains);
    reg.Reset(in.F_p, in.T_p);
    ft_pid::PathFollowing path;
    path.Update(p, in, &reg, &U_F_off, &U_T);
  }
  {
    p.inertial_decoupling = true;
    ForceTorqueRegulator reg(p.gains);
    reg.Reset(in.F_p, in.T_p);
    ft_pid::PathFollowing path;
    path.Update(p, in, &reg, &U_F_on, &U_T);
  }
  const double W_x = U_F_off.x() - in.feedback.f.x();  // 1e4 * 0.001 = 10 N
  EXPECT_NEAR(W_x, 10.0, 1e-9);
  EXPECT_NEAR(U_F_on.z() - U_F_off.z(), -a * W_x / (1 + a * a), 1e-9);
  EXPECT_NEAR((U_F_on.head<2>() - U_F_off.head<2>()).norm(), 0.0, 1e-12);
}

// The composed law: its mode follows in_contact / follow_path, and the regulator's integral
// carries over from the still contact into the motion (one regulator, not one per mode).
TEST(FtPidParts, TheLawComposesTheModesAroundOneRegulator) {
  FtLawParams p = PlainParams();
  p.path_stiffness = 0;
  p.path_integral = 0;
  p.translational_damping = 0;
  p.rotational_damping = 0;
  p.inertial_decoupling = false;
  ForceTorquePidLaw law(p);
  LawInput in;
  in.dt = 1e-3;
  in.force_axis = Vec3::UnitZ();
  in.F_p = Vec3(0, 0, -10);
  in.feedback.f = Vec3(0, 0, -6);
  in.v_p = Vec3(0.01, 0, 0);
  law.Reset(in);
  EXPECT_NEAR(law.Update(in).value.norm(), 0.0, 1e-12);  // approach with D_t = 0: no push

  in.in_contact = true;
  const double z1 = law.Update(in).value[2];
  EXPECT_NEAR(z1, -10 - 0.4, 1e-12);
  in.follow_path = true;
  const double z2 = law.Update(in).value[2];
  // The motion's first sample continues the contact's integral: one more step of -0.4 N.
  EXPECT_NEAR(z2 - z1, -0.4, 1e-12);
}

}  // namespace
}  // namespace ftlab
