// The Program block: each task's setpoints, the touch, ramps counted in samples, and which
// phases keep their law.
#include "sim/tasks.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

#include "test_util.h"

namespace ftlab {
namespace {

constexpr double kTs = 1e-3;

struct Fixture {
  Scenario s;
  RunPlan plan{ArmModel::Load(test::ShippedArm())};
  Fixture() { s.controller_period = kTs; }
  int Add(Phase ph, PhasePlan pp = {}) {
    s.phases.push_back(std::move(ph));
    plan.phases.push_back(std::move(pp));
    return static_cast<int>(s.phases.size()) - 1;
  }
};

ArmState State(const Vec6& q) {
  ArmState st;
  st.q = q;
  st.qd.setZero();
  st.R_BT = Eigen::AngleAxisd(0.3, Vec3::UnitY()).toRotationMatrix();
  return st;
}

LawInput At(long k) {
  LawInput in;
  in.k = k;
  in.t = k * kTs;
  in.dt = kTs;
  return in;
}

TEST(QuinticRamp, EndsAndMiddleByHand) {
  EXPECT_EQ(QuinticRamp(2.0, 12.0, 0, 10), 2.0);
  EXPECT_EQ(QuinticRamp(2.0, 12.0, 10, 10), 12.0);  // exactly the final value
  EXPECT_EQ(QuinticRamp(2.0, 12.0, 25, 10), 12.0);
  EXPECT_NEAR(QuinticRamp(2.0, 12.0, 5, 10), 7.0, 1e-12);  // s(1/2) = 1/2 by symmetry
  // s(u) = 10u^3 - 15u^4 + 6u^5 at u = 0.3: 0.16308.
  EXPECT_NEAR(QuinticRamp(0.0, 1.0, 3, 10), 0.16308, 1e-12);
  EXPECT_EQ(QuinticRamp(2.0, 12.0, 0, 0), 12.0);  // no ramp: a step
}

TEST(ForceTorqueTask, ApproachTouchRampAndRegulation) {
  Fixture f;
  Phase ph;
  ph.name = "press";
  ph.controller = "force_torque";
  ForceTorquePhase ft;
  ft.approach = true;
  ft.approach_speed = 0.004;
  ft.touch_threshold = 1.0;
  ft.force.magnitude = 20.0;
  ft.force.direction = Vec3::UnitZ();
  ft.force.frame = SetpointSpec::Frame::kTool;  // along the tool's z at the phase start
  ft.force.ramp_time = 0.010;  // 10 samples
  ph.spec = ft;
  PhasePlan pp;
  pp.regulate_after_touch = 0.005;  // 5 samples
  const int k = f.Add(ph, pp);
  auto task = MakeTask(f.s, f.plan, k, false);
  const ArmState st = State(Vec6::Zero());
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
  Fixture f;
  Phase ph;
  ph.controller = "force_torque";
  ForceTorquePhase ft;
  ft.force.magnitude = 10;
  ft.force.initial = 4;
  ft.force.direction = Vec3::UnitX();
  ph.spec = ft;
  auto task = MakeTask(f.s, f.plan, f.Add(ph), false);
  LawInput in = At(0);
  task->Start(State(Vec6::Zero()), &in);
  EXPECT_EQ(in.F_p, Vec3(4, 0, 0));  // the law starts from the initial setpoint
  TaskStatus ts;
  task->Program(State(Vec6::Zero()), &in, &ts);
  EXPECT_TRUE(ts.touched_now && in.in_contact && in.regulate);
  EXPECT_EQ(in.F_p, Vec3(10, 0, 0));  // a step (no ramp)
  task->Program(State(Vec6::Zero()), &in, &ts);
  EXPECT_FALSE(ts.touched_now);
}

TEST(PositionTasks, TargetsProgramsAndHolds) {
  Fixture f;
  const Vec6 q_start = Vec6::Constant(0.1), target = Vec6::Constant(0.5);
  Phase pd;
  pd.controller = "joint_pd";
  pd.spec = JointPdPhase{};
  PhasePlan pdp;
  pdp.target_q = target;
  auto t1 = MakeTask(f.s, f.plan, f.Add(pd, pdp), false);
  LawInput in = At(0);
  TaskStatus ts;
  t1->Start(State(q_start), &in);
  t1->Program(State(q_start), &in, &ts);
  EXPECT_EQ(in.q_p, target);
  EXPECT_TRUE(ts.joint_reference);
  EXPECT_TRUE(std::isnan(ts.p_ref.x()));
  // A move indexes its program by samples since the phase start.
  auto program = std::make_shared<JointProgram>();
  program->ts = kTs;
  for (int i = 0; i < 4; ++i) {
    program->q.push_back(Vec6::Constant(i));
    program->qd.push_back(Vec6::Constant(10 * i));
    program->qdd.push_back(Vec6::Constant(100 * i));
    program->p_BT.push_back(Vec3(i, 0, 0));
  }
  Phase mv;
  mv.controller = "move";
  mv.spec = MovePhase{};
  PhasePlan mvp;
  mvp.program = program;
  auto t2 = MakeTask(f.s, f.plan, f.Add(mv, mvp), false);
  in = At(1000);
  t2->Start(State(q_start), &in);
  in = At(1002);
  t2->Program(State(q_start), &in, &ts);
  EXPECT_EQ(in.q_p, Vec6::Constant(2));
  EXPECT_EQ(in.qd_p, Vec6::Constant(20));
  EXPECT_EQ(in.qdd_p, Vec6::Constant(200));
  EXPECT_EQ(ts.p_ref, Vec3(2, 0, 0));
  in = At(1050);  // past its end: the last sample
  t2->Program(State(q_start), &in, &ts);
  EXPECT_EQ(in.q_p, Vec6::Constant(3));
  // A hold holds the planned target, or after a force phase where the arm is.
  Phase hold;
  hold.controller = "hold";
  hold.spec = HoldPhase{};
  PhasePlan hp;
  hp.q_hold = target;
  const int kh = f.Add(hold, hp);
  auto t3 = MakeTask(f.s, f.plan, kh, false);
  t3->Start(State(q_start), &in);
  t3->Program(State(q_start), &in, &ts);
  EXPECT_EQ(in.q_p, target);
  auto t4 = MakeTask(f.s, f.plan, kh, /*after_force=*/true);
  t4->Start(State(q_start), &in);
  t4->Program(State(q_start), &in, &ts);
  EXPECT_EQ(in.q_p, q_start);
}

TEST(Laws, ConsecutivePositionPhasesWithTheSameGainsKeepTheirLaw) {
  // Phases as the reader leaves them: the task's law and its parameters.
  const LawFactory* joint_pid = TaskLaws().Find("joint_pid");
  const LawFactory* ft_pid = TaskLaws().Find("ft_pid");
  Phase a, b, c, d;
  a.spec = MovePhase{};
  b.spec = HoldPhase{};
  c.spec = HoldPhase{};
  d.spec = ForceTorquePhase{};
  a.law = b.law = c.law = "joint_pid";
  d.law = "ft_pid";
  a.law_factory = b.law_factory = c.law_factory = joint_pid;
  d.law_factory = ft_pid;
  a.law_params = b.law_params = c.law_params = DefaultParams(*joint_pid);
  c.law_params["bandwidth"] = 99;
  d.law_params = DefaultParams(*ft_pid);
  EXPECT_TRUE(KeepsLaw(a, b));
  EXPECT_FALSE(KeepsLaw(b, c));
  EXPECT_FALSE(KeepsLaw(b, d));
  EXPECT_FALSE(KeepsLaw(d, d));
  EXPECT_EQ(MakeLaw(a, kTs)->name(), "joint_pid");
  EXPECT_EQ(MakeLaw(d, kTs)->name(), "ft_pid");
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
}  // namespace ftlab
