// A phase's task and law as the run makes them: the task from the phase's kind (ops/<kind>/,
// the Program block of the seed's Figs. 1-2), the law from its factory.
#pragma once

#include <memory>

#include "control/control_law.h"
#include "ops/task.h"
#include "scenario/run_plan.h"
#include "scenario/scenario.h"

namespace ftlab {

/// The task of scenario phase `k`. off_plan: the previous phase ended away from its plan (a
/// force phase), so a hold holds where the contact left the arm; `program`: the phase's program
/// planned again at its start (ReplanPhase), else the plan's.
std::unique_ptr<Task> MakeTask(const Scenario& s, const RunPlan& plan, int k, bool off_plan,
                               std::shared_ptr<const JointProgram> program = nullptr);

/// The control law the phase names (`law:`), with its parameters from the phase's gains.
std::unique_ptr<ControlLaw> MakeLaw(const Phase& phase, double controller_period);

/// Phase `next` may keep the law of phase `prev` (bumpless): consecutive position phases with the
/// same law and gains.
bool KeepsLaw(const Phase& prev, const Phase& next);

}  // namespace ftlab
