// The Torque Drives block: between the regulator's tau* and MuJoCo's motors, per physics step,
// a DC motor with its PI current loop per joint (or an ideal torque source).
#pragma once

#include <mujoco/mujoco.h>

#include <array>

#include "common/types.h"
#include "drives/dc_motor.h"
#include "model/arm_model.h"
#include "scenario/scenario.h"

namespace ftlab {

class DriveStage {
 public:
  /// `plant`'s motor errors make each motor differ from `spec`'s, which the current loops and
  /// the torque estimate assume.
  DriveStage(const DriveSpec& spec, const ArmModel& arm, const PlantSpec& plant = {});
  /// The motors deliver `tau` (N*m, clamped to the torque limits) from the start: the arm holds
  /// its initial pose. Writes d->ctrl.
  void Preset(const Vec6& tau, mjData* d);
  /// One physics step of dt (s) towards the command tau_cmd (N*m); writes d->ctrl.
  void Step(const Vec6& tau_cmd, mjData* d, double dt);
  const Vec6& torque() const { return tau_act_; }  ///< N*m delivered
  /// N*m as the controller infers it from the currents (nominal k_t N i; ideal drives: delivered).
  const Vec6& torque_estimate() const { return tau_est_; }
  /// Motor currents (A) and voltages (V) now; NaN for ideal drives.
  Vec6 current() const;
  Vec6 voltage() const;
  /// |current| and |voltage| peaks over the preset and every physics step since.
  const Vec6& current_peak() const { return current_peak_; }
  const Vec6& voltage_peak() const { return voltage_peak_; }
  bool dc_motor() const { return dc_motor_; }

 private:
  const ArmModel& arm_;
  bool dc_motor_;
  std::array<TorqueDrive, kArmDof> drives_;
  Vec6 tau_act_ = Vec6::Zero();
  Vec6 tau_est_ = Vec6::Zero();
  Vec6 current_peak_ = Vec6::Zero(), voltage_peak_ = Vec6::Zero();
};

}  // namespace ftlab
