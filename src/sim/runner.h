// Headless run of a scenario: a RunSession to the end, then the outputs: timeseries.csv (the
// time-series observer), metrics.json (the metric observer's result, the checks, the IK reports,
// the run block) and the resolved scenario.yaml.
#pragma once

#include <nlohmann/json.hpp>

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scenario/run_plan.h"
#include "scenario/scenario.h"
#include "io/run_folder.h"
#include "sim/session.h"
#include "sim/timeseries_log.h"

namespace ftlab {

struct RunResult;

struct RunOptions {
  std::string out_dir;              ///< "" = the scenario's outputs.dir
  bool write_outputs = true;        ///< false: simulate and compute metrics only
  PhysicsRecord* record = nullptr;  ///< not null: fill it (costs memory; benchmarks only)
  TimeseriesTable* table = nullptr; ///< not null: keep the time series in it (the Python API)
  std::string what = "run";         ///< the command, for the output folder's lock (messages)
  bool progress = false;            ///< a progress line on a terminal once a run takes > 1 s
  /// Called with the staging folder before a completed run is published: more artifacts of
  /// the same set (video, frames, plots) go there.
  std::function<void(const std::string& staging)> before_publish;
  /// Top-level names before_publish adds (video.mp4, frames, plots): a user's entry of one of
  /// these names in the output folder is refused before the run starts.
  std::vector<std::string> extra_outputs;
  /// Called with the run's result just before its set is published (completed or diverged):
  /// the command's report goes out here, so a failed write to stdout (a full disk, a closed
  /// pipe) throws IoError and nothing is published.
  std::function<void(const RunResult&)> before_commit;
};

struct CheckResult {
  Bound bound;
  std::optional<double> value;  ///< nullopt: null (a failed check)
  bool pass = false;
  std::string null_reason;      ///< why the value is null when it applies ("": does not apply)
};

struct RunResult {
  enum class Status { kOk, kExpectFailed, kDiverged, kInterrupted };
  Status status = Status::kOk;
  std::string diagnostic;       ///< why it diverged (quantity, time), or failed beyond a bound
  nlohmann::json metrics;       ///< metric name -> number or null (deterministic)
  /// Sub-sample twins of the timed metrics (RunMetrics::Ranking), for tune's ranking only; not
  /// written anywhere.
  nlohmann::json ranking;
  std::vector<CheckResult> checks;
  std::vector<std::string> failures;  ///< failures that are no bound (a phase never touched, a
                                      ///< joint at its limit), and a bound on a metric that is
                                      ///< null because its signal never settled
  std::map<std::string, std::string> null_reasons;  ///< RunMetrics::NullReasons()
  std::string out_dir;          ///< where outputs went ("" if none)
  long steps = 0;               ///< physics steps taken
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;     ///< not deterministic; kept out of `metrics`
  double loop_time_s = 0.0;     ///< of wall_time_s: the stepping loop (the rest is set-up,
                                ///< metrics and committing the outputs)
  std::string metrics_document; ///< metrics.json's text (status diverged when it diverged; ""
                                ///< when interrupted)

  /// 0 ok, 1 an expect bound or a failure, 3 diverged, 128 + signal when interrupted (130
  /// SIGINT, 143 SIGTERM).
  int ExitCode() const;
};

/// One run, step by step: the session with its outputs. RunScenario is `ScenarioRun r(...); while
/// (r.Step()) {} return r.Finish();`; the Python API's Session steps it itself.
class ScenarioRun {
 public:
  /// Removes an earlier run's results from the output folder (when writing outputs) and builds
  /// the session; throws IoError if the folder cannot be made.
  ScenarioRun(const Scenario& s, const RunPlan& plan, const RunOptions& options);
  ~ScenarioRun();
  ScenarioRun(const ScenarioRun&) = delete;
  ScenarioRun& operator=(const ScenarioRun&) = delete;
  /// One physics step; false once the run has ended (see RunSession::Step).
  bool Step();
  const RunSession& session() const { return *session_; }
  /// Ends the run where it is (the steps left are not taken): status, metrics, checks, and
  /// the outputs committed when the run completed. Call once.
  RunResult Finish();

 private:
  // Writes the run's files into the staging folder, runs before_publish (a completed run),
  // and publishes the set.
  void Publish(bool completed);

  const Scenario& s_;
  const RunPlan& plan_;
  RunOptions options_;
  std::chrono::steady_clock::time_point wall_start_, loop_start_;
  bool stepping_ = false;
  double loop_time_s_ = 0.0;
  RunResult result_;
  std::unique_ptr<RunFolderTransaction> folder_;  // when writing outputs
  std::unique_ptr<TimeseriesLog> log_;
  std::unique_ptr<RunSession> session_;
  std::unique_ptr<PhysicsRecorder> recorder_;
};

/// "ok", "expect_failed", "diverged", "interrupted" (metrics.json's and the manifest's status).
const char* RunStatusName(RunResult::Status s);

/// The manifest's description of a run folder being published from `staging` (status, exit
/// code, scenario name, file and the SHA-256 of its resolved copy, ftlab's version).
nlohmann::json RunManifestInfo(const std::string& name, const std::string& file,
                               const RunResult& r, const std::string& staging);

/// Runs `s` with its plan (PlanScenario). Bad input was rejected before; a diverging simulation
/// (non-finite state, fault, MuJoCo warning or error) is a status, not an exception. Throws
/// IoError if outputs cannot be written, or at once if another ftlab holds the folder.
/// Outputs: timeseries.csv, scenario.yaml, metrics.json and manifest.json, published together
/// (io/run_folder.h) in place of an earlier run's set. A diverged run publishes its evidence
/// (the time series up to the fault; metrics.json with status "diverged" and why); an
/// interrupted one publishes nothing.
RunResult RunScenario(const Scenario& s, const RunPlan& plan, const RunOptions& options);

/// Checks `metrics` against the bounds.
std::vector<CheckResult> CheckBounds(const std::vector<Bound>& bounds,
                                     const nlohmann::json& metrics,
                                     const std::map<std::string, std::string>& null_reasons = {});

}  // namespace ftlab
