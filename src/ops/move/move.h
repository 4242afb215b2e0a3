// The move phase (the seed's M mode): position control along a program q_p(t) planned when the
// scenario is prepared (a straight TCP line or a joint-space interpolation to a joint or pose
// target, optionally stopping short at an approach pose), by digital PID joint regulators with
// inverse-dynamics feed-forward.
#pragma once

#include <optional>

#include "ops/phase_kind.h"
#include "plan/profile.h"

namespace ftlab::ops {

/// A move's keys as read.
struct MoveSpec : PhaseSpec {
  enum class Path { kJoint, kCartesian };
  Path path = Path::kCartesian;
  Profile::Kind profile = Profile::Kind::kQuintic;
  std::optional<Vec6> target_q;  ///< rad (or target_pose)
  std::optional<PoseSpec> target_pose;
  double approach_distance = 0.0;  ///< m: first to the pose backed off along -a, then in
  MoveLimits limits;
  LawParams gains;  ///< `gains:` of the joint_pid law

  const LawParams& Gains() const override { return gains; }
  PhasePlan Plan(const PlanContext& ctx, const Vec6& previous) const override;
  /// The program from q_start (after a force phase: the touch's place, the slip, a lift-off).
  std::shared_ptr<const JointProgram> Replan(const PlanContext& ctx,
                                             const Vec6& q_start) const override;
  std::unique_ptr<Task> MakeTask(const TaskContext& ctx) const override;
  void Describe(const PhasePlan& plan, RunMetricsSetup::PhaseInfo* info) const override;
  bool Goal(const PhasePlan& plan, Vec3* p, Mat3* R) const override;
};

const PhaseKind& MoveKind();

}  // namespace ftlab::ops
