#include "plan/program.h"

#include <gtest/gtest.h>

#include <cmath>

#include "orientation/rotation.h"
#include "test_util.h"

namespace ftlab {
namespace {

ArmModel Arm() { return ArmModel::Load(test::ShippedArm(false)); }

TEST(Program, CartesianLineStaysOnTheLineAndInterpolatesOrientation) {
  const ArmModel arm = Arm();
  IkSolver ik(arm);
  const Vec6 q0 = (Vec6() << 0.66, -1.96, 2.08, -0.83, 2.26, -1.45).finished();
  Vec3 p0;
  Mat3 R0;
  ik.Fk(q0, &p0, &R0);
  const Vec3 p1(0.5, 0.0, 0.35);
  const Mat3 R1 = RpyToMatrix({0, 85 * M_PI / 180, 0});
  MoveLimits limits;
  JointProgram prog;
  std::string error;
  ASSERT_TRUE(PlanCartesianMove(ik, q0, p1, R1, Profile::Kind::kQuintic, limits, 1e-3, &prog,
                                &error))
      << error;
  const Vec3 dir = (p1 - p0).normalized();
  const double total_angle = RotationDistance(R0, R1);
  double prev_along = -1, prev_angle = -1;
  for (size_t k = 0; k < prog.q.size(); ++k) {
    Vec3 p;
    Mat3 R;
    ik.Fk(prog.q[k], &p, &R);  // independent: FK of the planned joints
    const double along = (p - p0).dot(dir);
    EXPECT_LT((p - p0 - along * dir).norm(), 1e-8) << k;  // on the line
    EXPECT_GE(along, prev_along - 1e-12);                 // monotone progress
    // Orientation on the geodesic R0 -> R1: angle(R0, R) + angle(R, R1) = angle(R0, R1).
    const double a0 = RotationDistance(R0, R), a1 = RotationDistance(R, R1);
    EXPECT_NEAR(a0 + a1, total_angle, 1e-8) << k;
    EXPECT_GE(a0, prev_angle - 1e-12);
    prev_along = along, prev_angle = a0;
  }
  Vec3 p_end;
  Mat3 R_end;
  ik.Fk(prog.q.back(), &p_end, &R_end);
  EXPECT_LT((p_end - p1).norm(), 1e-9);  // hits the endpoint exactly
  EXPECT_LT(RotationDistance(R_end, R1), 1e-9);
  // Joint velocity/acceleration limits, from finite differences of the samples.
  for (size_t k = 1; k + 1 < prog.q.size(); ++k) {
    const Vec6 v = (prog.q[k + 1] - prog.q[k - 1]) / 2e-3;
    const Vec6 a = (prog.q[k + 1] - 2 * prog.q[k] + prog.q[k - 1]) / 1e-6;
    EXPECT_LE(v.cwiseAbs().cwiseQuotient(limits.joint_velocity).maxCoeff(), 1.0 + 1e-6);
    EXPECT_LE(a.cwiseAbs().cwiseQuotient(limits.joint_acceleration).maxCoeff(), 1.0 + 1e-6);
  }
  // Linear speed within its limit.
  for (size_t k = 1; k < prog.p_BT.size(); ++k) {
    EXPECT_LE((prog.p_BT[k] - prog.p_BT[k - 1]).norm() / 1e-3, limits.linear_velocity * 1.001);
  }
  EXPECT_TRUE(prog.qd.front().isZero() && prog.qd.back().isZero());
}

TEST(Program, JointMoveHitsEndpointsWithinLimits) {
  const ArmModel arm = Arm();
  IkSolver ik(arm);
  const Vec6 q0 = Vec6::Zero(), q1 = (Vec6() << 1.0, -0.5, 0.3, 2.0, -1.0, 0.2).finished();
  MoveLimits limits;
  for (auto kind : {Profile::Kind::kQuintic, Profile::Kind::kTrapezoidal}) {
    const JointProgram p = PlanJointMove(ik, q0, q1, kind, limits, 1e-3);
    EXPECT_EQ(p.q.front(), q0);
    EXPECT_TRUE(p.q.back().isApprox(q1, 1e-15));
    for (const Vec6& v : p.qd) {
      EXPECT_LE(v.cwiseAbs().cwiseQuotient(limits.joint_velocity).maxCoeff(), 1.0 + 1e-9);
    }
  }
}

TEST(Program, LineOutOfReachIsReported) {
  const ArmModel arm = Arm();
  IkSolver ik(arm);
  const Vec6 q0 = (Vec6() << 0.0, -1.57, 1.57, -1.57, -1.57, 0.0).finished();
  JointProgram prog;
  std::string error;
  EXPECT_FALSE(PlanCartesianMove(ik, q0, Vec3(1.5, 0, 0.3), Mat3::Identity(),
                                 Profile::Kind::kQuintic, MoveLimits(), 1e-3, &prog, &error));
  EXPECT_NE(error.find("leaves the reachable workspace"), std::string::npos) << error;
}

}  // namespace
}  // namespace ftlab
