// The Torque Drives block: ideal drives pass tau*, the preset holds the start, DC motors follow
// a constant command and record their peaks.
#include "sim/drive_stage.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace ftlab {
namespace {

TEST(DriveStage, IdealDrivesWriteTheCommandThroughTheGear) {
  const ArmModel arm = ArmModel::Load(test::ShippedArm());
  MjDataPtr d = arm.MakeData();
  DriveSpec spec;
  spec.dc_motor = false;
  DriveStage drives(spec, arm);
  const Vec6 tau = (Vec6() << 10, -20, 5, 1, -2, 0.5).finished();
  drives.Step(tau, d.get(), 1e-3);
  EXPECT_EQ(drives.torque(), tau);
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(d->ctrl[arm.actuator(i)] * arm.gear(i), tau[i]);
  EXPECT_TRUE(std::isnan(drives.current()[0]));
}

TEST(DriveStage, PresetClampsToTheLimitsAndDcMotorsHoldIt) {
  const ArmModel arm = ArmModel::Load(test::ShippedArm());
  MjDataPtr d = arm.MakeData();
  DriveSpec spec;
  spec.dc_motor = true;
  for (int i = 0; i < 6; ++i) spec.motors[i] = i < 3 ? Ur5eSize3Motor() : Ur5eSize1Motor();
  DriveStage drives(spec, arm);
  Vec6 tau = Vec6::Constant(10.0);
  tau[0] = 1e6;  // beyond UR's 150 N*m
  drives.Preset(tau, d.get());
  EXPECT_EQ(drives.torque()[0], arm.torque_limit()[0]);
  EXPECT_EQ(drives.torque()[1], 10.0);
  const Vec6 held = drives.torque();
  // A constant command at standstill: the current loop keeps delivering it, except where the
  // current limit caps it (joint 1 at the arm's 150 N*m: the drive peaks at N k_t i_max).
  for (int k = 0; k < 200; ++k) drives.Step(held, d.get(), 5e-4);
  for (int i = 1; i < 6; ++i) EXPECT_NEAR(drives.torque()[i], held[i], 1e-6 * held[i]) << i;
  const MotorParams& m0 = spec.motors[0];
  EXPECT_NEAR(drives.torque()[0], m0.gear_ratio * m0.torque_constant * m0.current_max, 1e-9);
  for (int i = 0; i < 6; ++i) {
    EXPECT_GE(drives.current_peak()[i], std::abs(drives.current()[i]));
    EXPECT_GT(drives.voltage_peak()[i], 0.0);
  }
}

}  // namespace
}  // namespace ftlab
