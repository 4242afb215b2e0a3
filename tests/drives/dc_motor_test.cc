#include "drives/dc_motor.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ftlab {
namespace {

TEST(DcMotor, LockedRotorVoltageStepIsTheAnalyticFirstOrderResponse) {
  const MotorParams m = Ur5eSize3Motor();
  TorqueDrive d(m, {});
  const double U = 2.0, tau_e = m.inductance / m.resistance;
  double t = 0.0;
  for (int k = 0; k < 50; ++k) {
    d.StepVoltage(U, 0.0, 1e-4);
    t += 1e-4;
    // i(t) = U/R (1 - exp(-t R / L)), exact at every step (exact discretisation).
    ASSERT_NEAR(d.current(), U / m.resistance * (1 - std::exp(-t / tau_e)), 1e-12) << t;
  }
  EXPECT_NEAR(d.torque(), m.gear_ratio * m.torque_constant * d.current(), 1e-12);
}

TEST(DcMotor, SteadySpeedUnderConstantVoltage) {
  // Motor driving the joint inertia J = J_m N^2 with viscous friction b (joint side):
  //   J dw/dt = N k_t i - b w,  L di/dt = U - R i - k_e N w.
  // Steady state: w = N k_t U / (R b + k_t k_e N^2).
  const MotorParams m = Ur5eSize1Motor();
  TorqueDrive d(m, {});
  const double U = 24.0, b = 0.5, J = m.ReflectedInertia(), h = 1e-5;
  double w = 0.0;
  for (int k = 0; k < 300000; ++k) {  // 3 s, many mechanical time constants
    d.StepVoltage(U, w, h);
    w += h * (d.torque() - b * w) / J;
  }
  const double N = m.gear_ratio;
  const double w_ss = N * m.torque_constant * U / (m.resistance * b + m.torque_constant * m.back_emf * N * N);
  EXPECT_NEAR(w, w_ss, 1e-6 * w_ss);
  // And the current is what the friction needs.
  EXPECT_NEAR(d.torque(), b * w_ss, 1e-5);
}

TEST(DcMotor, PiCurrentLoopTracksAStepWithoutOvershoot) {
  const MotorParams m = Ur5eSize3Motor();
  const double wc = 2000.0;  // rad/s
  TorqueDrive d(m, CurrentLoopGains::ForBandwidth(m, wc, 1e-4));
  const double i_ref = 5.0, tau_ref = i_ref * m.JointTorquePerAmp();
  double peak = 0.0, t = 0.0;
  for (int k = 0; k < 200; ++k) {  // 20 ms in 0.1 ms steps
    d.Step(tau_ref, 0.0, 1e-4);
    t += 1e-4;
    peak = std::max(peak, d.current());
    // Close to the continuous first-order response i_ref (1 - exp(-wc t)) (sampled at 10 kHz:
    // wc T = 0.2, so the discrete pole is exp(-0.2) and lags by up to one sample).
    if (t >= 1e-3) ASSERT_NEAR(d.current(), i_ref * (1 - std::exp(-wc * t)), 0.1 * i_ref) << t;
  }
  EXPECT_LE(peak, i_ref * 1.0005);  // no overshoot
  EXPECT_NEAR(d.current(), i_ref, 1e-6);
}

TEST(DcMotor, CurrentAndVoltageLimits) {
  const MotorParams m = Ur5eSize3Motor();
  TorqueDrive d(m, CurrentLoopGains::ForBandwidth(m, 2000, 1e-4));
  for (int k = 0; k < 400; ++k) d.Step(1e4, 0.0, 1e-4);  // asks for 1e4 N*m
  EXPECT_NEAR(d.current(), m.current_max, 1e-6);
  EXPECT_LE(std::abs(d.voltage()), m.voltage_max);
  // Peak joint torque matches UR's published maximum for the size-3 joints (150 N*m).
  EXPECT_NEAR(d.torque(), 150.0, 1.0);
  EXPECT_NEAR(Ur5eSize1Motor().JointTorquePerAmp() * Ur5eSize1Motor().current_max, 28.0, 0.5);
  // No-load joint speed above UR's 3.14 rad/s.
  EXPECT_GT(m.voltage_max / (m.back_emf * m.gear_ratio), 3.14);
}

}  // namespace
}  // namespace ftlab
