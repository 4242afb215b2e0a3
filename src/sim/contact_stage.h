// The ground truth of the tool's contacts, read from MuJoCo's contact list (mj_contactForce):
// where the tool touches its environment, the outward normal there, and the force it exerts.
// It is what the render arrows stand on and what motion metrics (contact loss, friction) need;
// it is independent of the eq. 12 / sensor paths (physics as the referee).
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

#include "common/sample.h"
#include "model/arm_model.h"

namespace ftlab {

class ContactStage {
 public:
  /// The tool is the subtree of arm.ft_body() (sensor's tool side and the tool).
  ContactStage(const ArmModel& arm, const mjModel* m);
  /// Reads d's contacts. Valid only when d's contact list and constraint forces are of the same
  /// step: after mj_forward, or after mj_step2 (before the next mj_step1). No allocation.
  void Measure(const mjModel* m, const mjData* d, ContactReading* out) const;

 private:
  const ArmModel& arm_;
  std::vector<char> tool_geom_;  // per geom: on the tool side
};

}  // namespace ftlab
