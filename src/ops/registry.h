// The lists of phase kinds and of operations' parts (ops/registry.cc: one line each) and what
// derives from them: the `controller:` choices, each part's record slots, the record's columns,
// the metrics beside the core's, the accumulators.
#pragma once

#include <string>
#include <vector>

#include "common/sample.h"
#include "ops/force_part.h"

namespace ftlab {
class RunMetrics;
}

namespace ftlab::ops {

class PhaseKind;

/// Every phase kind, in registration order (the `controller:` choices keep it).
const std::vector<const PhaseKind*>& PhaseKinds();

/// The kind named `name` (a `controller:`), or null.
const PhaseKind* FindPhaseKind(const std::string& name);

/// The kinds' names, in registration order.
std::vector<std::string> PhaseKindNames();

/// A registered part and the first of its record slots in Sample::parts.
struct RegisteredPart {
  const ForcePart* part = nullptr;
  int offset = 0;
};

/// Every part, in registration order (their keys, columns, metrics and calls keep it).
const std::vector<RegisteredPart>& ForceParts();

/// A record with every slot at its column's idle value.
const PartRecord& IdleRecord();

/// Every part's columns, in slot order (timeseries.csv's last columns).
std::vector<PartColumn> PartColumns();

/// One metric of metrics.json, the core's (metrics/metric_names.h) or a part's.
struct MetricDoc {
  std::string name, unit, scope, meaning;
};

/// The core's metrics, then each part's.
const std::vector<MetricDoc>& AllMetrics();

/// True if `name` is one of AllMetrics().
bool IsKnownMetric(const std::string& name);

/// Gives `metrics` every part's accumulator, each with its slots.
void AddPartAccumulators(RunMetrics* metrics, const PartRunSetup& setup);

/// A phase's composed part: the registered part and its keys as read.
struct PartUse {
  const RegisteredPart* registered = nullptr;
  std::shared_ptr<const PartSpec> spec;
};

}  // namespace ftlab::ops
