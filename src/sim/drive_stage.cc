#include "sim/drive_stage.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ftlab {

DriveStage::DriveStage(const DriveSpec& spec, const ArmModel& arm, const PlantSpec& plant)
    : arm_(arm), dc_motor_(spec.dc_motor) {
  for (int i = 0; i < kArmDof; ++i) {
    const MotorParams& nominal = spec.motors[i];
    MotorParams actual = nominal;
    actual.torque_constant *= 1.0 + 0.01 * plant.torque_constant_error_pct[i];
    actual.back_emf *= 1.0 + 0.01 * plant.torque_constant_error_pct[i];  // k_e = k_t in SI
    actual.resistance *= 1.0 + 0.01 * plant.resistance_error_pct[i];
    // The current loop is designed on the nominal motor.
    drives_[i] = TorqueDrive(actual,
                             CurrentLoopGains::ForBandwidth(nominal, spec.current_bandwidth,
                                                            spec.current_loop_period),
                             nominal.JointTorquePerAmp());
  }
}



void DriveStage::Preset(const Vec6& tau, mjData* d) {
  for (int i = 0; i < kArmDof; ++i) {
    tau_act_[i] = std::clamp(tau[i], -arm_.torque_limit()[i], arm_.torque_limit()[i]);
    d->ctrl[arm_.actuator(i)] = tau_act_[i] / arm_.gear(i);
    drives_[i].Preset(tau_act_[i]);
    if (dc_motor_) {  // the state at t = 0 is logged, so it counts in the peaks
      current_peak_[i] = std::max(current_peak_[i], std::abs(drives_[i].current()));
      voltage_peak_[i] = std::max(voltage_peak_[i], std::abs(drives_[i].voltage()));
    }
  }
  tau_est_ = tau_act_;  // the preset is the command the drives hold
}

void DriveStage::Step(const Vec6& tau_cmd, mjData* d, double dt) {
  for (int i = 0; i < kArmDof; ++i) {
    if (dc_motor_) {
      drives_[i].Step(tau_cmd[i], d->qvel[arm_.dof_adr(i)], dt);
      tau_act_[i] = drives_[i].torque();
      tau_est_[i] = drives_[i].torque_estimate();
      current_peak_[i] = std::max(current_peak_[i], std::abs(drives_[i].current()));
      voltage_peak_[i] = std::max(voltage_peak_[i], std::abs(drives_[i].voltage()));
    } else {
      tau_act_[i] = tau_est_[i] = tau_cmd[i];
    }
    d->ctrl[arm_.actuator(i)] = tau_act_[i] / arm_.gear(i);
  }
}

Vec6 DriveStage::current() const {
  Vec6 c;
  for (int i = 0; i < kArmDof; ++i) {
    c[i] = dc_motor_ ? drives_[i].current() : std::numeric_limits<double>::quiet_NaN();
  }
  return c;
}

Vec6 DriveStage::voltage() const {
  Vec6 v;
  for (int i = 0; i < kArmDof; ++i) {
    v[i] = dc_motor_ ? drives_[i].voltage() : std::numeric_limits<double>::quiet_NaN();
  }
  return v;
}

}  // namespace ftlab
