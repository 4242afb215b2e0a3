// The Program block of the seed's Figs. 1-2: a phase's *task* (its kind, setpoints and programs,
// touch detection) apart from its control law. Each sample a task writes its setpoints into the
// law's input: the joint program q_p (joint_pd, move, hold) or the wrench program F_p, T_p with
// the approach before the touch (force_torque).
#pragma once

#include <memory>

#include "common/sample.h"
#include "control/control_law.h"
#include "model/arm_state.h"
#include "plan/profile.h"
#include "scenario/run_plan.h"
#include "scenario/scenario.h"

namespace ftlab {

/// What a task reports beside the setpoints, for the observers.
struct TaskStatus {
  bool joint_reference = false;  ///< q_p is a joint reference (tracking errors apply)
  Vec3 p_ref = Vec3::Zero();     ///< planned TCP position (NaN: none)
  bool force = false;            ///< a force-torque task (F_p, T_p apply)
  bool touched_now = false;      ///< first sample in contact (touch detected, or the phase's
                                 ///< first sample when it starts in contact): Reset the law ...
  Wrench reset;                  ///< ... with these F_p, T_p before its Update
  Vec3 dir_F = Vec3::UnitX(), dir_T = Vec3::UnitX();  ///< unit setpoint directions in B
  Mat3 R_ref = Mat3::Identity();  ///< planned TCP orientation (NaN: none; a path's)
  // The operations' parts' own values (ops/registry.h), each part in its slots.
  PartRecord parts{};
};

class Task {
 public:
  virtual ~Task() = default;
  virtual TaskKind kind() const = 0;
  /// The phase's first sample (in->k, in->t): the task starts from where the arm is. Sets the
  /// setpoints the law is Reset with. Tasks count time in samples, (k - k_start) * dt, never by
  /// subtracting accumulated times.
  virtual void Start(const ArmState& state, LawInput* in) = 0;
  /// This sample's setpoints into `in` (feedback: the phase's feedback path, in->feedback).
  virtual void Program(const ArmState& state, LawInput* in, TaskStatus* status) = 0;
};

/// The task of scenario phase `k` (after_force: the previous phase was a force phase, so a hold
/// holds where the contact left the arm).
std::unique_ptr<Task> MakeTask(const Scenario& s, const RunPlan& plan, int k, bool after_force,
                               std::shared_ptr<const JointProgram> program = nullptr);

/// The control law the phase names (`law:`), with its parameters from the phase's gains.
std::unique_ptr<ControlLaw> MakeLaw(const Phase& phase, double controller_period);

/// Phase `next` may keep the law of phase `prev` (bumpless): consecutive position phases with the
/// same law and gains.
bool KeepsLaw(const Phase& prev, const Phase& next);

/// The rotation from a setpoint's frame to B at the phase start (tool: R_BT; world: R_WB^T).
Mat3 FrameRotation(const SetpointSpec& sp, const Mat3& R_BT, const Mat3& R_WB = Mat3::Identity());
/// The force-torque task's setpoint direction (unit, B) at the phase start.
Vec3 SetpointDirection(const SetpointSpec& sp, const Mat3& R_BT, const Mat3& R_WB = Mat3::Identity());

}  // namespace ftlab
