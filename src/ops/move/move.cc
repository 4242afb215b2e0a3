#include "ops/move/move.h"

#include <string>

#include "control/builtin_laws.h"

namespace ftlab::ops {
namespace {

using T = KeyType;

// The planned program q_p(t), dq_p, ddq_p from the phase start.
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

class Move : public PhaseKind {
 public:
  std::string Name() const override { return "move"; }
  std::string Meaning() const override {
    return "position control along a program planned when the scenario is prepared";
  }
  std::vector<KeySpec> Keys() const override {
    std::vector<KeySpec> keys = TargetKeys("required: target_q or target_pose");
    keys.insert(
        keys.end(),
        {
            DeclareKey(
                "path", T::kString, "",
                "`cartesian`: a straight TCP line with the orientation on the SO(3) geodesic, "
                "the IK solved each controller sample (its branch kept); `joint`: joint-space "
                "interpolation"),
            DeclareKey("profile", T::kString, "",
                       "`quintic` or `trapezoidal`: one s(t) for all coordinates, so every axis "
                       "arrives together"),
            DeclareKey("approach_distance", T::kNumber, "m",
                       "stop short of a pose target, backed off along its approach axis a (the "
                       "pre-contact approach pose); a following `move` to the same pose (a YAML "
                       "anchor avoids repeating it) goes straight in"),
            DeclareKey("limits", T::kMap, "", "the program's speed and acceleration limits"),
            DeclareKey("gains", T::kMap, "", "the joint regulators' gains"),
        });
    return keys;
  }
  std::vector<SectionSpec> Sections() const override {
    std::vector<SectionSpec> s;
    AddPoseSections(&s, "target_pose");
    s.push_back(
        {"limits",
         "",
         "limits of a planned move",
         {DeclareKey("linear_velocity", T::kNumber, "m/s", "TCP speed"),
          DeclareKey("linear_acceleration", T::kNumber, "m/s²", "TCP acceleration"),
          DeclareKey("angular_velocity", T::kNumber, "rad/s", "TCP angular speed"),
          DeclareKey("angular_acceleration", T::kNumber, "rad/s²", "TCP angular acceleration"),
          DeclareKey("joint_velocity", T::kNumbers, "rad/s",
                     "per joint (6); programs are stretched until they hold"),
          DeclareKey("joint_acceleration", T::kNumbers, "rad/s²", "per joint (6)")}});
    s.push_back({"gains", "", "joint position regulators: a triple real pole at −ω per joint",
                 LawKeys(KindLaw(*this), "")});
    return s;
  }
  std::shared_ptr<const PhaseSpec> Read(MapReader& r) const override {
    auto p = std::make_shared<MoveSpec>();
    p->path = r.String("path", "cartesian", {"cartesian", "joint"}) == "joint"
                  ? MoveSpec::Path::kJoint
                  : MoveSpec::Path::kCartesian;
    p->profile = Profile::ParseKind(r.String("profile", "quintic", {"quintic", "trapezoidal"}));
    read::ReadTarget(r, &p->target_q, &p->target_pose);
    if (!p->target_q && !p->target_pose) {
      r.Fail("target_pose", "missing; a move needs target_pose or target_q / target_q_deg");
    }
    p->approach_distance = r.Number("approach_distance", 0.0, Range::Closed(0.0, 1.0));
    if (p->approach_distance > 0 && !p->target_pose) {
      r.Fail("approach_distance", "needs a target_pose (the approach axis is the pose's a axis)");
    }
    ReadLimits(r, &p->limits);
    p->gains = ReadTaskGains(r, *this);
    return p;
  }

 private:
  static void ReadLimits(MapReader& r, MoveLimits* m) {
    MapReader l = r.Map("limits", true);
    m->linear_velocity = l.Number("linear_velocity", m->linear_velocity, Range::Positive());
    m->linear_acceleration =
        l.Number("linear_acceleration", m->linear_acceleration, Range::Positive());
    m->angular_velocity = l.Number("angular_velocity", m->angular_velocity, Range::Positive());
    m->angular_acceleration =
        l.Number("angular_acceleration", m->angular_acceleration, Range::Positive());
    m->joint_velocity =
        l.Vector("joint_velocity", 6, Eigen::VectorXd(m->joint_velocity), Range::Positive());
    m->joint_acceleration = l.Vector("joint_acceleration", 6,
                                     Eigen::VectorXd(m->joint_acceleration), Range::Positive());
    l.Done();
  }
};

}  // namespace

// The target (solved by IK from q_start), the optional approach pose, and the sampled program
// at the controller period. Failures are bad input naming the key.
std::shared_ptr<const JointProgram> MoveSpec::Replan(const PlanContext& ctx,
                                                     const Vec6& q_start) const {
  auto program = std::make_shared<JointProgram>();
  IkSolver& solver = *ctx.solver;
  const double ts = ctx.controller_period;
  auto plan_to = [&](const Vec6& q0, const Vec3& p, const Mat3& R, const std::string& what) {
    JointProgram seg;
    std::string error;
    if (path == Path::kCartesian) {
      if (!PlanCartesianMove(solver, q0, p, R, profile, limits, ts, &seg, &error)) {
        throw ScenarioError(target_pose
                                ? target_pose->where + ": " + ctx.key + ": " + what + ": " + error
                                : ctx.file + ": " + ctx.key + ": " + error);
      }
    } else {
      IkOptions o = target_pose ? target_pose->ik : IkOptions();
      IkResult r = solver.Solve({p, R}, &q0, o);
      if (!r.converged) {
        throw ScenarioError(ctx.file + ": " + ctx.key + ": " + what +
                            ": unreachable: " + r.message);
      }
      seg = PlanJointMove(solver, q0, r.q, profile, limits, ts);
    }
    program->Append(seg);
  };
  if (target_pose) {
    const PoseSpec& pose = *target_pose;
    // With an approach distance the move stops at the pre-contact approach pose, backed off
    // along the pose's approach axis a; a following move to the same pose goes straight in.
    const Vec3 goal = pose.position - approach_distance * pose.R.col(2);
    plan_to(q_start, goal, pose.R, approach_distance > 0 ? "approach pose" : "target pose");
  } else {
    Vec3 p;
    Mat3 R;
    solver.Fk(*target_q, &p, &R);
    if (path == Path::kJoint) {
      program->Append(PlanJointMove(solver, q_start, *target_q, profile, limits, ts));
    } else {
      plan_to(q_start, p, R, "target");
    }
  }
  return program;
}

PhasePlan MoveSpec::Plan(const PlanContext& ctx, const Vec6& previous) const {
  PhasePlan plan;
  plan.program = Replan(ctx, previous);
  if (ctx.duration && plan.program->duration() > *ctx.duration + 1e-9) {
    throw ScenarioError(ctx.file + ": " + ctx.key + ".duration: the planned move takes " +
                        std::to_string(plan.program->duration()) +
                        " s within its limits; expected a phase at least that long");
  }
  return plan;
}

std::unique_ptr<Task> MoveSpec::MakeTask(const TaskContext& ctx) const {
  return std::make_unique<MoveTask>(ctx.program ? ctx.program : ctx.plan->program);
}

void MoveSpec::Describe(const PhasePlan& plan, RunMetricsSetup::PhaseInfo* info) const {
  info->kind = TaskKind::kMove;
  info->moves = true;
  info->q_program = &plan.program->q;
  info->p_program = &plan.program->p_BT;
  info->program_duration = plan.program->duration();
}

bool MoveSpec::Goal(const PhasePlan& plan, Vec3* p, Mat3* R) const {
  *p = plan.program->p_BT.back();
  *R = plan.program->R_end;
  return true;
}

const PhaseKind& MoveKind() {
  static const Move kKind;
  return kKind;
}

}  // namespace ftlab::ops
