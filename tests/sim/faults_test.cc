// Faults a real arm stops on: each names the quantity, its value and the limit.
#include "sim/faults.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace ftlab {
namespace {

struct Fixture {
  ArmModel arm = ArmModel::Load(test::ShippedArm());
  MjDataPtr d = arm.MakeData();
  Scenario s;
};

TEST(FaultMonitor, NonFiniteStateAndOverspeed) {
  Fixture f;
  f.s.max_joint_speed = 3.0;
  FaultMonitor faults(f.s, f.arm, f.d.get());
  ArmState st;
  st.q.setZero();
  st.qd.setZero();
  EXPECT_EQ(faults.CheckState(st), "");
  st.qd[2] = -3.5;
  const std::string msg = faults.CheckState(st);
  EXPECT_NE(msg.find("joint '" + f.arm.joint_names()[2] + "' overspeed"), std::string::npos) << msg;
  EXPECT_NE(msg.find("3.5 rad/s > physics.max_joint_speed 3"), std::string::npos) << msg;
  st.q[0] = NAN;
  EXPECT_EQ(faults.CheckState(st), "non-finite joint state");
}

TEST(FaultMonitor, SensorOverloadPerAxis) {
  Fixture f;
  f.s.sensor.force_range = 100;
  f.s.sensor.torque_range = 10;
  FaultMonitor faults(f.s, f.arm, f.d.get());
  Wrench w;
  w.f = Vec3(0, -99, 0);
  EXPECT_EQ(faults.CheckSensor(w), "");
  w.t = Vec3(0, 0, 10.5);
  EXPECT_EQ(faults.CheckSensor(w), "FT sensor overload: |T| = 10.5 N*m > sensor.torque_range 10");
  w.f.y() = -101;
  EXPECT_EQ(faults.CheckSensor(w), "FT sensor overload: |F| = 101 N > sensor.force_range 100");
}

TEST(FaultMonitor, OnlyWarningsAfterItsStartCount) {
  Fixture f;
  f.d->warning[mjWARN_BADQACC].number = 2;  // before the run: not a fault
  FaultMonitor faults(f.s, f.arm, f.d.get());
  EXPECT_EQ(faults.CheckWarnings(f.d.get()), "");
  f.d->warning[mjWARN_VGEOMFULL].number = 5;  // rendering only
  EXPECT_EQ(faults.CheckWarnings(f.d.get()), "");
  f.d->warning[mjWARN_BADQACC].number = 3;
  EXPECT_EQ(faults.CheckWarnings(f.d.get()).rfind("MuJoCo warning 'bad qacc'", 0), 0u);
}

}  // namespace
}  // namespace ftlab
