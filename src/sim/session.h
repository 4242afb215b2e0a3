// A run session: the closed loop of one run as the seed's block diagram (Figs. 1-2). It owns the
// run's private model copy and mjData, the stages and the observers; each physics step runs
//   [controller sample: Sense -> Program (task) -> Force-Torque Sensor -> Regulator (law)
//    -> J^T -> observers]  -> Torque Drives -> Loads -> Physics,
// with the regulator's command held between samples.
#pragma once

#include <mujoco/mujoco.h>

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "common/sample.h"
#include "control/control_law.h"
#include "sim/law_watchdog.h"
#include "metrics/run_metrics.h"
#include "model/arm_model.h"
#include "model/arm_state.h"
#include "scenario/run_plan.h"
#include "scenario/scenario.h"
#include "sim/contact_stage.h"
#include "sim/drive_stage.h"
#include "sim/faults.h"
#include "sim/feedback.h"
#include "sim/loads.h"
#include "sim/physics_recorder.h"
#include "sim/tasks.h"

namespace ftlab {

/// How a session ended.
enum class RunStatus { kRunning, kDone, kDiverged, kInterrupted };

/// The run's private model: the shared one with the scenario's timestep, contact stiffness and
/// engaged fixture (the fixture's weld pose is taken at the initial joints q0).
MjModelPtr MakeRunModel(const Scenario& s, const ArmModel& arm, const Vec6& q0);

/// Makes `m` the scenario's plant (`plant:`): the tool's and links' masses, inertias and centre of
/// mass, and the joints' dry and viscous friction as the spec perturbs them; the model's derived
/// constants are recomputed (mj_setConst on `d`).
void ApplyPlant(const PlantSpec& plant, const ArmModel& arm, mjModel* m, mjData* d);

/// The run's metric set-up from the spec and the plan (windows as sample indices).
RunMetricsSetup MakeMetricsSetup(const Scenario& s, const RunPlan& plan);

class RunSession {
 public:
  /// Builds the model copy and data, puts the arm in its initial state (the motors deliver the
  /// gravity torques).
  RunSession(const Scenario& s, const RunPlan& plan);
  RunSession(const RunSession&) = delete;
  RunSession& operator=(const RunSession&) = delete;

  /// Adds an observer of every controller sample (not owned; must outlive the session).
  void AddObserver(SampleObserver* o) { observers_.push_back(o); }
  /// Adds an observer of every physics step (not owned; must outlive the session).
  void AddStepObserver(StepObserver* o) { step_observers_.push_back(o); }
  /// One physics step (and a controller sample when one is due). False once the run has ended:
  /// its scheduled steps are done, or it stopped (status()).
  bool Step();

  RunStatus status() const { return status_; }
  const std::string& diagnostic() const { return diagnostic_; }  ///< why it stopped
  long steps() const { return steps_; }                          ///< physics steps taken
  double sim_time() const { return sim_time_; }                  ///< s
  const RunMetrics& metrics() const { return metrics_; }
  const DriveStage& drives() const { return drives_; }
  const mjModel* model() const { return m_; }
  const mjData* data() const { return data_.get(); }
  long scheduled_steps() const { return n_steps_; }
  /// The record of the last controller sample (the observers' view).
  const Sample& last_sample() const { return sample_; }

 private:
  bool ControllerSample();  // false: stopped
  bool StartPhase(int k);  // false: the run stopped (a move that cannot be re-planned)
  void Regulate();
  // The controller's model data at the plant's joint state: its M, bias and passive torques.
  // "" or a MuJoCo error.
  std::string SyncControllerModel();
  // What the controller sees this sample (the measurement delay applied to state_ and fb_).
  void Delay();
  void Observe(double t);
  void Stop(RunStatus status, const std::string& what, double t);
  // Stop as diverged if `fault` (a diagnostic, "" = none) is set; true if stopped.
  bool StopOnFault(const std::string& fault, double t);
  bool StopOnMujocoError(const std::string& error, double t);

  const Scenario& s_;
  const RunPlan& plan_;
  const ArmModel& arm_;
  MjModelPtr model_;
  MjDataPtr data_;
  const mjModel* m_;  // the plant
  mjData* d_;
  // The controller's own nominal model and data with `plant:` (else the plant's: mc_ == m_).
  MjModelPtr ctrl_model_;
  MjDataPtr ctrl_data_;
  const mjModel* mc_;
  mjData* dc_;
  // Stages.
  DriveStage drives_;
  LoadStage loads_;
  FeedbackStage feedback_;
  ContactStage contacts_;
  std::unique_ptr<FaultMonitor> faults_;
  std::unique_ptr<Task> task_;
  std::unique_ptr<LawWatch> watch_;  // a library law's calls, under the watchdog
  std::unique_ptr<ControlLaw> law_;
  // Moves after a force phase, re-planned at their start from where the contact left the arm
  // (the metrics point into them), and the IK that plans them (made on first need).
  std::vector<std::shared_ptr<const JointProgram>> replanned_;
  std::unique_ptr<IkSolver> replanner_;
  // Observers.
  RunMetrics metrics_;
  std::vector<SampleObserver*> observers_;
  std::vector<StepObserver*> step_observers_;
  // Loop state.
  std::vector<long> phase_start_k_;
  int phase_ = -1;
  long step_ = 0, n_steps_ = 0, steps_ = 0, k_ = 0;
  RunStatus status_ = RunStatus::kRunning;
  std::string diagnostic_;
  double sim_time_ = 0.0;
  ArmState state_;  // the plant now (ground truth of what is measured)
  FtFeedback fb_;
  // The measurement delay: the last n + 1 samples' (state, feedback), and what the controller
  // sees (state_ and fb_ without a delay).
  std::vector<ArmState> state_ring_;
  std::vector<FtFeedback> fb_ring_;
  const ArmState* seen_ = &state_;
  const FtFeedback* seen_fb_ = &fb_;
  FtFeedback seen_now_;  // the delayed feedback with this sample's ground truth
  // The actuation delay: the last n + 1 commands; the drives follow tau_applied_.
  std::vector<Vec6> cmd_ring_;
  Vec6 tau_applied_ = Vec6::Zero();
  bool computed_feedback_ = false;  // the phase's law takes the computed wrench, not the sensor's
  // The last physics step's ground truth (read after it, before the next mj_step1).
  ContactReading contact_;
  Wrench truth_;  // the referee wrench (contacts' and fixture's), B, about the TCP
  double t_touch_ = std::numeric_limits<double>::quiet_NaN();
  LawInput in_;
  TaskStatus task_status_;
  Vec6 tau_cmd_ = Vec6::Zero();
  Vec3 load_f_ = Vec3::Zero(), load_t_ = Vec3::Zero();
  Sample sample_;
};

}  // namespace ftlab
