// The joint_pd phase: a joint-space PD holds or tracks a fixed target: a joint target, a pose
// target solved by the IK, or (neither) the joints at the phase start.
#pragma once

#include <optional>

#include "ops/phase_kind.h"

namespace ftlab::ops {

/// A joint_pd phase's keys as read.
struct JointPdSpec : PhaseSpec {
  std::optional<Vec6> target_q;         ///< rad; nullopt = the joint positions at the phase start
  std::optional<PoseSpec> target_pose;  ///< solved into PhasePlan::target_q when planned
  LawParams gains;  ///< the joint_pd law's parameters, kp / kd / bias_compensation

  const LawParams& Gains() const override { return gains; }
  PhasePlan Plan(const PlanContext& ctx, const Vec6& previous) const override;
  std::unique_ptr<Task> MakeTask(const TaskContext& ctx) const override;
  void Describe(const PhasePlan& plan, RunMetricsSetup::PhaseInfo* info) const override;
  bool Goal(const PhasePlan& plan, Vec3* p, Mat3* R) const override;
};

const PhaseKind& JointPdKind();

}  // namespace ftlab::ops
