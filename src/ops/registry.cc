#include "ops/registry.h"

#include <stdexcept>

#include "metrics/metric_names.h"
#include "metrics/run_metrics.h"
#include "ops/force_torque/force_torque.h"
#include "ops/hold/hold.h"
#include "ops/joint_pd/joint_pd.h"
#include "ops/lift_off/lift_off.h"
#include "ops/motion/motion.h"
#include "ops/move/move.h"
#include "ops/phase_kind.h"
#include "ops/screw/screw.h"

namespace ftlab::ops {
namespace {

// The phase kinds: one line per kind, in the order of the `controller:` choices.
std::vector<const PhaseKind*> ListedKinds() {
  return {
      &JointPdKind(),
      &MoveKind(),
      &HoldKind(),
      &ForceTorqueKind(),
  };
}

// The registration list: one line per part, in the order of their calls, columns and metrics.
std::vector<const ForcePart*> Listed() {
  return {
      &MotionPart(),
      &ScrewPart(),
      &LiftOffPart(),
  };
}

}  // namespace

const std::vector<const PhaseKind*>& PhaseKinds() {
  static const std::vector<const PhaseKind*> kKinds = ListedKinds();
  return kKinds;
}

const PhaseKind* FindPhaseKind(const std::string& name) {
  for (const PhaseKind* k : PhaseKinds()) {
    if (k->Name() == name) return k;
  }
  return nullptr;
}

std::vector<std::string> PhaseKindNames() {
  std::vector<std::string> names;
  for (const PhaseKind* k : PhaseKinds()) names.push_back(k->Name());
  return names;
}

const std::vector<RegisteredPart>& ForceParts() {
  static const std::vector<RegisteredPart> kParts = [] {
    std::vector<RegisteredPart> parts;
    int offset = 0;
    for (const ForcePart* p : Listed()) {
      parts.push_back({p, offset});
      offset += static_cast<int>(p->Columns().size());
    }
    if (offset > kPartSlots) {
      throw std::logic_error("ftlab: the parts record " + std::to_string(offset) +
                             " values per sample; common/sample.h's kPartSlots is " +
                             std::to_string(kPartSlots));
    }
    return parts;
  }();
  return kParts;
}

const PartRecord& IdleRecord() {
  static const PartRecord kIdle = [] {
    PartRecord rec{};
    const std::vector<PartColumn> columns = PartColumns();
    for (size_t i = 0; i < columns.size(); ++i) rec[i] = columns[i].idle;
    return rec;
  }();
  return kIdle;
}

std::vector<PartColumn> PartColumns() {
  std::vector<PartColumn> columns;
  for (const RegisteredPart& r : ForceParts()) {
    for (PartColumn& c : r.part->Columns()) columns.push_back(std::move(c));
  }
  return columns;
}

const std::vector<MetricDoc>& AllMetrics() {
  static const std::vector<MetricDoc> kAll = [] {
    std::vector<MetricDoc> all;
    for (const MetricInfo& m : KnownMetrics()) {
      all.push_back({m.name, m.unit, MetricScopeText(m.scope), m.meaning});
    }
    for (const RegisteredPart& r : ForceParts()) {
      for (const PartMetricInfo& m : r.part->Metrics()) {
        if (FindMetric(m.name)) {
          throw std::logic_error(std::string("ftlab: part metric '") + m.name +
                                 "' is also a core metric");
        }
        all.push_back({m.name, m.unit, m.scope, m.meaning});
      }
    }
    return all;
  }();
  return kAll;
}

bool IsKnownMetric(const std::string& name) {
  for (const MetricDoc& m : AllMetrics()) {
    if (m.name == name) return true;
  }
  return false;
}

void AddPartAccumulators(RunMetrics* metrics, const PartRunSetup& setup) {
  for (const RegisteredPart& r : ForceParts()) {
    metrics->AddPart(r.part->MakeAccumulator(setup), r.offset);
  }
}

}  // namespace ftlab::ops
