#include "ops/hold/hold.h"

#include "control/builtin_laws.h"

namespace ftlab::ops {
namespace {

class Hold : public PhaseKind {
 public:
  std::string Name() const override { return "hold"; }
  std::string Meaning() const override { return "holds the previous phase's final joint target"; }
  std::vector<KeySpec> Keys() const override {
    return {DeclareKey("gains", KeyType::kMap, "", "the joint regulators' gains")};
  }
  std::vector<SectionSpec> Sections() const override {
    return {{"gains", "", "joint position regulators: a triple real pole at −ω per joint",
             LawKeys(KindLaw(*this), "")}};
  }
  std::shared_ptr<const PhaseSpec> Read(MapReader& phase) const override {
    auto spec = std::make_shared<HoldSpec>();
    spec->gains = ReadTaskGains(phase, *this);
    return spec;
  }
};

}  // namespace

PhasePlan HoldSpec::Plan(const PlanContext&, const Vec6& previous) const {
  PhasePlan plan;
  plan.target_q = previous;
  return plan;
}

std::unique_ptr<Task> HoldSpec::MakeTask(const TaskContext& ctx) const {
  // After a force phase the arm is where the contact left it: it holds there.
  return std::make_unique<FixedJointTask>(TaskKind::kHold,
                                          ctx.off_plan ? std::nullopt : ctx.plan->target_q);
}

void HoldSpec::Describe(const PhasePlan&, RunMetricsSetup::PhaseInfo* info) const {
  info->kind = TaskKind::kHold;
}

const PhaseKind& HoldKind() {
  static const Hold kKind;
  return kKind;
}

}  // namespace ftlab::ops
