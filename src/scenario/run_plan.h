// Preparing a run: the scenario (a spec, never changed) plus its model gives a run plan: the
// loaded arm, the solved initial pose, each phase's solved targets and planned programs, and the
// IK reports.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ik/ik_solver.h"
#include "model/arm_model.h"
#include "plan/program.h"
#include "scenario/scenario.h"

namespace ftlab {

/// IK outcome of one pose target (written to metrics.json under "ik").
struct IkReport {
  std::string key;  ///< e.g. "initial.pose", "phases.0.target_pose"
  IkResult result;
  IkOptions options;
};

/// The joints the parts of phase `k` watch (none for a phase without parts), resolved in `arm`'s
/// model: each a hinge outside the arm, else ScenarioError naming the part's key.
std::vector<ProbePlan> ResolveProbes(const Scenario& s, const ArmModel& arm, size_t k);

/// A scenario made runnable on its model.
struct RunPlan {
  explicit RunPlan(ArmModel a) : arm(std::move(a)) {}
  ArmModel arm;
  Vec6 q0 = Vec6::Zero();         ///< rad, initial joints (initial.q or the solved initial.pose)
  std::vector<PhasePlan> phases;  ///< one per scenario phase
  std::vector<IkReport> ik_reports;
};

/// Loads the scenario's model, solves its pose targets with the IK, plans its moves and checks
/// what depends on the model (joint limits, load sites, drives, fixture). Throws ModelError /
/// ScenarioError (an unreachable pose names its key and the best pose's errors).
RunPlan PlanScenario(const Scenario& s);

/// Plans phase k again from q_start (ops::PhaseSpec::Replan): the run does it at the start of a
/// phase that follows one ending off its plan (a force phase: the touch, the slip, a lift-off
/// left the arm elsewhere). A new program, or null (the plan stands); ScenarioError naming the
/// phase's key if it cannot be planned.
std::shared_ptr<const JointProgram> ReplanPhase(const Scenario& s, const ArmModel& arm,
                                                IkSolver& solver, size_t k, const Vec6& q_start);

}  // namespace ftlab
