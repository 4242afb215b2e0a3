// `ftlab run` as library functions: a scenario prepared (loaded, planned, its output folder
// reserved, the renderer checked) and then run, its result set (timeseries.csv, metrics.json,
// scenario.yaml, manifest.json and, if asked, video.mp4, frames/, plots/) published whole.
#pragma once

#include <functional>
#include <string>

#include "scenario/run_plan.h"
#include "scenario/scenario.h"
#include "sim/runner.h"

namespace ftlab {

struct RunCommandOptions {
  std::string scenario;           ///< the scenario file
  std::vector<std::string> sets;  ///< key.path=value overrides
  /// "" = a new OUTPUTS_DIR/<timestamp>/ (outputs.dir) and OUTPUTS_DIR/latest pointing at it;
  /// else this folder, replaced by the run.
  std::string out_dir;
  bool video = false, frames = false, plots = false;  ///< video.mp4, frames/, plots/ too

  /// True if the options can be run; else *why (may be null) names the option.
  bool IsValid(std::string* why) const;
};

/// A run ready to go: what PrepareRunCommand checked and reserved.
struct PreparedRun {
  RunCommandOptions options;
  Scenario scenario;
  RunPlan plan;
  bool history = false;  ///< out_dir was reserved as a new timestamped folder
  std::string out_dir;   ///< where the run publishes
};

struct RunCommandResult {
  const Scenario* scenario = nullptr;
  std::string scenario_file;
  RunResult run;
  std::string rendered;  ///< "rendered N frames (F fps end to end): video.mp4" ("" if none)

  int ExitCode() const { return run.ExitCode(); }
  /// The run's line, the metrics that apply and the expect: bounds (as ftlab run prints them).
  std::string Summary() const;
  /// The summary, the rendering and where the results are (stdout).
  std::string BriefReport() const;
  /// Why there are no results, or which bounds failed: "ftlab: ..." lines (stderr); "" if none.
  std::string Problems() const;
};

/// Loads and plans the scenario, checks ffmpeg and the render settings when a video or frames are
/// asked for (before simulating), and reserves the output folder (a user's own `latest` is
/// refused, never replaced). Throws InputError for bad input.
PreparedRun PrepareRunCommand(const RunCommandOptions& options);

/// Runs a prepared scenario. `report` is called with the result before the set is published:
/// a throw there (a report that cannot be written) publishes nothing. Returns the exit code.
int ExecuteRunCommand(PreparedRun& run, const std::function<void(const RunCommandResult&)>& report);

}  // namespace ftlab
