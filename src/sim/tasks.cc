#include "sim/tasks.h"

namespace ftlab {

std::unique_ptr<Task> MakeTask(const Scenario& s, const RunPlan& plan, int k, bool off_plan,
                               std::shared_ptr<const JointProgram> program) {
  ops::TaskContext ctx;
  ctx.plan = &plan.phases[k];
  ctx.program = std::move(program);
  ctx.off_plan = off_plan;
  ctx.dt = s.controller_period;
  ctx.R_WB = plan.arm.R_WB();
  return s.phases[k].spec->MakeTask(ctx);
}

std::unique_ptr<ControlLaw> MakeLaw(const Phase& phase, double controller_period) {
  return phase.law_factory->make(phase.law_params, controller_period);
}

bool KeepsLaw(const Phase& prev, const Phase& next) {
  // The joint regulators' state carries over (a hold after a move starts from the move's
  // integrators) when both run ftlab's joint_pid with the same gains.
  const LawFactory* joint_pid = TaskLaws().Find("joint_pid");
  return prev.law_factory == joint_pid && next.law_factory == joint_pid &&
         prev.law_params == next.law_params;
}

}  // namespace ftlab
