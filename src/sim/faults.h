// Faults that stop a run as a real arm would (exit 3): a non-finite state, joint overspeed, an
// FT sensor overload, a MuJoCo warning. Each check returns "" or a one-line diagnostic naming
// the quantity, its value and the limit.
#pragma once

#include <mujoco/mujoco.h>

#include <string>

#include "common/types.h"
#include "model/arm_model.h"
#include "model/arm_state.h"
#include "scenario/scenario.h"

namespace ftlab {

class FaultMonitor {
 public:
  /// Counts MuJoCo's warnings in `d` so far: only later ones are faults.
  FaultMonitor(const Scenario& s, const ArmModel& arm, const mjData* d);
  /// Non-finite joint state, or a joint faster than physics.max_joint_speed.
  std::string CheckState(const ArmState& state) const;
  /// The raw FT reading (in S) beyond sensor.force_range / torque_range on any axis.
  std::string CheckSensor(const Wrench& raw) const;
  /// A MuJoCo warning raised since construction (rendering-only ones aside).
  std::string CheckWarnings(const mjData* d) const;

 private:
  const ArmModel& arm_;
  double max_joint_speed_;
  FtSensorSpec sensor_;
  int warnings_before_[mjNWARNING];
};

}  // namespace ftlab
