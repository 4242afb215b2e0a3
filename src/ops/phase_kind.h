// A phase kind: one folder under ops/ (joint_pd, move, hold, force_torque) declares the phase's
// keys, reads them, plans the phase, makes its task and tells the metrics and the session what
// the phase is; ops/registry.cc lists it. Nothing outside the folder branches on the kind: the
// scenario's `controller:` picks the kind, and every other layer asks the phase's spec.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "control/law_registry.h"
#include "ik/ik_solver.h"
#include "metrics/run_metrics.h"
#include "model/arm_model.h"
#include "ops/registry.h"
#include "ops/targets.h"
#include "ops/task.h"
#include "plan/program.h"
#include "schema/key_spec.h"
#include "schema/yaml_reader.h"

namespace ftlab {

/// A joint a phase's part watches (ops::JointProbe), resolved in the model: its position and
/// velocity go into record slots q_slot and qd_slot (of Sample::parts) each sample.
struct ProbePlan {
  int q_slot = 0, qd_slot = 0;
  int qpos_adr = -1, dof_adr = -1;
};

/// What preparation resolved for one phase (each kind sets what its task needs).
struct PhasePlan {
  /// The joint reference the phase holds (rad; nullopt: the joints at its start), checked
  /// against the joint ranges: a joint_pd's target, a hold's previous target.
  std::optional<Vec6> target_q;
  std::shared_ptr<const JointProgram> program;  ///< the planned program (a move's)
  std::vector<ProbePlan> probes;                ///< the joints the phase's parts watch
};

namespace ops {

/// What planning gives one phase.
struct PlanContext {
  const ArmModel* arm = nullptr;
  IkSolver* solver = nullptr;
  std::string file;                ///< the scenario file, for messages
  std::string key;                 ///< the phase's key path, "phases.K"
  double controller_period = 0;    ///< s
  std::optional<double> duration;  ///< s, the phase's (nullopt: the last one, to the end)
  /// Solves a pose target (`key`: its key path, for messages and metrics.json's `ik`) from its
  /// own seed, else from `previous`; ScenarioError if it is unreachable.
  std::function<Vec6(const PoseSpec& pose, const std::string& key, const Vec6* previous)> solve;
};

/// What a phase's task is made from when the phase starts.
struct TaskContext {
  const PhasePlan* plan = nullptr;
  /// The program planned again at the phase's start (PhaseSpec::Replan), or null.
  std::shared_ptr<const JointProgram> program;
  /// The previous phase ended away from its plan (PhaseSpec::EndsOffPlan): where the arm is.
  bool off_plan = false;
  double dt = 0;                 ///< s, the controller period
  Mat3 R_WB = Mat3::Identity();  ///< the base in the world
};

/// One phase's keys as read, and what its kind does with them.
class PhaseSpec {
 public:
  virtual ~PhaseSpec() = default;
  /// The parameters of the kind's built-in law (its `gains:`), as read.
  virtual const LawParams& Gains() const = 0;
  /// Plans the phase from `previous` (the joint target the last phase's plan ends at).
  virtual PhasePlan Plan(const PlanContext& ctx, const Vec6& previous) const = 0;
  /// Plans the phase again from the joints q_start, when the previous phase ended off its plan:
  /// a new program, or null (the plan stands). Throws ScenarioError naming the phase's key.
  virtual std::shared_ptr<const JointProgram> Replan(const PlanContext& ctx,
                                                     const Vec6& q_start) const {
    (void)ctx;
    (void)q_start;
    return nullptr;
  }
  /// The phase's task.
  virtual std::unique_ptr<Task> MakeTask(const TaskContext& ctx) const = 0;
  /// What the metrics know of the phase (its kind, whether it moves, its setpoints; the name
  /// and first sample are set).
  virtual void Describe(const PhasePlan& plan, RunMetricsSetup::PhaseInfo* info) const = 0;
  /// The TCP pose the phase commands at its end, if it has one (the run's final goal: the last).
  virtual bool Goal(const PhasePlan& plan, Vec3* p, Mat3* R) const {
    (void)plan;
    (void)p;
    (void)R;
    return false;
  }
  /// True if the phase ends where the contact left the arm, away from any plan (a force phase):
  /// the next phase starts from the joints seen (TaskContext::off_plan, Replan).
  virtual bool EndsOffPlan() const { return false; }
  /// True if the phase detects a touch (loads may count from it).
  virtual bool Touches() const { return false; }
  /// True if the law's feedback is the computed wrench ((J^T)^-1 Q_r), not the sensor's.
  virtual bool ComputedFeedback() const { return false; }
  /// What the operations' parts see of the phase (zeros for a phase without setpoints).
  virtual ForceCore Core() const { return {}; }
  /// The operations' parts the phase composes (none by default).
  virtual const std::vector<PartUse>& Parts() const;
};

/// A phase kind: everything ftlab knows of it.
class PhaseKind {
 public:
  virtual ~PhaseKind() = default;
  /// The `controller:` that selects it ("hold").
  virtual std::string Name() const = 0;
  /// What a phase of the kind does (the reference's words for its keys).
  virtual std::string Meaning() const = 0;
  /// The name of its built-in law in TaskLaws() (control/builtin_laws.h), which runs a phase
  /// without `law:` on the phase's gains: by default the task law that names the kind among its
  /// `tasks` (a new kind may run an existing law by naming it here).
  virtual std::string Law() const;
  /// Its keys of the phase's map, beside every phase's (name, controller, law, duration).
  virtual std::vector<KeySpec> Keys() const = 0;
  /// The sections of its maps, their paths relative to the phase ("target_pose").
  virtual std::vector<SectionSpec> Sections() const = 0;
  /// Reads its keys from the phase's map (every phase's keys are read).
  virtual std::shared_ptr<const PhaseSpec> Read(MapReader& phase) const = 0;
};

/// A phase's spec as the kind's own type (for the kind that read it).
template <typename T>
const T& PhaseSpecAs(const PhaseSpec& spec) {
  return dynamic_cast<const T&>(spec);
}

/// The keys of a law's parameters in `group` ("" for its plain ones, "force" for force.kp ...),
/// from the law's own declarations; a group is one map key, with its meaning from `groups`.
std::vector<KeySpec> LawKeys(const LawFactory& law, const std::string& group,
                             const std::map<std::string, std::string>& groups = {});

/// Every parameter `law` declares, read from `m` by its type and range into *out: a
/// `group.key` from the map `group` (optional, as the map itself). One reader for ftlab's own
/// laws (their gains) and users' laws (their law.params).
void ReadLawParams(MapReader& m, const LawFactory& law, LawParams* out);

/// The kind's built-in law (PhaseKind::Law) in TaskLaws().
const LawFactory& KindLaw(const PhaseKind& kind);

/// The parameters of the kind's built-in law from the phase's `gains:` map.
LawParams ReadTaskGains(MapReader& phase, const PhaseKind& kind);

}  // namespace ops
}  // namespace ftlab
