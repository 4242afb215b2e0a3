// The force_torque kind's task: the approach, the touch, ramps counted in samples, the default
// start of the regulation; the setpoints' frames.
#include "ops/force_torque/force_torque.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "control/builtin_laws.h"
#include "test_util.h"

namespace ftlab::ops {
namespace {

constexpr double kTs = 1e-3;

// A spec as the reader leaves it: the ft_pid law's default gains.
ForceTorqueSpec Spec() {
  ForceTorqueSpec ft;
  ft.gains = DefaultParams(*TaskLaws().Find("ft_pid"));
  return ft;
}

std::unique_ptr<Task> MakeTask(const ForceTorqueSpec& spec) {
  static const PhasePlan kPlan;
  TaskContext ctx;
  ctx.plan = &kPlan;
  ctx.dt = kTs;
  return spec.MakeTask(ctx);
}

ArmState State(const Vec6& q = Vec6::Zero()) { return test::TaskState(q); }
LawInput At(long k) { return test::SampleAt(k, kTs); }

TEST(ForceTorqueTask, ApproachTouchRampAndRegulation) {
  ForceTorqueSpec ft = Spec();
  ft.approach = true;
  ft.approach_speed = 0.004;
  ft.touch_threshold = 1.0;
  ft.force.magnitude = 20.0;
  ft.force.direction = Vec3::UnitZ();
  ft.force.frame = SetpointSpec::Frame::kTool;  // along the tool's z at the phase start
  ft.force.ramp_time = 0.010;                   // 10 samples
  ft.regulate_after_touch = 0.005;              // 5 samples
  auto task = MakeTask(ft);
  const ArmState st = State();
  const Vec3 dir = st.R_BT.col(2);
  LawInput in = At(100);
  task->Start(st, &in);
  TaskStatus ts;
  // Free space: below the threshold, velocity along the direction, no wrench program.
  in = At(100);
  in.feedback.f = 0.5 * dir;
  task->Program(st, &in, &ts);
  EXPECT_FALSE(in.in_contact);
  EXPECT_FALSE(ts.touched_now);
  EXPECT_LT((in.v_p - 0.004 * dir).norm(), 1e-15);
  EXPECT_EQ(in.F_p, Vec3::Zero());
  // The touch: 3 N along the direction; the law restarts from the measured 3 N.
  in = At(101);
  in.feedback.f = 3.0 * dir + Vec3(0.1, 0, 0).cross(dir);
  task->Program(st, &in, &ts);
  EXPECT_TRUE(in.in_contact && ts.touched_now);
  const double F0 = in.feedback.f.dot(dir);
  EXPECT_LT((ts.reset.f - F0 * dir).norm(), 1e-15);
  EXPECT_LT((in.F_p - F0 * dir).norm(), 1e-15);
  EXPECT_FALSE(in.regulate);
  // Five samples later the PIDs run; ten samples later the program is at 20 N, exactly.
  in = At(105);
  task->Program(st, &in, &ts);
  EXPECT_FALSE(in.regulate);
  EXPECT_FALSE(ts.touched_now);
  in = At(106);
  task->Program(st, &in, &ts);
  EXPECT_TRUE(in.regulate);
  EXPECT_LT((in.F_p - (F0 + 0.5 * (20.0 - F0)) * dir).norm(), 1e-12);  // halfway: s(1/2) = 1/2
  in = At(111);
  task->Program(st, &in, &ts);
  EXPECT_EQ(in.F_p, 20.0 * dir);
  EXPECT_TRUE(ts.force);
  EXPECT_FALSE(ts.joint_reference);
}

TEST(ForceTorqueTask, StartingInContactTheFirstSampleIsTheTouch) {
  ForceTorqueSpec ft = Spec();
  ft.force.magnitude = 10;
  ft.force.initial = 4;
  ft.force.direction = Vec3::UnitX();
  auto task = MakeTask(ft);
  LawInput in = At(0);
  task->Start(State(), &in);
  EXPECT_EQ(in.F_p, Vec3(4, 0, 0));  // the law starts from the initial setpoint
  TaskStatus ts;
  task->Program(State(), &in, &ts);
  EXPECT_TRUE(ts.touched_now && in.in_contact && in.regulate);
  EXPECT_EQ(in.F_p, Vec3(10, 0, 0));  // a step (no ramp)
  task->Program(State(), &in, &ts);
  EXPECT_FALSE(ts.touched_now);
}

// Without regulate_after, the PIDs start after the force ramp and four reference time constants
// (the gains' response_time_constant), in whole samples.
TEST(ForceTorqueSpec, RegulationStartsAfterTheRampAndFourTimeConstantsByDefault) {
  ForceTorqueSpec ft = Spec();
  ft.force.ramp_time = 0.02;
  ft.gains["response_time_constant"] = 0.005;
  EXPECT_NEAR(ft.RegulateAfterTouch(kTs), 0.02 + 4 * 0.005, 1e-15);
  ft.regulate_after_touch = 0.0;  // given: as given
  EXPECT_EQ(ft.RegulateAfterTouch(kTs), 0.0);
}

TEST(SetpointDirection, BaseWorldAndToolFramesByHand) {
  SetpointSpec sp;
  sp.direction = Vec3(1, 0, 0);
  const Mat3 R_BT = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()).toRotationMatrix();  // a = +x_B
  const Mat3 R_WB = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
  sp.frame = SetpointSpec::Frame::kBase;
  EXPECT_EQ(SetpointDirection(sp, R_BT, R_WB), Vec3(1, 0, 0));
  sp.frame = SetpointSpec::Frame::kTool;  // the tool's x = R_BT x = (0, 0, -1) in B
  EXPECT_NEAR((SetpointDirection(sp, R_BT, R_WB) - Vec3(0, 0, -1)).norm(), 0.0, 1e-15);
  sp.frame = SetpointSpec::Frame::kWorld;  // W's x seen from a base turned +90 deg: (0, -1, 0)
  EXPECT_NEAR((SetpointDirection(sp, R_BT, R_WB) - Vec3(0, -1, 0)).norm(), 0.0, 1e-15);
}

}  // namespace
}  // namespace ftlab::ops
