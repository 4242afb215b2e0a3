#include "ops/force_torque/force_torque.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "control/builtin_laws.h"
#include "plan/profile.h"

namespace ftlab::ops {
namespace {

using T = KeyType;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// force_torque: F_p, T_p along their directions (eq. 11), stepped or ramped from the initial
// values (in contact) or from the measured force at first touch (approach from free space).
class ForceTorqueTask : public Task {
 public:
  ForceTorqueTask(const ForceTorqueSpec& spec, double regulate_after_touch, double dt,
                  const Mat3& R_WB)
      : spec_(spec),
        regulate_after_samples_(std::lround(regulate_after_touch / dt)),
        ramp_F_samples_(std::lround(spec.force.ramp_time / dt)),
        ramp_T_samples_(std::lround(spec.torque.ramp_time / dt)),
        R_WB_(R_WB) {
    for (const PartUse& use : spec.parts) {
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
    const ForceStart start{state.R_BT, FrameRotation(spec_.force, state.R_BT, R_WB_), dir_F_,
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
    const long n = in->k - k_contact_;              // samples since the touch
    F_now_ = QuinticRamp(F0_, spec_.force.magnitude, n, ramp_F_samples_);
    T_now_ = QuinticRamp(spec_.torque.initial, spec_.torque.magnitude, n, ramp_T_samples_);
    ForceStep step;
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
  const ForceTorqueSpec& spec_;
  long regulate_after_samples_;           // PIDs start this many samples after the touch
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
    std::unique_ptr<PartProgram> program;
    int offset = 0;
    ForceStep* On(ForceStep* step, TaskStatus* st) const {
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

class ForceTorque : public PhaseKind {
 public:
  std::string Name() const override { return "force_torque"; }
  std::string Meaning() const override { return "the seed's force-torque control (eqs. 11-15)"; }
  std::vector<KeySpec> Keys() const override {
    std::vector<KeySpec> keys = {
        DeclareKey("force", T::kMap, "", "the force setpoint F_p"),
        DeclareKey("torque", T::kMap, "", "the torque setpoint T_p"),
        DeclareKey("feedback", T::kString, "",
                   "`sensor` (the FT sensor) or `computed` ((J^T)⁻¹ Q_r from the drives' "
                   "torques, the seed's eq. 12)"),
        DeclareKey("gains", T::kMap, "", "the force-torque law's gains"),
        DeclareKey("approach", T::kMap, "",
                   "start in free space: move along the force direction until the touch, then "
                   "ramp the force from the measured value; a phase that never touches fails the "
                   "run"),
    };
    for (const RegisteredPart& part : ForceParts()) keys.push_back(part.part->Key());
    return keys;
  }
  std::vector<SectionSpec> Sections() const override;
  std::shared_ptr<const PhaseSpec> Read(MapReader& r) const override;
};

std::vector<SectionSpec> ForceTorque::Sections() const {
  std::vector<SectionSpec> s;
  const LawFactory& ft_pid = KindLaw(*this);
  const std::map<std::string, std::string> pids = {
      {"force",
       "the force PID `{kp, ki, kd, tf}`: the same on each axis (identical X/Y/Z dynamics), on "
       "the reference-model error"},
      {"torque",
       "the torque PID `{kp, ki, kd, tf}`: the same on each axis, on the reference-model error"}};
  s.push_back({"gains", Name(), "the force-torque law `ft_pid`", LawKeys(ft_pid, "", pids)});
  for (const auto& [group, meaning] : pids) {
    s.push_back({"gains." + group, "", "a digital PID (derivative filtered by tf)",
                 LawKeys(ft_pid, group)});
  }
  AddSetpointSections(&s, "force", "N");
  AddSetpointSections(&s, "torque", "N·m");
  s.push_back(
      {"approach",
       "",
       "approach the surface from free space along the force direction",
       {DeclareKey("speed", T::kNumber, "m/s",
                   "the approach's speed along the force direction; the impact is about "
                   "m_eff·v/τ_c (2 mm/s ≈ 5 N at τ_c 5 ms)"),
        DeclareKey("touch_threshold", T::kNumber, "N", "the touch: |F_r| reaches this"),
        DeclareKey("tare", T::kBool, "",
                   "zero the feedback at the approach's first sample (in free space, as an FT "
                   "sensor is tared before contact): the wrench read then is subtracted for the "
                   "rest of the phase, so a payload error, a bias or a drift up to then no longer "
                   "reads as a touch; `feedback_error_sensor_N` still judges the untared sensor "
                   "path"),
        DeclareKey("regulate_after", T::kNumber, "s",
                   "the PIDs start this long after the touch, in whole samples (the feed-forward "
                   "alone takes the impact); default the force ramp + 4 τ_d")
            .Default("the force ramp + 4 τ_d")}});
  return s;
}

std::shared_ptr<const PhaseSpec> ForceTorque::Read(MapReader& r) const {
  auto p = std::make_shared<ForceTorqueSpec>();
  p->force = read::ReadSetpoint(r, "force");
  p->torque = read::ReadSetpoint(r, "torque");
  p->computed_feedback = r.String("feedback", "sensor", {"sensor", "computed"}) == "computed";
  p->gains = ReadTaskGains(r, *this);
  for (const RegisteredPart& part : ForceParts()) {
    if (r.Has(part.part->Key().name)) p->parts.push_back({&part, part.part->Read(r, p->Core())});
  }
  if (r.Has("approach")) {
    MapReader a = r.Map("approach");
    p->approach = true;
    p->approach_speed = a.Number("speed", p->approach_speed, Range::Positive());
    p->touch_threshold = a.Number("touch_threshold", p->touch_threshold, Range::Positive());
    p->tare = a.Bool("tare", false);
    p->regulate_after_touch = a.Has("regulate_after")
                                  ? a.Number("regulate_after", std::nullopt, Range::NonNegative())
                                  : -1.0;  // resolved with the reference time constant
    a.Done();
    if (p->force.magnitude <= 0) r.Fail("approach", "needs a force setpoint (it moves along it)");
  }
  return p;
}

}  // namespace

double ForceTorqueSpec::RegulateAfterTouch(double dt) const {
  return regulate_after_touch >= 0
             ? regulate_after_touch
             : force.ramp_time + 4 * FtLawParamsFrom(gains, dt).gains.response_time_constant;
}

PhasePlan ForceTorqueSpec::Plan(const PlanContext&, const Vec6&) const { return {}; }

std::unique_ptr<Task> ForceTorqueSpec::MakeTask(const TaskContext& ctx) const {
  return std::make_unique<ForceTorqueTask>(*this, RegulateAfterTouch(ctx.dt), ctx.dt, ctx.R_WB);
}

void ForceTorqueSpec::Describe(const PhasePlan&, RunMetricsSetup::PhaseInfo* p) const {
  p->kind = TaskKind::kForceTorque;
  p->moves = approach;
  p->from_free_space = approach;
  p->F_initial = force.initial;
  p->F_magnitude = force.magnitude;
  p->T_initial = torque.initial;
  p->T_magnitude = torque.magnitude;
  p->touch_threshold = touch_threshold;
  for (const PartUse& use : parts) {  // the first event of its parts
    const std::optional<double> end = use.registered->part->StepWindowEnd(*use.spec);
    if (end && !(p->step_ends_after <= *end)) p->step_ends_after = *end;
  }
}

const PhaseKind& ForceTorqueKind() {
  static const ForceTorque kKind;
  return kKind;
}

}  // namespace ftlab::ops
