// The force_torque phase: closed-loop force-torque control through J^T (the seed's eqs. 11-15),
// in contact from its start or after an approach from free space along the force direction
// until the touch; the operations' parts (ops/registry.h: motion, screwing, lift-off) compose
// into it.
#pragma once

#include <vector>

#include "ops/phase_kind.h"

namespace ftlab::ops {

/// A force_torque phase's keys as read.
struct ForceTorqueSpec : PhaseSpec {
  SetpointSpec force, torque;
  bool computed_feedback = false;  ///< false: FT sensor; true: (J^T)^-1 Q_r from joint torques
  LawParams
      gains;  ///< `gains:` of the ft_pid law: PIDs, reference model, damping (FtLawParamsFrom)
  bool approach = false;         ///< start in free space: move along the force direction
  double approach_speed = 0.01;  ///< m/s
  double touch_threshold = 1.0;  ///< N: |F_r| at which contact is detected
  /// Zero the feedback at the approach's first sample (in free space, as a real FT sensor is
  /// tared before contact): the wrench it reads then is subtracted for the rest of the phase.
  bool tare = false;
  /// s after first touch before the PIDs start (the feed-forward alone handles the impact);
  /// negative = ramp_time + 4 * response_time_constant.
  double regulate_after_touch = -1.0;
  /// The operations' parts the phase names (`motion:`, `screw:`, `lift_off:`), in registration
  /// order.
  std::vector<PartUse> parts;

  const LawParams& Gains() const override { return gains; }
  PhasePlan Plan(const PlanContext& ctx, const Vec6& previous) const override;
  std::unique_ptr<Task> MakeTask(const TaskContext& ctx) const override;
  void Describe(const PhasePlan& plan, RunMetricsSetup::PhaseInfo* info) const override;
  bool EndsOffPlan() const override { return true; }
  bool Touches() const override { return true; }
  bool ComputedFeedback() const override { return computed_feedback; }
  ForceCore Core() const override {
    return {force.magnitude, torque.magnitude, torque.ramp_time, force.ramp_time, force.direction};
  }
  const std::vector<PartUse>& Parts() const override { return parts; }
  /// s after the touch before the PIDs start: regulate_after_touch, or its default from the
  /// gains at the controller period dt.
  double RegulateAfterTouch(double dt) const;
};

const PhaseKind& ForceTorqueKind();

}  // namespace ftlab::ops
