#include "sim/tasks.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "control/laws.h"
#include "orientation/rotation.h"

namespace ftlab {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void SetJointReference(const Vec6& q_p, LawInput* in) {
  in->q_p = q_p;
  in->qd_p.setZero();
  in->qdd_p.setZero();
}

// joint_pd and hold: a fixed joint reference - the planned target, or (no target; a hold after a
// force phase: where the contact left the arm) the joints at the phase start. A hold is the
// seed's C mode: the previous target kept still while loads act.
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
    st->p_ref.setConstant(kNaN);
  }

 private:
  TaskKind kind_;
  std::optional<Vec6> target_;
  Vec6 q_ref_ = Vec6::Zero();
};

// move: the planned program q_p(t), dq_p, ddq_p from the phase start (the seed's M mode).
class MoveTask : public Task {
 public:
  explicit MoveTask(std::shared_ptr<const JointProgram> program) : program_(std::move(program)) {}
  TaskKind kind() const override { return TaskKind::kMove; }
  void Start(const ArmState&, LawInput* in) override {
    k_start_ = in->k;
    SetJointReference(program_->q.front(), in);
  }
  void Program(const ArmState&, LawInput* in, TaskStatus* st) override {
    const size_t k = program_->Index((in->k - k_start_) * in->dt);
    in->q_p = program_->q[k];
    in->qd_p = program_->qd[k];
    in->qdd_p = program_->qdd[k];
    st->joint_reference = true;
    st->p_ref = program_->p_BT[k];
  }

 private:
  std::shared_ptr<const JointProgram> program_;
  long k_start_ = 0;
};

// force_torque: F_p, T_p along their directions (eq. 11), stepped or ramped from the initial
// values (in contact) or from the measured force at first touch (approach from free space).
class ForceTorqueTask : public Task {
 public:
  ForceTorqueTask(const ForceTorquePhase& spec, double regulate_after_touch, double dt,
                  const Mat3& R_WB)
      : spec_(spec),
        regulate_after_samples_(std::lround(regulate_after_touch / dt)),
        ramp_F_samples_(std::lround(spec.force.ramp_time / dt)),
        ramp_T_samples_(std::lround(spec.torque.ramp_time / dt)),
        R_WB_(R_WB) {
    for (const ops::PartUse& use : spec.parts) {
      parts_.push_back({use.registered->part->MakeProgram(*use.spec, dt), use.registered->offset});
    }
  }
  TaskKind kind() const override { return TaskKind::kForceTorque; }

  void Start(const ArmState& state, LawInput* in) override {
    dir_F_ = SetpointDirection(spec_.force, state.R_BT, R_WB_);
    dir_T_ = SetpointDirection(spec_.torque, state.R_BT, R_WB_);
    R_hold_ = state.R_BT;
    touched_ = !spec_.approach;
    first_sample_ = true;
    k_contact_ = in->k;
    F0_ = spec_.force.initial;
    const ops::ForceStart start{state.R_BT, FrameRotation(spec_.force, state.R_BT, R_WB_), dir_F_,
                                dir_T_, spec_.touch_threshold};
    for (Part& p : parts_) p.program->Start(start);
    in->F_p = spec_.force.initial * dir_F_;
    in->T_p = spec_.torque.initial * dir_T_;
  }

  void Program(const ArmState&, LawInput* in, TaskStatus* st) override {
    st->force = true;
    st->joint_reference = false;
    st->p_ref.setConstant(kNaN);
    in->follow_path = false;
    st->dir_F = dir_F_;
    st->dir_T = dir_T_;
    st->touched_now = false;
    if (spec_.tare) {  // the reading in free space at the first sample is the zero
      if (first_sample_) tare_ = in->feedback;
      in->feedback.f -= tare_.f;
      in->feedback.t -= tare_.t;
    }
    const Wrench& W_r = in->feedback;
    // Touch detection: contact once |F_r| reaches the threshold; the force setpoint then ramps
    // from the measured force, so the transient cannot overshoot.
    if (!touched_ && W_r.f.norm() >= spec_.touch_threshold) {
      touched_ = true;
      k_contact_ = in->k;
      F0_ = std::max(0.0, W_r.f.dot(dir_F_));
      st->touched_now = true;
    } else if (first_sample_ && touched_) {
      st->touched_now = true;  // starts in contact: the first sample is the first touch
    }
    first_sample_ = false;
    in->in_contact = touched_;
    in->R_hold = R_hold_;
    if (!touched_) {
      in->F_p.setZero();
      in->T_p.setZero();
      in->v_p = spec_.approach_speed * dir_F_;
      in->regulate = false;
      return;
    }
    if (st->touched_now) {  // the law restarts from the measured force
      st->reset.f = F0_ * dir_F_;
      st->reset.t = spec_.torque.initial * dir_T_;
    }
    in->v_p.setZero();
    const double F_last = F_now_, T_last = T_now_;  // the last sample's programmed magnitudes
    const long n = in->k - k_contact_;  // samples since the touch
    F_now_ = QuinticRamp(F0_, spec_.force.magnitude, n, ramp_F_samples_);
    T_now_ = QuinticRamp(spec_.torque.initial, spec_.torque.magnitude, n, ramp_T_samples_);
    ops::ForceStep step;
    step.in = in;
    step.k_contact = k_contact_;
    step.F_last = F_last;
    step.T_last = T_last;
    step.F_now = F_now_;
    step.T_now = T_now_;
    step.dir_F = step.status_dir_F = dir_F_;
    step.dir_T = step.status_dir_T = dir_T_;
    step.touched_now = st->touched_now;
    for (Part& p : parts_) p.program->Magnitudes(p.On(&step, st));
    in->F_p = step.F_now * dir_F_;
    in->T_p = step.T_now * dir_T_;
    in->regulate = !spec_.approach || in->k - k_contact_ >= regulate_after_samples_;
    step.magnitudes_ruled = PartsRuleMagnitudes(in->k);
    for (Part& p : parts_) p.program->Finish(p.On(&step, st));
    F_now_ = step.F_now;  // the next sample's F_last (a path's force program may set it)
    T_now_ = step.T_now;
    st->p_ref = step.p_ref;
    st->R_ref = step.R_ref;
    st->dir_F = step.status_dir_F;
    st->dir_T = step.status_dir_T;
  }

 private:
  const ForceTorquePhase& spec_;
  long regulate_after_samples_;  // PIDs start this many samples after the touch
  long ramp_F_samples_, ramp_T_samples_;  // the setpoint ramps, samples
  Vec3 dir_F_ = Vec3::UnitX(), dir_T_ = Vec3::UnitX();
  Mat3 R_hold_ = Mat3::Identity();
  bool touched_ = false, first_sample_ = true;
  Wrench tare_;  // approach.tare: the feedback at the first sample
  long k_contact_ = 0;
  double F0_ = 0.0;
  double F_now_ = 0.0, T_now_ = 0.0;  // this sample's programmed magnitudes
  Mat3 R_WB_;
  // The operations' parts the phase composes, each with the offset of its record slots.
  struct Part {
    std::unique_ptr<ops::PartProgram> program;
    int offset = 0;
    ops::ForceStep* On(ops::ForceStep* step, TaskStatus* st) const {
      step->record = st->parts.data() + offset;
      return step;
    }
  };
  std::vector<Part> parts_;

  bool PartsRuleMagnitudes(long k) const {
    for (const Part& p : parts_) {
      if (p.program->RulesMagnitudes(k)) return true;
    }
    return false;
  }
};

}  // namespace

Mat3 FrameRotation(const SetpointSpec& sp, const Mat3& R_BT, const Mat3& R_WB) {
  switch (sp.frame) {
    case SetpointSpec::Frame::kTool: return R_BT;
    case SetpointSpec::Frame::kWorld: return R_WB.transpose();
    case SetpointSpec::Frame::kBase: break;
  }
  return Mat3::Identity();
}

Vec3 SetpointDirection(const SetpointSpec& sp, const Mat3& R_BT, const Mat3& R_WB) {
  return FrameRotation(sp, R_BT, R_WB) * sp.direction;
}

std::unique_ptr<Task> MakeTask(const Scenario& s, const RunPlan& plan, int k, bool after_force,
                               std::shared_ptr<const JointProgram> program) {
  const Phase& ph = s.phases[k];
  const PhasePlan& pp = plan.phases[k];
  if (std::holds_alternative<JointPdPhase>(ph.spec)) {
    return std::make_unique<FixedJointTask>(TaskKind::kJointPd, pp.target_q);
  }
  if (std::holds_alternative<MovePhase>(ph.spec)) {
    return std::make_unique<MoveTask>(program ? std::move(program) : pp.program);
  }
  if (std::holds_alternative<HoldPhase>(ph.spec)) {
    return std::make_unique<FixedJointTask>(
        TaskKind::kHold, after_force ? std::nullopt : std::optional<Vec6>(pp.q_hold));
  }
  return std::make_unique<ForceTorqueTask>(std::get<ForceTorquePhase>(ph.spec),
                                           pp.regulate_after_touch, s.controller_period,
                                           plan.arm.R_WB());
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
