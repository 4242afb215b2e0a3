#include "sim/runner.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "common/interrupt.h"
#include "common/version.h"
#include "common/progress.h"
#include "ik/ik_json.h"
#include "io/atomic_file.h"
#include "sim/timeseries_log.h"

namespace ftlab {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

nlohmann::json OrNull(const std::optional<double>& x) {
  return x ? nlohmann::json(*x) : nlohmann::json(nullptr);
}

// Peak resident memory of this process so far (VmHWM), MB; null where /proc is missing.
nlohmann::json PeakRssMb() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return nullptr;
  char line[256];
  nlohmann::json out = nullptr;
  while (std::fgets(line, sizeof(line), f)) {
    long kb = 0;
    if (std::sscanf(line, "VmHWM: %ld kB", &kb) == 1) out = kb / 1024.0;
  }
  std::fclose(f);
  return out;
}

// metrics.json: the metrics, the checks, the IK reports and the run block.
std::string MetricsDocument(const Scenario& s, const RunPlan& plan, const RunResult& r,
                            const mjData* d) {
  nlohmann::json doc;
  doc["scenario"] = s.name;
  doc["file"] = s.file;
  doc["status"] = RunStatusName(r.status);
  if (r.status == RunResult::Status::kDiverged) doc["diagnostic"] = r.diagnostic;
  doc["metrics"] = r.metrics;
  nlohmann::json checks = nlohmann::json::array();
  for (const CheckResult& c : r.checks) {
    checks.push_back({{"metric", c.bound.metric},
                      {"value", OrNull(c.value)},
                      {"min", OrNull(c.bound.min)},
                      {"max", OrNull(c.bound.max)},
                      {"pass", c.pass}});
    if (!c.null_reason.empty()) checks.back()["null_reason"] = c.null_reason;
  }
  doc["checks"] = checks;
  doc["failures"] = r.failures;
  doc["null_reasons"] = r.null_reasons;
  nlohmann::json ik = nlohmann::json::array();
  for (const IkReport& rep : plan.ik_reports) {
    nlohmann::json j = IkResultJson(rep.result, plan.arm, rep.options);
    j.erase("time_ms");  // not deterministic
    j["key"] = rep.key;
    ik.push_back(j);
  }
  doc["ik"] = ik;
  doc["run"] = {{"steps", r.steps},
                {"sim_time_s", r.sim_time_s},
                {"timestep_s", s.timestep},
                {"controller_period_s", s.controller_period},
                {"wall_time_s", r.wall_time_s},
                {"loop_time_s", r.loop_time_s},
                {"max_contacts", d->maxuse_con},         // against the MJCF's nconmax
                {"max_constraint_rows", d->maxuse_efc},  // against njmax
                {"max_stack_mjtnums", d->maxuse_stack},
                {"peak_rss_mb", PeakRssMb()},  // the whole process, at the end of the run
                {"realtime_factor", r.sim_time_s / std::max(r.wall_time_s, 1e-9)}};
  return doc.dump(2) + "\n";
}

}  // namespace

const char* RunStatusName(RunResult::Status s) {
  switch (s) {
    case RunResult::Status::kOk: return "ok";
    case RunResult::Status::kExpectFailed: return "expect_failed";
    case RunResult::Status::kDiverged: return "diverged";
    case RunResult::Status::kInterrupted: return "interrupted";
  }
  return "unknown";
}

int RunResult::ExitCode() const {
  switch (status) {
    case Status::kOk: return 0;
    case Status::kExpectFailed: return 1;
    case Status::kDiverged: return 3;
    case Status::kInterrupted: return 128 + (InterruptSignal() ? InterruptSignal() : 2);
  }
  return 3;
}

std::vector<CheckResult> CheckBounds(const std::vector<Bound>& bounds,
                                     const nlohmann::json& metrics,
                                     const std::map<std::string, std::string>& null_reasons) {
  std::vector<CheckResult> out;
  for (const Bound& b : bounds) {
    CheckResult c;
    c.bound = b;
    const auto it = metrics.find(b.metric);
    if (it != metrics.end() && it->is_number()) c.value = it->get<double>();
    c.pass = c.value && std::isfinite(*c.value) && (!b.min || *c.value >= *b.min) &&
             (!b.max || *c.value <= *b.max);
    if (const auto why = null_reasons.find(b.metric); !c.value && why != null_reasons.end()) {
      c.null_reason = why->second;
    }
    out.push_back(c);
  }
  return out;
}

ScenarioRun::ScenarioRun(const Scenario& s, const RunPlan& plan, const RunOptions& options)
    : s_(s), plan_(plan), options_(options), wall_start_(Clock::now()) {
  result_.out_dir = options.write_outputs
                        ? (options.out_dir.empty() ? s.out_dir : options.out_dir)
                        : "";
  std::string csv;
  if (options.write_outputs) {
    // The folder's lock at once (a second writer fails before simulating), the artifacts into
    // a staging folder beside it.
    std::vector<std::string> writes = {"timeseries.csv", "metrics.json", "scenario.yaml",
                                       "manifest.json"};
    writes.insert(writes.end(), options.extra_outputs.begin(), options.extra_outputs.end());
    folder_ = std::make_unique<RunFolderTransaction>(result_.out_dir,
                                                     options.what + " " + s.file, writes);
    csv = (fs::path(folder_->staging()) / "timeseries.csv").string();
  }
  if (!csv.empty() || options.table) {
    log_ = std::make_unique<TimeseriesLog>(csv, s.log_decimation, options.table);
  }
  session_ = std::make_unique<RunSession>(s, plan);
  if (log_) session_->AddObserver(log_.get());
  if (options.record) {
    recorder_ = std::make_unique<PhysicsRecorder>(options.record, session_->model(),
                                                  session_->data(), session_->scheduled_steps());
    session_->AddStepObserver(recorder_.get());
  }
}

ScenarioRun::~ScenarioRun() = default;

bool ScenarioRun::Step() {
  if (!stepping_) {
    stepping_ = true;
    loop_start_ = Clock::now();
  }
  const bool more = session_->Step();
  if (!more) loop_time_s_ = Seconds(loop_start_);
  return more;
}

RunResult ScenarioRun::Finish() {
  const RunSession& session = *session_;
  RunResult& result = result_;
  result.loop_time_s = !stepping_ ? 0.0
                       : session.status() == RunStatus::kRunning ? Seconds(loop_start_)
                                                                 : loop_time_s_;
  result.steps = session.steps();
  result.sim_time_s = session.sim_time();
  if (session.status() != RunStatus::kDone) {
    // Interrupted or ended early: nothing is published (an earlier set stays as it was), and
    // no metrics of a part of the run are reported as the run's. Diverged: the evidence.
    result.status = session.status() == RunStatus::kDiverged ? RunResult::Status::kDiverged
                                                             : RunResult::Status::kInterrupted;
    result.diagnostic = session.status() == RunStatus::kRunning
                            ? "ended at t = " + std::to_string(session.sim_time()) + " s of " +
                                  std::to_string(s_.duration) + " s, before the run was done"
                            : session.diagnostic();
    result.wall_time_s = Seconds(wall_start_);
    if (result.status == RunResult::Status::kDiverged) {
      // The evidence (metrics.json with status diverged), published or kept for the caller.
      result.metrics_document = MetricsDocument(s_, plan_, result, session.data());
    }
    if (result.status == RunResult::Status::kDiverged && folder_) {
      Publish(false);
    } else {
      result.out_dir.clear();
    }
    return result;
  }

  const DriveStage& drives = session.drives();
  result.metrics = session.metrics().Result(
      drives.dc_motor() ? std::optional<Vec6>(drives.current_peak()) : std::nullopt,
      drives.dc_motor() ? std::optional<Vec6>(drives.voltage_peak()) : std::nullopt);
  result.ranking = session.metrics().Ranking();
  result.failures = session.metrics().Failures();
  result.null_reasons = session.metrics().NullReasons();
  result.checks = CheckBounds(s_.expect, result.metrics, result.null_reasons);
  for (const CheckResult& c : result.checks) {  // docs/metrics.md: the failures name it
    if (!c.null_reason.empty()) {
      result.failures.push_back("expect " + c.bound.metric + " is null: " + c.null_reason);
    }
  }
  bool failed = !result.failures.empty();
  for (const CheckResult& c : result.checks) failed = failed || !c.pass;
  if (failed) result.status = RunResult::Status::kExpectFailed;
  for (const std::string& f : result.failures) {
    result.diagnostic += (result.diagnostic.empty() ? "" : "; ") + f;
  }
  result.wall_time_s = Seconds(wall_start_);
  result.metrics_document = MetricsDocument(s_, plan_, result, session.data());
  if (folder_) Publish(true);
  return result;
}

void ScenarioRun::Publish(bool completed) {
  const std::string& staging = folder_->staging();
  log_->Commit();
  WriteFileAtomic(staging + "/scenario.yaml", ResolvedYaml(s_));
  WriteFileAtomic(staging + "/metrics.json", result_.metrics_document);
  if (completed && options_.before_publish) options_.before_publish(staging);
  if (options_.before_commit) options_.before_commit(result_);
  folder_->Publish(RunManifestInfo(s_.name, s_.file, result_, staging));
}

nlohmann::json RunManifestInfo(const std::string& name, const std::string& file,
                               const RunResult& r, const std::string& staging) {
  return {{"kind", "run"},
          {"status", RunStatusName(r.status)},
          {"exit_code", r.ExitCode()},
          {"scenario", name},
          {"scenario_file", file},
          {"scenario_sha256", Sha256File(staging + "/scenario.yaml")},
          {"ftlab_version", Version()}};
}

RunResult RunScenario(const Scenario& s, const RunPlan& plan, const RunOptions& options) {
  ScenarioRun run(s, plan, options);
  if (!options.progress) {
    while (run.Step()) {
    }
    return run.Finish();
  }
  // A progress line (on a terminal only) for runs that take more than a second.
  const auto start = Clock::now();
  std::unique_ptr<Progress> progress;
  long steps = 0;
  while (run.Step()) {
    if (++steps % 1024 != 0) continue;
    if (!progress && Seconds(start) > 1.0) {
      progress = std::make_unique<Progress>("run " + s.name, run.session().scheduled_steps());
      progress->Tick(steps);
    } else if (progress) {
      progress->Tick(1024);
    }
  }
  progress.reset();
  return run.Finish();
}

}  // namespace ftlab
