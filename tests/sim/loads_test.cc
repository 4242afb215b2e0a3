// Loads and ikine-FT: on/off by physics step, the wrench in xfrc_applied, and J^T W against
// MuJoCo's own mapping of xfrc_applied to joint forces.
#include "sim/loads.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace ftlab {
namespace {

constexpr double kDt = 5e-4;

LoadEvent Push(double start, double duration, bool after_touch = false) {
  LoadEvent l;
  l.force = Vec3(3, -4, 12);
  l.torque = Vec3(0.2, 0.1, -0.3);
  l.site = "tcp";
  l.start = start;
  l.duration = duration;
  l.after_touch = after_touch;
  return l;
}

struct Arm {
  ArmModel arm = ArmModel::Load(test::ShippedArm());
  MjDataPtr d = arm.MakeData();
  Arm() {
    const Vec6 q = (Vec6() << 0.3, -1.2, 1.4, -0.4, 0.7, 0.2).finished();
    for (int i = 0; i < 6; ++i) d->qpos[arm.qpos_adr(i)] = q[i];
    mj_forward(arm.model(), d.get());
  }
};

TEST(LoadStage, OnFromItsStepForItsDurationInSteps) {
  Arm a;
  // 0.05 s = step 100 and 0.01 s = 20 steps, exactly, whatever d->time has accumulated.
  LoadStage loads({Push(0.05, 0.01)}, a.arm, a.arm.model(), kDt);
  Vec3 f, t;
  loads.Apply(a.arm.model(), a.d.get(), 99, &f, &t);
  EXPECT_EQ(f, Vec3::Zero());
  loads.Apply(a.arm.model(), a.d.get(), 100, &f, &t);
  EXPECT_EQ(f, Vec3(3, -4, 12));
  EXPECT_EQ(t, Vec3(0.2, 0.1, -0.3));
  loads.Apply(a.arm.model(), a.d.get(), 119, &f, &t);
  EXPECT_EQ(f, Vec3(3, -4, 12));
  loads.Apply(a.arm.model(), a.d.get(), 120, &f, &t);
  EXPECT_EQ(f, Vec3::Zero());
  EXPECT_FALSE(loads.Settled(100 + 199));  // 100 ms old: not before step 300 (and it ended)
}

TEST(LoadStage, TouchRelativeLoadsWaitForTheTouch) {
  Arm a;
  LoadStage loads({Push(0.05, INFINITY, /*after_touch=*/true)}, a.arm, a.arm.model(), kDt);
  Vec3 f, t;
  loads.Apply(a.arm.model(), a.d.get(), 5000, &f, &t);
  EXPECT_EQ(f, Vec3::Zero());
  loads.Touch(1000);
  loads.Apply(a.arm.model(), a.d.get(), 1099, &f, &t);
  EXPECT_EQ(f, Vec3::Zero());
  loads.Apply(a.arm.model(), a.d.get(), 1100, &f, &t);
  EXPECT_EQ(f, Vec3(3, -4, 12));
  EXPECT_FALSE(loads.Settled(1100 + 199));
  EXPECT_TRUE(loads.Settled(1100 + 200));
  loads.Touch(3000);  // only the first touch counts
  loads.Apply(a.arm.model(), a.d.get(), 1100, &f, &t);
  EXPECT_EQ(f, Vec3(3, -4, 12));
}

TEST(LoadStage, RiseTimeRampsUpAndDown) {
  Arm a;
  LoadEvent l = Push(0.0, 0.01);
  l.rise_time = 0.002;  // 4 steps
  LoadStage loads({l}, a.arm, a.arm.model(), kDt);
  Vec3 f, t;
  loads.Apply(a.arm.model(), a.d.get(), 2, &f, &t);
  EXPECT_NEAR((f - 0.5 * l.force).norm(), 0.0, 1e-12);
  loads.Apply(a.arm.model(), a.d.get(), 18, &f, &t);  // 2 steps before the end
  EXPECT_NEAR((f - 0.5 * l.force).norm(), 0.0, 1e-12);
}

TEST(LoadStage, IkineFtEqualsMujocosJointForcesOfTheAppliedWrench) {
  Arm a;
  const mjModel* m = a.arm.model();
  mjData* d = a.d.get();
  LoadStage loads({Push(0.0, INFINITY)}, a.arm, m, kDt);
  std::vector<mjtNum> without(m->nv), with(m->nv);
  mju_zero(d->xfrc_applied, 6 * m->nbody);
  mj_forward(m, d);
  mju_copy(without.data(), d->qfrc_smooth, m->nv);
  Vec3 f, t;
  loads.Apply(m, d, 0, &f, &t);
  mj_forward(m, d);
  mju_copy(with.data(), d->qfrc_smooth, m->nv);
  const Vec6 tau = loads.JointTorques(m, d, 0);
  for (int i = 0; i < 6; ++i) {
    const int c = a.arm.dof_adr(i);
    EXPECT_NEAR(tau[i], with[c] - without[c], 1e-9) << "joint " << i;
  }
}

// One frame vocabulary: a base-frame load on an arm whose base is turned 90 deg about z acts
// along the turned axes in W (hand value: Rz(90) (1, 0, 0) = (0, 1, 0)), a world-frame one as
// given; a world-frame setpoint direction is the same vector seen from B.
TEST(Frames, BaseFrameLoadsAndWorldFrameSetpointsFollowTheTurnedBase) {
  std::string xml = test::ReadFile(test::SourcePath("mjcf/arm6.xml"));
  const std::string from = "<body name=\"base\" pos=\"0 0 0\">";
  ASSERT_NE(xml.find(from), std::string::npos);
  xml.replace(xml.find(from), from.size(),
              "<body name=\"base\" pos=\"0 0 0\" quat=\"0.7071067811865476 0 0 0.7071067811865476\">");
  const std::string dir = test::TempDir("turned_base");
  ArmNames names = test::ShippedArm();
  names.mjcf = test::WriteFile(dir + "/arm6_turned.xml", xml);
  // (its meshes and includes are none: the file stands alone)
  const ArmModel arm = ArmModel::Load(names);
  EXPECT_NEAR((arm.R_WB() * Vec3::UnitX() - Vec3::UnitY()).norm(), 0.0, 1e-12);
  MjDataPtr d = arm.MakeData();
  mj_forward(arm.model(), d.get());
  LoadEvent base = Push(0.0, INFINITY), world = Push(0.0, INFINITY);
  base.force = world.force = Vec3(1, 0, 0);
  base.torque = world.torque = Vec3(0, 0, 0);
  base.frame = LoadEvent::Frame::kBase;
  Vec3 f, t;
  LoadStage(std::vector<LoadEvent>{base}, arm, arm.model(), kDt).Apply(arm.model(), d.get(), 0, &f, &t);
  EXPECT_NEAR((f - Vec3(0, 1, 0)).norm(), 0.0, 1e-12) << f.transpose();
  LoadStage(std::vector<LoadEvent>{world}, arm, arm.model(), kDt).Apply(arm.model(), d.get(), 0, &f, &t);
  EXPECT_EQ(f, Vec3(1, 0, 0));
}

}  // namespace
}  // namespace ftlab
