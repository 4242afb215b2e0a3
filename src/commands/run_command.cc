#include "commands/run_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "commands/check_command.h"
#include "commands/plot_script.h"
#include "commands/text.h"
#include "common/errors.h"
#include "io/run_folder.h"
#include "render/renderer.h"
#include "render/replay.h"
#include "render/video.h"

namespace ftlab {
namespace {

// The metrics that apply, times at the controller-sample resolution they have.
std::string MetricLines(const Scenario& s, const RunResult& r) {
  const int time_digits =
      std::max(0, static_cast<int>(std::ceil(-std::log10(s.controller_period) - 1e-9)));
  std::string out;
  int not_applying = 0;
  for (const auto& [name, value] : r.metrics.items()) {
    if (value.is_null()) {
      ++not_applying;
    } else if (value.is_number()) {
      const bool time = name.size() > 2 && name.compare(name.size() - 2, 2, "_s") == 0;
      out += time ? Format("  %-34s %.*f\n", name.c_str(), time_digits, value.get<double>())
                  : Format("  %-34s %.6g\n", name.c_str(), value.get<double>());
    }
  }
  return out + Format(
                   "  (%d metrics do not apply to this run; per-phase and per-joint values are "
                   "in metrics.json)\n",
                   not_applying);
}

}  // namespace

bool RunCommandOptions::IsValid(std::string* why) const {
  if (scenario.empty()) {
    if (why) *why = "run: a scenario file is required";
    return false;
  }
  return true;
}

std::string RunCommandResult::Summary() const {
  const RunResult& r = run;
  std::string out = Format("%s: %.3f s simulated in %ld steps, %.2f s wall (%.0fx realtime)\n",
                           scenario->name.c_str(), r.sim_time_s, r.steps, r.wall_time_s,
                           r.sim_time_s / std::max(r.wall_time_s, 1e-9));
  if (r.status == RunResult::Status::kInterrupted) return out;
  if (r.status == RunResult::Status::kDiverged) return out + "DIVERGED: " + r.diagnostic + "\n";
  out += MetricLines(*scenario, r);
  for (const auto& c : r.checks) {
    const std::string value = c.value ? ReportNumber(*c.value) : "null";
    out += Format("  expect %-32s %-14s %-24s %s\n", c.bound.metric.c_str(), value.c_str(),
                  BoundText(c.bound).c_str(), c.pass ? "pass" : "FAIL");
  }
  for (const auto& f : r.failures) out += "FAILED: " + f + "\n";
  return out;
}

std::string RunCommandResult::BriefReport() const {
  std::string out = Summary();
  if (!rendered.empty()) out += rendered + "\n";
  if (run.status != RunResult::Status::kInterrupted && run.status != RunResult::Status::kDiverged) {
    out +=
        "results: " + run.out_dir + "/{timeseries.csv,metrics.json,scenario.yaml,manifest.json}\n";
  }
  return out;
}

std::string RunCommandResult::Problems() const {
  if (run.status == RunResult::Status::kInterrupted) {
    return "ftlab: " + scenario_file + ": " + run.diagnostic + " (no results written)\n";
  }
  if (run.status == RunResult::Status::kDiverged) {
    return "ftlab: " + scenario_file + ": simulation diverged: " + run.diagnostic +
           " (evidence: " + run.out_dir +
           "/{timeseries.csv up to the fault, metrics.json with status diverged})\n";
  }
  std::string out;
  for (const auto& c : run.checks) {
    if (c.pass) continue;
    out += "ftlab: " + c.bound.where + ": expect " + c.bound.metric + " failed: value " +
           (c.value ? ReportNumber(*c.value)
                    : "null (" + (c.null_reason.empty() ? "does not apply" : c.null_reason) + ")") +
           ", bound " +
           BoundText(c.bound) + "\n";
  }
  return out;
}

PreparedRun PrepareRunCommand(const RunCommandOptions& o) {
  if (std::string why; !o.IsValid(&why)) throw ScenarioError(why);
  Scenario s = LoadScenario(o.scenario, o.sets);
  RunPlan plan = PlanScenario(s);
  if (o.video || o.frames) {  // before simulating, not after
    CheckFfmpeg();
    CheckRenderSpec(plan.arm.model(), s.render, o.video);
  }
  // Without out_dir: a new folder per run, runs/<name>/<timestamp>/, and runs/<name>/latest
  // pointing at it; a re-run never replaces an earlier result unless out_dir says so.
  const bool history = o.out_dir.empty();
  if (history) CheckLatest(s.out_dir);  // a user's own 'latest' is refused, not replaced
  std::string out_dir = history ? ReserveTimestampedFolder(s.out_dir) : o.out_dir;
  return PreparedRun{o, std::move(s), std::move(plan), history, std::move(out_dir)};
}

int ExecuteRunCommand(PreparedRun& p, const std::function<void(const RunCommandResult&)>& report) {
  const RunCommandOptions& o = p.options;
  const Scenario& s = p.scenario;
  RunOptions options;
  options.out_dir = p.out_dir;
  options.what = "ftlab run";
  options.progress = true;  // on a terminal, for runs longer than a second
  // Video, frames and plots are artifacts of the same set: made in the staging folder and
  // published with the run's files.
  RunCommandResult result;
  result.scenario = &s;
  result.scenario_file = o.scenario;
  if (o.video || o.frames || o.plots) {
    options.before_publish = [&](const std::string& staging) {
      if (o.video || o.frames) {
        RenderOutputs ro;
        if (o.video) ro.video_path = staging + "/video.mp4";
        if (o.frames) ro.frames_dir = staging + "/frames";
        const auto st = RenderRun(staging, s.render, ro);
        result.rendered = "rendered " + std::to_string(st.frames) + " frames (" +
                          ReportNumber(st.frames / std::max(st.total_s, 1e-9)) +
                          " fps end to end)" + (o.video ? ": video.mp4" : "") +
                          (o.frames ? " frames/" : "");
      }
      if (o.plots && RunPlotScript("plot_run.py", "FTLAB_PLOT_SCRIPT", staging) != 0) {
        throw IoError("plotting failed: no results published");
      }
    };
  }
  if (o.video) options.extra_outputs.push_back("video.mp4");
  if (o.frames) options.extra_outputs.push_back("frames");
  if (o.plots) options.extra_outputs.push_back("plots");
  // The report goes out before the set is published: a failed report publishes nothing (the
  // earlier set stays).
  bool reported = false;
  options.before_commit = [&](const RunResult& r) {
    reported = true;
    result.run = r;
    if (report) report(result);
  };
  const RunResult r = RunScenario(s, p.plan, options);
  if (p.history && !r.out_dir.empty()) PointLatest(s.out_dir, r.out_dir);
  if (!reported) {
    result.run = r;
    if (report) report(result);
  }
  return r.ExitCode();
}

}  // namespace ftlab
