// Headless run of a scenario: a RunSession to the end, then the outputs: timeseries.csv (the
// time-series observer), metrics.json (the metric observer's result, the checks, the IK reports,
// the run block) and the resolved scenario.yaml.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "scenario/run_plan.h"
#include "scenario/scenario.h"
#include "sim/session.h"

namespace ftlab {

struct RunOptions {
  std::string out_dir;              ///< "" = the scenario's outputs.dir
  bool write_outputs = true;        ///< false: simulate and compute metrics only
  PhysicsRecord* record = nullptr;  ///< not null: fill it (costs memory; benchmarks only)
};

struct CheckResult {
  Bound bound;
  std::optional<double> value;  ///< nullopt: the metric does not apply (a failed check)
  bool pass = false;
};

struct RunResult {
  enum class Status { kOk, kExpectFailed, kDiverged, kInterrupted };
  Status status = Status::kOk;
  std::string diagnostic;       ///< why it diverged (quantity, time), or failed beyond a bound
  nlohmann::json metrics;       ///< metric name -> number or null (deterministic)
  std::vector<CheckResult> checks;
  std::vector<std::string> failures;  ///< failures that are no bound (a phase never touched)
  std::string out_dir;          ///< where outputs went ("" if none)
  long steps = 0;               ///< physics steps taken
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;     ///< not deterministic; kept out of `metrics`
  double loop_time_s = 0.0;     ///< of wall_time_s: the stepping loop (the rest is set-up,
                                ///< metrics and committing the outputs)

  /// 0 ok, 1 an expect bound or a failure, 3 diverged, 128 + signal when interrupted (130
  /// SIGINT, 143 SIGTERM).
  int ExitCode() const;
};

/// Runs `s` with its plan (PlanScenario). Bad input was rejected before; a diverging simulation
/// (non-finite state, fault, MuJoCo warning or error) is a status, not an exception. Throws
/// IoError if outputs cannot be written. Outputs: timeseries.csv, scenario.yaml, metrics.json
/// (last), all written atomically; outputs of an earlier run in the same folder are removed first.
RunResult RunScenario(const Scenario& s, const RunPlan& plan, const RunOptions& options);

/// Checks `metrics` against the bounds.
std::vector<CheckResult> CheckBounds(const std::vector<Bound>& bounds,
                                     const nlohmann::json& metrics);

}  // namespace ftlab
