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

/// A joint a phase's part watches (ops::JointProbe), resolved in the model: its position and
/// velocity go into record slots q_slot and qd_slot (of Sample::parts) each sample.
struct ProbePlan {
  int q_slot = 0, qd_slot = 0;
  int qpos_adr = -1, dof_adr = -1;
};

/// What preparation resolved for one phase (only the fields of the phase's task are set).
struct PhasePlan {
  std::optional<Vec6> target_q;                 ///< joint_pd: rad (nullopt: hold the start q)
  std::shared_ptr<const JointProgram> program;  ///< move: the planned program
  Vec6 q_hold = Vec6::Zero();                   ///< hold: the previous phase's final target
  double regulate_after_touch = 0.0;            ///< force_torque: s, resolved default
  std::vector<ProbePlan> probes;                ///< force_torque: the joints its parts watch
};

/// The joints the parts of force phase `k` watch (none for another phase), resolved in `arm`'s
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

/// Plans move phase k from q_start, as PlanScenario does from the previous target. The run
/// re-plans a move that follows a force phase this way at its start, from where the contact (the
/// touch, the slip, a lift-off) left the arm. Throws ScenarioError naming the phase's key.
std::shared_ptr<const JointProgram> PlanMovePhase(const Scenario& s, IkSolver& solver, size_t k,
                                                  const Vec6& q_start);

}  // namespace ftlab
