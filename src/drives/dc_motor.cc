#include "drives/dc_motor.h"

#include <algorithm>
#include <cmath>

namespace ftlab {

bool MotorParams::IsValid(std::string* error) const {
  const double v[] = {resistance,    inductance,  torque_constant, back_emf,
                      gear_ratio,    rotor_inertia, voltage_max,   current_max};
  for (double x : v) {
    if (!(x > 0) || !std::isfinite(x)) {
      if (error) *error = "motor parameters must be finite and > 0";
      return false;
    }
  }
  return true;
}

MotorParams Ur5eSize3Motor() { return MotorParams{}; }

MotorParams Ur5eSize1Motor() {
  MotorParams m;
  m.resistance = 1.2;
  m.inductance = 0.8e-3;
  m.torque_constant = 0.035;
  m.back_emf = 0.035;
  m.current_max = 7.9;  // 101 * 0.035 * 7.9 = 27.9 N*m
  return m;
}

CurrentLoopGains CurrentLoopGains::ForBandwidth(const MotorParams& m, double bandwidth,
                                                double period) {
  CurrentLoopGains g;
  g.kp = m.inductance * bandwidth;
  g.ki = m.resistance * bandwidth;
  g.period = period;
  return g;
}

TorqueDrive::TorqueDrive(const MotorParams& motor, const CurrentLoopGains& gains)
    : TorqueDrive(motor, gains, motor.JointTorquePerAmp()) {}

TorqueDrive::TorqueDrive(const MotorParams& motor, const CurrentLoopGains& gains,
                         double nominal_torque_per_amp)
    : motor_(motor), gains_(gains), nominal_per_amp_(nominal_torque_per_amp) {}

void TorqueDrive::Integrate(double u, double joint_speed, double h) {
  // L di/dt = u - R i - k_e N w: exact over h with u and w constant.
  const double i_ss = (u - motor_.back_emf * motor_.gear_ratio * joint_speed) / motor_.resistance;
  if (h != decay_h_) {  // the step is almost always the current-loop period: exp() once
    decay_h_ = h;
    decay_ = std::exp(-h * motor_.resistance / motor_.inductance);
  }
  i_ = i_ss + (i_ - i_ss) * decay_;
}

void TorqueDrive::Step(double tau_ref, double joint_speed, double dt) {
  const double i_ref = std::clamp(tau_ref / nominal_per_amp_, -motor_.current_max,
                                  motor_.current_max);
  const double T = gains_.period;
  double left = dt;
  while (left > 1e-15) {
    if (phase_ <= 1e-15) {
      // PI sample with conditional integration: integrate unless saturated in the same direction.
      const double e = i_ref - i_;
      const double u_free = gains_.kp * e + gains_.ki * (integral_ + e * T);
      const double u_max = motor_.voltage_max;
      if (std::abs(u_free) <= u_max || u_free * e < 0) integral_ += e * T;
      u_ = std::clamp(gains_.kp * e + gains_.ki * integral_, -u_max, u_max);
      phase_ = T;
    }
    const double h = std::min(left, phase_);
    Integrate(u_, joint_speed, h);
    phase_ -= h;
    left -= h;
  }
}

void TorqueDrive::Preset(double tau) {
  i_ = std::clamp(tau / nominal_per_amp_, -motor_.current_max, motor_.current_max);
  u_ = motor_.resistance * i_;
  integral_ = gains_.ki > 0 ? u_ / gains_.ki : 0.0;
  phase_ = 0.0;
}

void TorqueDrive::StepVoltage(double voltage, double joint_speed, double dt) {
  u_ = std::clamp(voltage, -motor_.voltage_max, motor_.voltage_max);
  Integrate(u_, joint_speed, dt);
}

}  // namespace ftlab
