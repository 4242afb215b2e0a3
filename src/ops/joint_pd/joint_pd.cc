#include "ops/joint_pd/joint_pd.h"

#include "control/builtin_laws.h"

namespace ftlab::ops {
namespace {

class JointPd : public PhaseKind {
 public:
  std::string Name() const override { return "joint_pd"; }
  std::string Meaning() const override {
    return "joint-space PD, derivative on the measurement, output clamped to the motor limits";
  }
  std::vector<KeySpec> Keys() const override {
    std::vector<KeySpec> keys = TargetKeys("q at the phase start");
    for (KeySpec& k : LawKeys(KindLaw(*this), "")) keys.push_back(std::move(k));
    return keys;
  }
  std::vector<SectionSpec> Sections() const override {
    std::vector<SectionSpec> s;
    AddPoseSections(&s, "target_pose");
    return s;
  }
  std::shared_ptr<const PhaseSpec> Read(MapReader& r) const override {
    auto p = std::make_shared<JointPdSpec>();
    read::ReadTarget(r, &p->target_q, &p->target_pose);
    ReadLawParams(r, KindLaw(*this), &p->gains);  // its own kp, kd
    return p;
  }
};

}  // namespace

PhasePlan JointPdSpec::Plan(const PlanContext& ctx, const Vec6& previous) const {
  PhasePlan plan;
  plan.target_q =
      target_pose ? ctx.solve(*target_pose, ctx.key + ".target_pose", &previous) : target_q;
  return plan;
}

std::unique_ptr<Task> JointPdSpec::MakeTask(const TaskContext& ctx) const {
  return std::make_unique<FixedJointTask>(TaskKind::kJointPd, ctx.plan->target_q);
}

void JointPdSpec::Describe(const PhasePlan&, RunMetricsSetup::PhaseInfo* info) const {
  info->kind = TaskKind::kJointPd;
  info->moves = target_q || target_pose;
}

bool JointPdSpec::Goal(const PhasePlan&, Vec3* p, Mat3* R) const {
  if (!target_pose) return false;
  *p = target_pose->position;
  *R = target_pose->R;
  return true;
}

const PhaseKind& JointPdKind() {
  static const JointPd kKind;
  return kKind;
}

}  // namespace ftlab::ops
