#include "control/pid.h"

#include <gtest/gtest.h>

namespace ftlab {
namespace {

TEST(DiscretePid, HandComputedSequence) {
  PidGains g;
  g.kp = 2, g.ki = 1, g.kd = 0.5, g.tf = 0.05, g.ts = 0.1;
  DiscretePid pid(g);
  // k0: e = 1, no derivative yet, I = 0.1: u = 2 + 0.1.
  EXPECT_NEAR(pid.Update(1.0, 0.0), 2.1, 1e-12);
  // k1: e = 0.8, D = (0.05*0 - 0.5*0.2)/0.15 = -2/3, I = 0.18: u = 1.6 + 0.18 - 0.666667.
  EXPECT_NEAR(pid.Update(1.0, 0.2), 1.6 + 0.18 - 2.0 / 3.0, 1e-12);
  // k2: e = 0.5, D = (0.05*(-2/3) - 0.5*0.3)/0.15 = -1.222222, I = 0.23.
  EXPECT_NEAR(pid.Update(1.0, 0.5), 1.0 + 0.23 - (0.05 * 2.0 / 3.0 + 0.15) / 0.15, 1e-12);
}

TEST(DiscretePid, DerivativeOnMeasurementHasNoSetpointKick) {
  PidGains g;
  g.kd = 1.0, g.ts = 0.01;
  DiscretePid pid(g);
  pid.Update(0.0, 0.0);
  EXPECT_EQ(pid.Update(10.0, 0.0), 0.0);  // setpoint step, measurement unchanged
  g.derivative_on_measurement = false;
  DiscretePid on_error(g);
  on_error.Update(0.0, 0.0);
  EXPECT_NEAR(on_error.Update(10.0, 0.0), 10.0 / 0.01, 1e-9);  // kd * de/dt
}

TEST(DiscretePid, AntiWindupAndSaturation) {
  PidGains g;
  g.kp = 2, g.ki = 1, g.ts = 0.1, g.u_max = 1.5, g.u_min = -1.5;
  DiscretePid pid(g);
  EXPECT_EQ(pid.Update(1.0, 0.0), 1.5);  // 2.1 clamped; integrating would push further out
  EXPECT_TRUE(pid.saturated());
  EXPECT_EQ(pid.integral(), 0.0);
  EXPECT_EQ(pid.Update(1.0, 0.0), 1.5);
  EXPECT_EQ(pid.integral(), 0.0);
  // Back inside: e = 0.1, I = 0.01, u = 0.2 + 0.01 (a wound-up integral would give 0.41).
  EXPECT_NEAR(pid.Update(1.0, 0.9), 0.21, 1e-12);
  EXPECT_FALSE(pid.saturated());
  // Feed-forward is limited too.
  EXPECT_EQ(pid.Update(0.0, 0.0, -5.0), -1.5);
}

TEST(DiscretePid, InvalidGains) {
  PidGains g;
  g.ts = 0;
  EXPECT_FALSE(g.IsValid(nullptr));
  g.ts = 1e-3;
  g.kp = -1;
  std::string why;
  EXPECT_FALSE(g.IsValid(&why));
  EXPECT_FALSE(why.empty());
}

}  // namespace
}  // namespace ftlab
