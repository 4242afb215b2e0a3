// The Program block of the seed's Figs. 1-2: a phase's *task* (its kind, setpoints and programs,
// touch detection) apart from its control law. Each sample a task writes its setpoints into the
// law's input: the joint program q_p (joint_pd, move, hold) or the wrench program F_p, T_p with
// the approach before the touch (force_torque). Each phase kind (ops/<kind>/) makes its own.
#pragma once

#include <limits>
#include <optional>

#include "common/sample.h"
#include "control/control_law.h"
#include "model/arm_state.h"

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

/// A fixed joint reference q_p with zero velocity and acceleration into `in`.
inline void SetJointReference(const Vec6& q_p, LawInput* in) {
  in->q_p = q_p;
  in->qd_p.setZero();
  in->qdd_p.setZero();
}

/// A fixed joint reference: the planned target, or (none; a hold after a force phase: where the
/// contact left the arm) the joints at the phase start (joint_pd, hold).
class FixedJointTask : public Task {
 public:
  FixedJointTask(TaskKind kind, const std::optional<Vec6>& target) : kind_(kind), target_(target) {}
  TaskKind kind() const override { return kind_; }
  void Start(const ArmState& state, LawInput* in) override {
    q_ref_ = target_.value_or(state.q);
    SetJointReference(q_ref_, in);
  }
  void Program(const ArmState&, LawInput* in, TaskStatus* st) override {
    SetJointReference(q_ref_, in);
    st->joint_reference = true;
    st->p_ref.setConstant(std::numeric_limits<double>::quiet_NaN());
  }

 private:
  TaskKind kind_;
  std::optional<Vec6> target_;
  Vec6 q_ref_ = Vec6::Zero();
};

}  // namespace ftlab
