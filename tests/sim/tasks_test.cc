// The run's tasks and laws: each position kind's task as MakeTask makes it from the plan, and
// which phases keep their law (the force task: tests/ops/force_torque/).
#include "sim/tasks.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "ops/hold/hold.h"
#include "ops/joint_pd/joint_pd.h"
#include "ops/move/move.h"
#include "plan/profile.h"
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

ArmState State(const Vec6& q = Vec6::Zero()) { return test::TaskState(q); }
LawInput At(long k) { return test::SampleAt(k, kTs); }

TEST(QuinticRamp, EndsAndMiddleByHand) {
  EXPECT_EQ(QuinticRamp(2.0, 12.0, 0, 10), 2.0);
  EXPECT_EQ(QuinticRamp(2.0, 12.0, 10, 10), 12.0);  // exactly the final value
  EXPECT_EQ(QuinticRamp(2.0, 12.0, 25, 10), 12.0);
  EXPECT_NEAR(QuinticRamp(2.0, 12.0, 5, 10), 7.0, 1e-12);  // s(1/2) = 1/2 by symmetry
  // s(u) = 10u^3 - 15u^4 + 6u^5 at u = 0.3: 0.16308.
  EXPECT_NEAR(QuinticRamp(0.0, 1.0, 3, 10), 0.16308, 1e-12);
  EXPECT_EQ(QuinticRamp(2.0, 12.0, 0, 0), 12.0);  // no ramp: a step
}

TEST(PositionTasks, TargetsProgramsAndHolds) {
  Fixture f;
  const Vec6 q_start = Vec6::Constant(0.1), target = Vec6::Constant(0.5);
  Phase pd;
  pd.controller = "joint_pd";
  pd.spec = std::make_shared<ops::JointPdSpec>();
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
  mv.spec = std::make_shared<ops::MoveSpec>();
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
  hold.spec = std::make_shared<ops::HoldSpec>();
  PhasePlan hp;
  hp.target_q = target;
  const int kh = f.Add(hold, hp);
  auto t3 = MakeTask(f.s, f.plan, kh, false);
  t3->Start(State(q_start), &in);
  t3->Program(State(q_start), &in, &ts);
  EXPECT_EQ(in.q_p, target);
  auto t4 = MakeTask(f.s, f.plan, kh, /*off_plan=*/true);
  t4->Start(State(q_start), &in);
  t4->Program(State(q_start), &in, &ts);
  EXPECT_EQ(in.q_p, q_start);
}

TEST(Laws, ConsecutivePositionPhasesWithTheSameGainsKeepTheirLaw) {
  // Phases as the reader leaves them: the task's law and its parameters.
  const LawFactory* joint_pid = TaskLaws().Find("joint_pid");
  const LawFactory* ft_pid = TaskLaws().Find("ft_pid");
  Phase a, b, c, d;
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

}  // namespace
}  // namespace ftlab
