// The registry of metric names a scenario's `expect:` block may bound (see shared/METRICS.md).
#pragma once

#include <string>
#include <vector>

namespace ftlab {

struct MetricInfo {
  const char* name;
  const char* unit;
  const char* meaning;
};

/// Every metric ftlab can write to metrics.json, with unit and one-line meaning.
const std::vector<MetricInfo>& KnownMetrics();

/// True if `name` is in KnownMetrics().
bool IsKnownMetric(const std::string& name);

}  // namespace ftlab
