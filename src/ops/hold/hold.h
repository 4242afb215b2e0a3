// The hold phase (the seed's C mode): the previous phase's final joint target kept still by the
// joint regulators while loads act, or, after a force phase, the joints where the contact left
// the arm.
#pragma once

#include "ops/phase_kind.h"

namespace ftlab::ops {

/// A hold's keys as read.
struct HoldSpec : PhaseSpec {
  LawParams gains;  ///< `gains:` of the joint_pid law

  const LawParams& Gains() const override { return gains; }
  PhasePlan Plan(const PlanContext& ctx, const Vec6& previous) const override;
  std::unique_ptr<Task> MakeTask(const TaskContext& ctx) const override;
  void Describe(const PhasePlan& plan, RunMetricsSetup::PhaseInfo* info) const override;
};

const PhaseKind& HoldKind();

}  // namespace ftlab::ops
