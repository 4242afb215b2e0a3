// The metrics of an operation's part (ops/): the metrics it declares, and the accumulator the
// run's metric observer (RunMetrics) feeds with every sample and the part's own record slots.
// Pure math, like the rest of metrics/.
#pragma once

#include <nlohmann/json.hpp>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/sample.h"

namespace ftlab {

/// A sample's ground-truth contact: |F_true| (a contact's normal force) at or above this (N).
constexpr double kContactForceThreshold = 0.1;

/// y's component along y_p (|y_p| = norm > 0) less |y_p|: a regulated vector's error along its
/// setpoint's axis.
inline double ErrorAlong(const Vec3& y, const Vec3& y_p, double norm) {
  return y.dot(y_p / norm) - norm;
}

/// One metric a part declares, as the core's MetricInfo does (docs/reference/metrics.md lists
/// both): its name in metrics.json and `expect:`, unit, where it applies and what it means.
struct PartMetricInfo {
  const char* name;
  const char* unit;
  const char* scope;  ///< where it applies, in words (elsewhere it is null)
  const char* meaning;
};

/// Writes each metric of `infos` with its value (null where it does not apply) into `out`: one
/// value per metric, in order (checked when it compiles).
template <size_t N, size_t M>
void PutMetrics(nlohmann::json* out, const PartMetricInfo (&infos)[N],
                const std::optional<double> (&values)[M]) {
  static_assert(N == M, "PutMetrics: one value per declared metric");
  for (size_t i = 0; i < N; ++i) {
    (*out)[infos[i].name] = values[i] ? nlohmann::json(*values[i]) : nlohmann::json(nullptr);
  }
}

/// A part's metric accumulator: one per run, fed every force-phase sample of it.
class PartAccumulator {
 public:
  virtual ~PartAccumulator() = default;
  /// Force-phase sample `s` (ts: the controller period); `record` is the part's slots of s.parts.
  virtual void Add(const Sample& s, const double* record, double ts) = 0;
  /// True if a sample with this record lies past an event of the part that ends the force
  /// step's window (its metrics are judged up to the sample before).
  virtual bool EndsStep(const double* record) const {
    (void)record;
    return false;
  }
  /// Writes every metric the part declares into `out` (null where it does not apply).
  virtual void Put(nlohmann::json* out) const = 0;
  /// Reasons the run failed that are no bound, one line each.
  virtual std::vector<std::string> Failures() const { return {}; }
  /// Why a metric that applies is null (metric name -> one line; none: every null one does not
  /// apply), for metrics.json's null_reasons and the failed check of a bound on it.
  virtual std::map<std::string, std::string> NullReasons() const { return {}; }
};

}  // namespace ftlab
