// ftlab command line: thin CLI11 front end over the library. Exit codes: 0 success, 1 an expect:
// bound failed, 2 bad input or usage, 3 simulation diverged.
#include <CLI/CLI.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "common/allocator.h"
#include "ik/ik_json.h"
#include "ik/ik_solver.h"
#include "io/atomic_file.h"
#include "io/input_file.h"
#include "io/output_path.h"
#include "io/run_folder.h"
#include "metrics/baseline.h"
#include "orientation/orientation_json.h"
#include "orientation/rotation.h"
#include "scenario/scenario.h"
#include "model/arm_model.h"
#include "model/mujoco_errors.h"
#include "render/replay.h"
#include "render/renderer.h"
#include "render/video.h"
#include "sim/batch.h"
#include "study/study.h"
#include "common/interrupt.h"
#include "tune/tune.h"
#include "sim/runner.h"
#include "sim/law_watchdog.h"

namespace {

constexpr int kExitBadInput = 2;

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", x);
  return buf;
}

std::string BoundText(const ftlab::Bound& b) {
  std::string out;
  if (b.min) out += ">= " + Num(*b.min);
  if (b.max) out += std::string(out.empty() ? "" : ", ") + "<= " + Num(*b.max);
  return out;
}

std::string FormNames() {
  std::string s;
  for (const auto& n : ftlab::OrientationForm::AllNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// True if all of `text` is one finite number (into *x).
bool ToFiniteNumber(const std::string& text, double* x) {
  size_t used = 0;
  try {
    *x = std::stod(text, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == text.size() && std::isfinite(*x);
}

// An --orient value of `ik` (its values come as strings after the form name).
double ParseNumber(const std::string& text) {
  double x = 0.0;
  if (!ToFiniteNumber(text, &x)) {
    throw ftlab::InputError("--orient: '" + text + "' is not a finite number");
  }
  return x;
}

// Runs scripts/SCRIPT (or $ENV_OVERRIDE) on a folder with a Python that has matplotlib (Debian's).
int RunPlotScript(const char* script_name, const char* env_override, const std::string& run_dir) {
  const char* script_env = std::getenv(env_override);
  std::string script = script_env ? script_env : std::string(FTLAB_SOURCE_DIR) + "/scripts/" + script_name;
  std::string python = "/usr/bin/python3";
  if (access(python.c_str(), X_OK) != 0) python = ftlab::FindProgram("python3");
  if (python.empty()) {
    std::fprintf(stderr, "ftlab: plots need python3 with matplotlib (Debian: python3-matplotlib)\n");
    return 2;
  }
  // Spawned and waited for with the interrupt flag polled (std::system would hold SIGINT and
  // SIGTERM off until the plots are done): an interrupt stops the plotting within 20 ms.
  const char* args[] = {python.c_str(), script.c_str(), run_dir.c_str(), nullptr};
  pid_t pid = 0;
  if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, const_cast<char* const*>(args),
                  environ) != 0) {
    std::fprintf(stderr, "ftlab: cannot start %s: %s\n", python.c_str(), std::strerror(errno));
    return 2;
  }
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (ftlab::InterruptRequested()) {
      kill(pid, SIGTERM);
      waitpid(pid, &status, 0);
      throw ftlab::Interrupted("interrupted while plotting (no results written)");
    }
    usleep(20000);
  }
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok) std::fprintf(stderr, "ftlab: plotting failed: %s %s %s\n", python.c_str(), script.c_str(), run_dir.c_str());
  return ok ? 0 : 2;
}

// A command-line number checked as scenario keys are: finite, in range, written as a person
// would ("expected a whole number in [1, 4096], got 0"), not CLI11's 309-digit bounds.
CLI::Validator NumberIn(double lo, double hi, bool lo_open, bool integer) {
  std::string range = integer ? "a whole number" : "a finite number";
  if (std::isfinite(hi)) {
    range += std::string(" in ") + (lo_open ? "(" : "[") + Num(lo) + ", " + Num(hi) + "]";
  } else if (!std::isfinite(lo)) {
    // any finite number
  } else {
    range += (lo_open ? " > " : " >= ") + Num(lo);
  }
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double x = 0.0;
        const bool ok = ToFiniteNumber(text, &x) && (lo_open ? x > lo : x >= lo) && x <= hi &&
                        (!integer || x == std::floor(x));
        return ok ? std::string() : "expected " + range + ", got '" + text + "'";
      },
      range);
}
const CLI::Validator kPositive = NumberIn(0, INFINITY, true, false);
const CLI::Validator kFinite = NumberIn(-INFINITY, INFINITY, false, false);
const CLI::Validator kJobs = NumberIn(1, 4096, false, true);
const CLI::Validator kPixels = NumberIn(1, 16384, false, true);

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// `ftlab check`'s outcomes as JUnit XML: one test case per scenario, a failure naming every
// failed bound, failure that is no bound, and baseline difference.
std::string JunitXml(const std::vector<ftlab::CheckOutcome>& outcomes,
                     const std::vector<std::vector<ftlab::BaselineDiff>>& diffs,
                     const std::vector<std::string>& notes) {
  int failures = 0;
  for (const auto& o : outcomes) failures += o.exit_code != 0;
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n";
  x += "  <testsuite name=\"ftlab check\" tests=\"" + std::to_string(outcomes.size()) +
       "\" failures=\"" + std::to_string(failures) + "\">\n";
  for (size_t i = 0; i < outcomes.size(); ++i) {
    const auto& o = outcomes[i];
    x += "    <testcase classname=\"ftlab.check\" name=\"" + XmlEscape(o.file) + "\"";
    if (o.exit_code == 0) {
      x += "/>\n";
      continue;
    }
    std::string text;
    for (const auto& c : o.checks) {
      if (!c.pass) {
        text += "expect " + c.bound.metric + ": " + (c.value ? Num(*c.value) : "null") + ", bound " +
                BoundText(c.bound) + "\n";
      }
    }
    if (!o.message.empty()) text += o.message + "\n";
    if (!notes[i].empty()) text += notes[i] + "\n";
    for (const auto& d : diffs[i]) {
      text += "  " + d.metric + ": baseline " + d.baseline + ", now " + d.now + " (" + d.change + ")\n";
    }
    const std::string first = text.substr(0, text.find('\n'));
    x += ">\n      <failure message=\"" + XmlEscape(first) + "\" type=\"exit " +
         std::to_string(o.exit_code) + "\">" + XmlEscape(text) + "</failure>\n    </testcase>\n";
  }
  x += "  </testsuite>\n</testsuites>\n";
  return x;
}

// A command's failure as one line on stderr and its exit code: 128 + signal when interrupted,
// 2 for bad input (files, scenarios, models, orientations, outputs, a folder that cannot be
// made, a request for more memory than there is), 2 with "internal error" for anything else.
int ReportFailure(const std::exception_ptr& failure) {
  try {
    std::rethrow_exception(failure);
  } catch (const ftlab::Interrupted& e) {
    std::fprintf(stderr, "ftlab: %s\n", e.what());
    return 128 + ftlab::InterruptSignal();
  } catch (const ftlab::InputError& e) {
    std::fprintf(stderr, "ftlab: %s\n", e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    std::fprintf(stderr, "ftlab: %s\n", e.what());  // a path the user named: their input
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "ftlab: out of memory (the input asks for more than this machine has)\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ftlab: internal error: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "ftlab: internal error: an exception that is no std::exception\n");
  }
  return kExitBadInput;
}

// What was printed has reached stdout and stderr, or IoError (exit 2): called before a result
// set is published, so a full disk or a closed pipe never publishes a set the user was not told of.
void CheckStandardStreams() {
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    throw ftlab::IoError(std::string("stdout: write failed: ") + std::strerror(errno) +
                         " (nothing published)");
  }
  if (std::fflush(stderr) != 0 || std::ferror(stderr)) {
    throw ftlab::IoError(std::string("stderr: write failed: ") + std::strerror(errno) +
                         " (nothing published)");
  }
}

void PrintSummary(const ftlab::Scenario& s, const ftlab::RunResult& r) {
  std::printf("%s: %.3f s simulated in %ld steps, %.2f s wall (%.0fx realtime)\n", s.name.c_str(),
              r.sim_time_s, r.steps, r.wall_time_s, r.sim_time_s / std::max(r.wall_time_s, 1e-9));
  if (r.status == ftlab::RunResult::Status::kInterrupted) return;
  if (r.status == ftlab::RunResult::Status::kDiverged) {
    std::printf("DIVERGED: %s\n", r.diagnostic.c_str());
    return;
  }
  // Only the scalar metrics that apply; times at the controller-sample resolution they have.
  const int time_digits =
      std::max(0, static_cast<int>(std::ceil(-std::log10(s.controller_period) - 1e-9)));
  int not_applying = 0;
  for (const auto& [name, value] : r.metrics.items()) {
    if (value.is_null()) {
      ++not_applying;
    } else if (value.is_number()) {
      const bool time = name.size() > 2 && name.compare(name.size() - 2, 2, "_s") == 0;
      if (time) {
        std::printf("  %-34s %.*f\n", name.c_str(), time_digits, value.get<double>());
      } else {
        std::printf("  %-34s %.6g\n", name.c_str(), value.get<double>());
      }
    }
  }
  std::printf("  (%d metrics do not apply to this run; per-phase and per-joint values are in "
              "metrics.json)\n",
              not_applying);
  for (const auto& c : r.checks) {
    const std::string value = c.value ? Num(*c.value) : "null";
    std::printf("  expect %-32s %-14s %-24s %s\n", c.bound.metric.c_str(), value.c_str(),
                BoundText(c.bound).c_str(), c.pass ? "pass" : "FAIL");
  }
  for (const auto& f : r.failures) std::printf("FAILED: %s\n", f.c_str());
}

// ftlab run's report of a finished (or stopped) run: the summary, the rendering, where the
// results are or why there are none, the failed bounds; then the streams are checked
// (CheckStandardStreams), so it is called before the set is published.
void PrintRunReport(const ftlab::Scenario& s, const std::string& scenario_path,
                    const std::string& rendered, const ftlab::RunResult& r) {
  PrintSummary(s, r);
  if (!rendered.empty()) std::printf("%s\n", rendered.c_str());
  if (r.status == ftlab::RunResult::Status::kInterrupted) {
    std::fprintf(stderr, "ftlab: %s: %s (no results written)\n", scenario_path.c_str(),
                 r.diagnostic.c_str());
  } else if (r.status == ftlab::RunResult::Status::kDiverged) {
    std::fprintf(stderr, "ftlab: %s: simulation diverged: %s (evidence: %s/{timeseries.csv "
                         "up to the fault, metrics.json with status diverged})\n",
                 scenario_path.c_str(), r.diagnostic.c_str(), r.out_dir.c_str());
  } else {
    std::printf("results: %s/{timeseries.csv,metrics.json,scenario.yaml,manifest.json}\n",
                r.out_dir.c_str());
    for (const auto& c : r.checks) {
      if (!c.pass) {
        std::fprintf(stderr, "ftlab: %s: expect %s failed: value %s, bound %s\n",
                     c.bound.where.c_str(), c.bound.metric.c_str(),
                     c.value ? Num(*c.value).c_str() : "null (does not apply)",
                     BoundText(c.bound).c_str());
      }
    }
  }
  CheckStandardStreams();
}

// Waits for child `pid`; a signal to this process alone is passed on, and a child that has not
// ended 3 s later (its watchdog stops a hung law within 1 s) is killed. Its wait status.
int WaitPassingSignals(pid_t pid) {
  int status = 0, waited_ms = 0, signalled_at = -1;
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) return status;
    if (done < 0 && errno != EINTR) throw ftlab::IoError(std::string("waitpid: ") + std::strerror(errno));
    if (ftlab::InterruptRequested() && signalled_at < 0) {
      kill(pid, ftlab::InterruptSignal());
      signalled_at = waited_ms;
    } else if (signalled_at >= 0 && waited_ms - signalled_at > 3000) {
      kill(pid, SIGKILL);
    }
    usleep(20000);
    waited_ms += 20;
  }
}

// `run` (which publishes into out_dir and returns the exit code) in a child process: a crash
// there (SIGSEGV, SIGBUS, abort, a library's own exit) is one line here, exit 3, its staging
// removed and nothing published. The child's code comes through a pipe, so a process that ends
// otherwise is told apart from a run that failed its bounds.
int RunInOwnProcess(const std::string& scenario_path, const std::string& library,
                    const std::string& out_dir, const std::function<int()>& run) {
  std::fflush(nullptr);
  int code_pipe[2];
  if (pipe2(code_pipe, O_CLOEXEC) != 0) {
    throw ftlab::IoError(std::string("cannot start the run's process: ") + std::strerror(errno));
  }
  const pid_t pid = fork();
  if (pid < 0) throw ftlab::IoError(std::string("cannot start the run's process: ") + std::strerror(errno));
  if (pid == 0) {
    close(code_pipe[0]);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    const int fd = code_pipe[1];
    auto send = [fd](int code) {
      const unsigned char sent = static_cast<unsigned char>(code);
      (void)!write(fd, &sent, 1);
    };
    // The watchdog's stop (a hung law) is a result too: its line, and its code to the parent.
    ftlab::SetLawWatchdogReport([send](const std::string& line, int code) {
      const std::string out = "ftlab: " + line + "\n";
      (void)!write(2, out.data(), out.size());
      send(code);
    });
    int code = 0;
    try {
      code = run();
    } catch (...) {
      code = ReportFailure(std::current_exception());
    }
    std::fflush(nullptr);
    send(code);
    _exit(code);
  }
  close(code_pipe[1]);
  const int status = WaitPassingSignals(pid);
  unsigned char sent = 0;
  const bool said = read(code_pipe[0], &sent, 1) == 1;
  close(code_pipe[0]);
  if (said && WIFEXITED(status) && WEXITSTATUS(status) == sent) return sent;
  ftlab::RemoveStagingOf(out_dir, pid);
  if (WIFSIGNALED(status) && ftlab::InterruptRequested()) {
    std::fprintf(stderr, "ftlab: %s: interrupted (nothing published)\n", scenario_path.c_str());
    return 128 + ftlab::InterruptSignal();
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    std::fprintf(stderr, "ftlab: %s: the run crashed: signal %d (%s) in its own process, with law "
                         "library '%s' loaded; nothing published\n",
                 scenario_path.c_str(), sig, strsignal(sig), library.c_str());
  } else {
    std::fprintf(stderr, "ftlab: %s: the run crashed: its process ended (exit %d) without a "
                         "result, with law library '%s' loaded; nothing published\n",
                 scenario_path.c_str(), WEXITSTATUS(status), library.c_str());
  }
  return 3;
}

}  // namespace

// The command line: its options (CLI11 writes into the members) and one function per command.
struct Cli {
  CLI::App app{"ftlab: robot force-torque testbed on MuJoCo"};
  std::string scenario_path, out_dir;
  std::vector<std::string> sets;
  bool video = false, frames = false, plots = false;
  std::string render_dir, render_camera;
  double render_fps = 0, render_slowmo = 0;
  int render_w = 0, render_h = 0;
  bool no_msaa = false;
  std::string render_out;
  std::vector<std::string> validate_paths;
  std::string from_form, to_form;
  bool degrees = false, extrinsic = false;
  std::vector<double> orient_values;
  std::string ik_model, ik_site, ik_mode = "analytic", ik_residual;
  std::vector<double> ik_pos, ik_seed;
  std::vector<std::string> ik_orient;
  double ik_budget_ms = 50.0;
  std::vector<std::string> check_paths;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string baseline_dir, junit_path;
  bool update_baseline = false;
  std::string sweep_path;
  std::vector<std::string> vary;
  std::string shard_spec, merge_dir;
  std::string tune_path, tune_loop = "force", tune_out;
  std::vector<std::string> tune_keys, tune_gains, tune_plants;
  double tune_span = 16.0;
  bool tune_truth = false;
  std::vector<std::string> set_files;
  std::string study_path;
  bool no_figures = false;
  CLI::App *run, *render, *validate, *orient, *ik, *check, *sweep, *tune, *study;

  Cli() {
    app.require_subcommand(1);
    app.set_version_flag("--version", "ftlab 0.1.0");

    run = app.add_subcommand("run", "Simulate a scenario headlessly and write its results");
    run->add_option("scenario", scenario_path, "Scenario YAML file")->required();
    run->add_option("--out", out_dir,
                    "Output folder, replaced by this run (default: a new OUTPUTS_DIR/<timestamp>/, "
                    "OUTPUTS_DIR = outputs.dir, runs/<name>, with a 'latest' link)");
    run->add_option("--set", sets, "Override a scenario value: key.path=value (repeatable)");
    run->add_flag("--video", video, "Also write video.mp4 (render: settings of the scenario)");
    run->add_flag("--frames", frames, "Also write PNG frames to frames/");
    run->add_flag("--plots", plots, "Also write PNG plots to plots/ (scripts/plot_run.py)");

    render = app.add_subcommand("render", "Re-render a finished run from its saved states");
    render->add_option("run_dir", render_dir, "Run folder (with scenario.yaml, timeseries.csv)")->required();
    render->add_option("--camera", render_camera, "A camera preset (side, oblique, path, cell, free, track) or an MJCF camera (default: the scenario's)");
    render->add_option("--fps", render_fps, "Frames per second (at most 1000, as render.fps)")
        ->check(NumberIn(0, 1000, true, false));
    render->add_option("--slowmo", render_slowmo, "Slow-motion factor (at most 1e4, as render.slow_motion)")
        ->check(NumberIn(0, 1e4, true, false));
    render->add_option("--width", render_w, "Width (pixels)")->check(kPixels);
    render->add_option("--height", render_h, "Height (pixels)")->check(kPixels);
    render->add_flag("--no-msaa", no_msaa, "Disable 4x multisampling");
    render->add_flag("--frames", frames, "Write PNG frames instead of video.mp4");
    render->add_option("--out", render_out,
                       "Write the video (a .mp4 file) or the frames (a folder) there instead of "
                       "into the run folder, which is then only read");

    validate = app.add_subcommand("validate", "Check scenarios (and their models) without running");
    validate->add_option("scenarios", validate_paths, "Scenario YAML files")->required();
    validate->add_option("--set", sets, "Override a scenario value: key.path=value (repeatable)");

    orient = app.add_subcommand("orient", "Print a rotation in every orientation form (JSON)");
    orient->add_option("--from", from_form, "Form of VALUES: " + FormNames())->required();
    orient->add_option("--to", to_form, "Print only this form");
    orient->add_flag("--deg", degrees, "Angles in degrees (input and output)");
    orient->add_flag("--extrinsic", extrinsic, "euler-/cardan- sequences about fixed axes");
    orient->add_option("values", orient_values, "The rotation's values in --from form")
        ->required()
        ->check(kFinite);

    ik = app.add_subcommand("ik", "Solve inverse kinematics for a TCP pose (JSON)");
    ik->add_option("--model", ik_model, "MJCF file")->required();
    ik->add_option("--site", ik_site, "TCP site name")->required();
    ik->add_option("--pos", ik_pos, "Target position X Y Z in the base frame (m)")
        ->expected(3)->required()
        ->check(kFinite);
    ik->add_option("--orient", ik_orient, "FORM VALUES...: target orientation (" + FormNames() + ")")
        ->expected(2, 10)->required()->allow_extra_args(false)->type_name("FORM V1 [V2..V9]");
    ik->add_flag("--deg", degrees, "Angles (orientation and --seed) in degrees");
    ik->add_flag("--extrinsic", extrinsic, "euler-/cardan- sequences about fixed axes");
    ik->add_option("--seed", ik_seed, "Initial joint positions q1..q6")->expected(6)->check(kFinite);
    ik->add_option("--mode", ik_mode, "jacobian-free | analytic")
        ->check(CLI::IsMember({"jacobian-free", "analytic"}));
    ik->add_option("--residual", ik_residual,
                   "oa | axis-angle | rpy | rotvec (default: follows the --orient form)")
        ->check(CLI::IsMember({"oa", "axis-angle", "rpy", "rotvec"}));
    ik->add_option("--budget-ms", ik_budget_ms, "Time budget for restarts (ms)")
        ->check(kPositive);

    check = app.add_subcommand("check", "Run scenarios and check their expect: bounds (regression)");
    check->add_option("scenarios", check_paths, "Scenario files or folders (default: scenarios/)");
    check->add_option("--set", sets, "Override a value in every scenario: key.path=value");
    check->add_option("--jobs", jobs, "Parallel runs (default: cores)")->check(kJobs);
    check->add_option("--baseline", baseline_dir,
                      "Also compare every metric with DIR/<scenario>.json (per-metric tolerances)");
    check->add_flag("--update-baseline", update_baseline,
                    "Rewrite the --baseline files from this run (keeping their tolerances)");
    check->add_option("--junit", junit_path, "Write a JUnit XML report to FILE");

    sweep = app.add_subcommand("sweep", "Run variants of a scenario and tabulate their metrics");
    sweep->add_option("scenario", sweep_path, "Scenario YAML file (not with --merge)");
    sweep->add_option("--vary", vary, "KEY.PATH=V1,V2,... (repeatable: the Cartesian product)");
    sweep->add_option("--shard", shard_spec,
                      "K/N: run only the K-th of N disjoint slices and write DIR/part-K-of-N.json");
    sweep->add_option("--merge", merge_dir,
                      "Join DIR/part-*-of-N.json into DIR/sweep.csv (no runs)");
    sweep->add_option("--set", sets, "Override a value in every variant: key.path=value");
    sweep->add_option("--out", out_dir, "Output folder (default: runs/<name>_sweep)");
    sweep->add_option("--jobs", jobs, "Parallel runs (default: cores)")->check(kJobs);

    study = app.add_subcommand(
        "study", "Run a study file: its operations' variants, study.csv, report.md, figures/");
    study->add_option("study", study_path, "Study YAML file (studies/*.yaml)")->required();
    study->add_option("--shard", shard_spec,
                      "K/N: run only the K-th of N slices of every operation; writes "
                      "DIR/parts/<operation>/part-K-of-N.json");
    study->add_option("--merge", merge_dir,
                      "Join DIR/parts/*/part-*-of-N.json into DIR's study.csv, report.md, figures/ "
                      "(no runs)");
    study->add_option("--out", out_dir, "Output folder (default: runs/<name>_study)");
    study->add_option("--jobs", jobs, "Parallel runs (default: cores)")->check(kJobs);
    study->add_flag("--no-figures", no_figures, "Skip figures/ (no Python needed)");

    tune = app.add_subcommand(
        "tune", "Search a loop's gain for no overshoot and fastest settling; write a scenario fragment");
    tune->add_option("scenario", tune_path, "Scenario YAML file")->required();
    tune->add_option("--loop", tune_loop, "position | force | torque (required: which loop to tune)")
        ->required()
        ->check(CLI::IsMember({"position", "force", "torque"}));
    tune->add_option("--set", sets, "Override a value in every candidate: key.path=value");
    tune->add_option("--key", tune_keys,
                     "Tune this scenario key instead of the loop's gain (repeatable: one gain "
                     "set to all; e.g. phases.0.law.params.force_ki)");
    tune->add_option("--gain", tune_gains,
                     "KEY[,KEY2...]: one gain of several tuned at once (repeatable; coordinate "
                     "descent, the others held; not with --key)");
    tune->add_option("--plant", tune_plants,
                     "KEY=V[;KEY=V...]: also score every candidate on this plant (repeatable); "
                     "the cost is the worst plant's");
    tune->add_option("--jobs", jobs, "Parallel runs (default: cores)")->check(kJobs);
    tune->add_flag("--truth", tune_truth,
                   "Judge the criteria on the ground-truth contact wrench (contact_* metrics) "
                   "instead of the regulated feedback");
    tune->add_option("--span", tune_span, "Search [v/SPAN, v*SPAN] around the scenario's gain")
        ->check(NumberIn(1.0, 1e6, false, false));
    tune->add_option("--out", tune_out, "Fragment file (default: runs/<name>_tune/<loop>_gains.yaml)");

    for (auto* sub : {run, validate, check, sweep, tune}) {
      sub->add_option("--set-file", set_files,
                      "Overrides from a scenario fragment (key.path: value per line, as tune writes; "
                      "--set wins)");
    }

  }

  int TuneCommand() {
    ftlab::TuneOptions o;
    o.loop = ftlab::ParseTuneLoop(tune_loop);
    o.sets = sets;
    o.keys = tune_keys;
    o.jobs = jobs;
    o.span = tune_span;
    o.truth = tune_truth;
    o.progress = isatty(fileno(stderr));
    auto split = [](const std::string& text, char sep) {
      std::vector<std::string> out;
      for (size_t a = 0, b; a <= text.size(); a = b + 1) {
        b = std::min(text.find(sep, a), text.size());
        if (b > a) out.push_back(text.substr(a, b - a));
      }
      return out;
    };
    for (const auto& p : tune_plants) {
      o.plants.push_back(split(p, ';'));
      if (o.plants.back().empty()) throw ftlab::ScenarioError("tune --plant '" + p + "': expected KEY=V[;KEY=V...]");
      for (const auto& x : o.plants.back()) {
        if (x.find('=') == std::string::npos) {
          throw ftlab::ScenarioError("tune --plant '" + p + "': '" + x + "' is no KEY=VALUE");
        }
        ftlab::LoadScenario(tune_path, {x});  // a bad plant key is one line before any run
      }
    }
    const ftlab::Scenario base = ftlab::LoadScenario(tune_path, sets);  // fail early
    const std::string out = tune_out.empty()
                                ? "runs/" + base.name + "_tune/" + tune_loop + "_gains.yaml"
                                : tune_out;
    ftlab::ClaimOutputFile(out, ftlab::MadeFile::kTuneFragment, "tune --out");  // before any run
    if (!tune_gains.empty()) {
      if (!tune_keys.empty()) throw ftlab::ScenarioError("tune: give --key or --gain, not both");
      std::vector<std::vector<std::string>> groups;
      for (const auto& g : tune_gains) groups.push_back(split(g, ','));
      const auto results = ftlab::TuneGains(tune_path, o, groups);
      for (const auto& r : results) {
        std::printf("gain %s:\n%s", r.keys.front().c_str(), ftlab::TuneSummary(r).c_str());
      }
      std::printf("results: %s (apply with --set-file %s)\n", out.c_str(), out.c_str());
      CheckStandardStreams();
      ftlab::ClaimOutputFile(out, ftlab::MadeFile::kTuneFragment, "tune --out");  // again
      ftlab::WriteFileAtomic(out, ftlab::TuneGainsFragment(tune_path, o, results));
      return 0;
    }
    const ftlab::TuneResult r = ftlab::Tune(tune_path, o);
    const std::string fragment = ftlab::TuneFragment(tune_path, o, r);
    std::printf("%s", ftlab::TuneSummary(r).c_str());
    std::printf("%zu runs; keys: ", r.history.size() + 1);
    for (const auto& k : r.keys) std::printf("%s ", k.c_str());
    std::printf("\nresults: %s (apply with --set-file %s)\n", out.c_str(), out.c_str());
    CheckStandardStreams();
    ftlab::ClaimOutputFile(out, ftlab::MadeFile::kTuneFragment, "tune --out");  // again
    ftlab::WriteFileAtomic(out, fragment);
    return 0;
  }

  int RunCommand() {
    ftlab::Scenario s = ftlab::LoadScenario(scenario_path, sets);
    const ftlab::RunPlan plan = ftlab::PlanScenario(s);
    if (video || frames) {  // before simulating, not after
      ftlab::CheckFfmpeg();
      ftlab::CheckRenderSpec(plan.arm.model(), s.render, video);
    }
    ftlab::RunOptions options;
    // Without --out: a new folder per run, runs/<name>/<timestamp>/, and runs/<name>/latest
    // pointing at it; a re-run never replaces an earlier result unless --out says so.
    const bool history = out_dir.empty();
    if (history) ftlab::CheckLatest(s.out_dir);  // a user's own 'latest' is refused, not replaced
    options.out_dir = history ? ftlab::ReserveTimestampedFolder(s.out_dir) : out_dir;
    options.what = "ftlab run";
    options.progress = true;  // on a terminal, for runs longer than a second
    // Video, frames and plots are artifacts of the same set: made in the staging folder and
    // published with the run's files.
    int plot_code = 0;
    std::string rendered;
    if (video || frames || plots) {
      options.before_publish = [&](const std::string& staging) {
        if (video || frames) {
          ftlab::RenderOutputs ro;
          if (video) ro.video_path = staging + "/video.mp4";
          if (frames) ro.frames_dir = staging + "/frames";
          const auto st = ftlab::RenderRun(staging, s.render, ro);
          rendered = "rendered " + std::to_string(st.frames) + " frames (" +
                     Num(st.frames / std::max(st.total_s, 1e-9)) + " fps end to end)" +
                     (video ? ": video.mp4" : "") + (frames ? " frames/" : "");
        }
        if (plots) plot_code = RunPlotScript("plot_run.py", "FTLAB_PLOT_SCRIPT", staging);
        if (plot_code != 0) throw ftlab::IoError("plotting failed: no results published");
      };
    }
    if (video) options.extra_outputs.push_back("video.mp4");
    if (frames) options.extra_outputs.push_back("frames");
    if (plots) options.extra_outputs.push_back("plots");
    // The report goes out before the set is published: a failed write to stdout publishes
    // nothing (the earlier set stays).
    bool reported = false;
    options.before_commit = [&](const ftlab::RunResult& r) {
      reported = true;
      PrintRunReport(s, scenario_path, rendered, r);
    };
    auto run = [&] {
      const ftlab::RunResult r = ftlab::RunScenario(s, plan, options);
      if (history && !r.out_dir.empty()) ftlab::PointLatest(s.out_dir, r.out_dir);
      if (!reported) PrintRunReport(s, scenario_path, rendered, r);
      return r.ExitCode();
    };
    // A law from a library is code ftlab does not own: the run goes on in a child process.
    const std::string library = ftlab::LawLibraryOf(s);
    return library.empty() ? run() : RunInOwnProcess(scenario_path, library, options.out_dir, run);
  }

  int OrientCommand() {
    const ftlab::OrientationForm f = ftlab::OrientationForm::Parse(from_form, extrinsic);
    if (!to_form.empty()) ftlab::OrientationForm::Parse(to_form, extrinsic);  // check the name
    const ftlab::Mat3 R = ftlab::FormToMatrix(f, orient_values, degrees);
    std::printf("%s\n", ftlab::OrientationReport(R, degrees, extrinsic, to_form).dump(2).c_str());
    return 0;
  }

  int IkCommand() {
    ftlab::ArmNames names;
    names.mjcf = ik_model;
    names.tcp_site = ik_site;
    const ftlab::ArmModel arm = ftlab::ArmModel::Load(names);
    const ftlab::OrientationForm f = ftlab::OrientationForm::Parse(ik_orient[0], extrinsic);
    std::vector<double> values;
    for (size_t i = 1; i < ik_orient.size(); ++i) values.push_back(ParseNumber(ik_orient[i]));
    ftlab::IkTarget target;
    target.p_BT = ftlab::Vec3(ik_pos[0], ik_pos[1], ik_pos[2]);
    target.R_BT = ftlab::FormToMatrix(f, values, degrees);
    ftlab::IkOptions options;
    options.derivatives = ftlab::ParseIkDerivatives(ik_mode);
    options.form = ik_residual.empty() ? ftlab::DefaultIkResidualForm(f)
                                       : ftlab::ParseIkResidualForm(ik_residual);
    options.time_budget_s = ik_budget_ms * 1e-3;
    ftlab::Vec6 seed;
    for (size_t i = 0; i < ik_seed.size(); ++i) seed[i] = ik_seed[i] * (degrees ? M_PI / 180 : 1);
    ftlab::IkSolver solver(arm);
    const ftlab::IkResult r = solver.Solve(target, ik_seed.empty() ? nullptr : &seed, options);
    std::printf("%s\n", ftlab::IkResultJson(r, arm, options).dump(2).c_str());
    std::fflush(stdout);
    if (!r.converged) std::fprintf(stderr, "ftlab: ik: %s\n", r.message.c_str());
    return r.converged ? 0 : 1;
  }

  int RenderCommand() {
    ftlab::RenderOverrides o;
    o.camera = render_camera;
    o.fps = render_fps;
    o.slow_motion = render_slowmo;
    o.width = render_w;
    o.height = render_h;
    o.no_msaa = no_msaa;
    std::string written;
    ftlab::RenderRunFolder(render_dir, o, frames, render_out, &written,
                           [](const ftlab::RenderStats& st, const std::string& target) {
                             std::printf("rendered %ld frames to %s (%.0f fps end to end)\n",
                                         st.frames, target.c_str(),
                                         st.frames / std::max(st.total_s, 1e-9));
                             CheckStandardStreams();  // before the video replaces the old one
                           });
    return 0;
  }

  int CheckCommand() {
    // Without arguments: scenarios/ here, else the shipped scenarios of this build's source.
    std::string default_dir = "scenarios";
    if (check_paths.empty() && !std::filesystem::is_directory(default_dir)) {
      default_dir = std::string(FTLAB_SOURCE_DIR) + "/scenarios";
      if (!std::filesystem::is_directory(default_dir)) {
        std::fprintf(stderr, "ftlab: check: no scenarios/ folder here and none at %s; pass "
                             "scenario files or folders: ftlab check SCENARIO|DIR...\n",
                     default_dir.c_str());
        return kExitBadInput;
      }
    }
    const auto files = ftlab::CollectScenarios(check_paths, default_dir);
    if (files.empty()) {
      throw ftlab::ScenarioError("check: no scenario files (*.yaml) in " +
                                 (check_paths.empty() ? default_dir : check_paths[0]) +
                                 ": nothing to check");
    }
    if (update_baseline && baseline_dir.empty()) {
      throw ftlab::ScenarioError("check: --update-baseline needs --baseline DIR");
    }
    if (!junit_path.empty()) ftlab::ClaimOutputFile(junit_path, ftlab::MadeFile::kJunit, "check --junit");
    ftlab::Progress progress("check", static_cast<long>(files.size()));
    auto outcomes = ftlab::RunChecks(files, sets, jobs, &progress);
    progress.Done();
    if (ftlab::InterruptRequested()) throw ftlab::Interrupted("check interrupted");
    int worst = 0;
    std::printf("%-34s %-34s %-14s %-24s %s\n", "scenario", "metric", "value", "bound", "result");
    for (const auto& o : outcomes) {
      for (const auto& c : o.checks) {
        std::printf("%-34s %-34s %-14s %-24s %s\n", o.file.c_str(), c.bound.metric.c_str(),
                    c.value ? Num(*c.value).c_str() : "null", BoundText(c.bound).c_str(),
                    c.pass ? "pass" : "FAIL");
      }
      if (!o.message.empty()) std::printf("%-34s %s\n", o.file.c_str(), o.message.c_str());
      worst = std::max(worst, o.exit_code);
    }
    // Baselines: every metric against the stored run, within the tolerances stored with it.
    std::vector<std::vector<ftlab::BaselineDiff>> diffs(outcomes.size());
    // One baseline file per scenario name: two scenarios of one name would share it.
    for (size_t i = 0; i < outcomes.size() && !baseline_dir.empty(); ++i) {
      for (size_t j = 0; j < i; ++j) {
        if (!outcomes[i].scenario.empty() && outcomes[i].scenario == outcomes[j].scenario) {
          throw ftlab::ScenarioError("check --baseline: " + outcomes[j].file + " and " +
                                     outcomes[i].file + " are both named '" + outcomes[i].scenario +
                                     "' and would share " + baseline_dir + "/" + outcomes[i].scenario +
                                     ".json; give one of them another name");
        }
      }
    }
    std::vector<std::string> baseline_notes(outcomes.size());
    for (size_t i = 0; i < outcomes.size() && !baseline_dir.empty(); ++i) {
      auto& o = outcomes[i];
      if (o.scenario.empty() || o.metrics.is_null()) continue;  // did not run: already failed
      const std::string file = baseline_dir + "/" + o.scenario + ".json";
      nlohmann::json previous;
      if (std::filesystem::exists(file)) {
        try {
          previous = nlohmann::json::parse(ftlab::ReadInputFile(file, 64 * ftlab::kMiB, "baseline"));
        } catch (const nlohmann::json::exception& e) {
          throw ftlab::IoError(file + ": not a baseline (JSON): " + e.what());
        }
        if (const std::string bad = ftlab::CheckBaseline(previous, o.scenario); !bad.empty()) {
          throw ftlab::IoError(file + ": " + bad);
        }
      }
      if (update_baseline) {
        ftlab::ClaimOutputFile(file, ftlab::MadeFile::kBaseline, "check --update-baseline");
        ftlab::WriteFileAtomic(file, ftlab::MakeBaseline(o.scenario, o.file, o.metrics, previous).dump(2) + "\n");
        baseline_notes[i] = "baseline written: " + file;
        continue;
      }
      if (previous.is_null()) {
        baseline_notes[i] = "no baseline " + file + " (write it with --update-baseline)";
        o.exit_code = std::max(o.exit_code, 1);
        continue;
      }
      diffs[i] = ftlab::CompareWithBaseline(previous, o.metrics);
      if (!diffs[i].empty()) {
        o.exit_code = std::max(o.exit_code, 1);
        baseline_notes[i] = std::to_string(diffs[i].size()) + " metrics differ from " + file;
      }
    }
    for (size_t i = 0; i < outcomes.size(); ++i) {
      if (baseline_notes[i].empty()) continue;
      std::printf("%-34s %s\n", outcomes[i].file.c_str(), baseline_notes[i].c_str());
      if (diffs[i].empty()) continue;
      std::printf("  %-44s %-14s %-14s %s\n", "metric", "baseline", "now", "change");
      for (const auto& d : diffs[i]) {
        std::printf("  %-44s %-14s %-14s %s\n", d.metric.c_str(), d.baseline.c_str(),
                    d.now.c_str(), d.change.c_str());
      }
    }
    worst = 0;
    for (const auto& o : outcomes) worst = std::max(worst, o.exit_code);
    int failed = 0;
    for (const auto& o : outcomes) failed += o.exit_code != 0;
    std::printf("%zu scenarios: %zu passed, %d failed\n", outcomes.size(),
                outcomes.size() - failed, failed);
    if (!junit_path.empty()) {
      CheckStandardStreams();
      ftlab::ClaimOutputFile(junit_path, ftlab::MadeFile::kJunit, "check --junit");  // again
      ftlab::WriteFileAtomic(junit_path, JunitXml(outcomes, diffs, baseline_notes));
    }
    return worst;
  }

  int SweepCommand() {
    auto print_rows = [](const std::vector<ftlab::SweepAxis>& axes,
                         const std::vector<ftlab::SweepRow>& rows) {
      int worst = 0;
      for (const auto& r : rows) {
        std::string label;
        for (size_t k = 0; k < axes.size(); ++k) label += axes[k].key + "=" + r.values[k] + " ";
        std::printf("%-50s exit %d %s\n", label.c_str(), r.exit_code, r.message.c_str());
        worst = std::max(worst, r.exit_code == 2 ? 2 : 0);
      }
      return worst;
    };
    if (!merge_dir.empty()) {
      if (!sweep_path.empty() || !vary.empty() || !shard_spec.empty()) {
        throw ftlab::ScenarioError("sweep --merge DIR takes no scenario, --vary or --shard");
      }
      ftlab::ClaimOutputFolder(merge_dir, {"sweep.csv", "manifest.json"}, "sweep --merge");
      const ftlab::FolderLock lock(merge_dir, "ftlab sweep --merge");
      ftlab::CheckManifest(merge_dir);
      const ftlab::SweepTable t = ftlab::MergeSweepParts(merge_dir);
      const int worst = print_rows(t.axes, t.rows);
      std::printf("results: %s/sweep.csv (%zu variants, merged)\n", merge_dir.c_str(), t.rows.size());
      CheckStandardStreams();
      ftlab::WriteFileAtomic(merge_dir + "/sweep.csv", ftlab::SweepCsv(t.axes, t.rows));
      ftlab::UpdateManifest(merge_dir, {"sweep.csv"},
                            {{"kind", "sweep"}, {"status", "merged"}, {"scenario", t.scenario}});
      return worst;
    }
    if (sweep_path.empty()) throw ftlab::ScenarioError("sweep: a scenario file is required (or --merge DIR)");
    if (vary.empty()) throw ftlab::ScenarioError("sweep: at least one --vary KEY=V1,V2,... is required");
    std::vector<ftlab::SweepAxis> axes;
    for (const auto& v : vary) axes.push_back(ftlab::ParseSweepAxis(v));
    const ftlab::Shard shard = shard_spec.empty() ? ftlab::Shard{} : ftlab::ParseShard(shard_spec);
    const ftlab::Scenario base = ftlab::LoadScenario(sweep_path, sets);  // fail early on bad input
    const std::string dir = out_dir.empty() ? "runs/" + base.name + "_sweep" : out_dir;
    const size_t total = ftlab::SweepSize(axes);
    const long mine = static_cast<long>(
        total > static_cast<size_t>(shard.k - 1) ? (total - shard.k + shard.n) / shard.n : 0);
    // An unsharded sweep holds its folder; the shards of one sweep share theirs (each writes
    // its own part).
    std::unique_ptr<ftlab::FolderLock> lock;
    const std::string part = dir + "/" + ftlab::SweepPartName(shard);
    if (shard_spec.empty()) {
      ftlab::ClaimOutputFolder(dir, {"sweep.csv", "manifest.json"}, "sweep --out");
      lock = std::make_unique<ftlab::FolderLock>(dir, "ftlab sweep " + sweep_path);
      ftlab::CheckManifest(dir);
    } else {
      ftlab::ClaimOutputFolder(dir, {ftlab::SweepPartName(shard)}, "sweep --out");
      ftlab::ClaimOutputFile(part, ftlab::MadeFile::kSweepPart, "sweep --shard");
    }
    ftlab::Progress progress("sweep", mine);
    const auto rows = ftlab::RunSweep(sweep_path, axes, sets, jobs, shard, &progress);
    progress.Done();
    if (ftlab::InterruptRequested()) throw ftlab::Interrupted("sweep interrupted (no table written)");
    ftlab::MakeDirectories(dir);
    const int worst = print_rows(axes, rows);
    if (shard_spec.empty()) {
      std::printf("results: %s/sweep.csv (%zu variants)\n", dir.c_str(), rows.size());
      CheckStandardStreams();
      ftlab::WriteFileAtomic(dir + "/sweep.csv", ftlab::SweepCsv(axes, rows));
      ftlab::UpdateManifest(dir, {"sweep.csv"},
                            {{"kind", "sweep"}, {"status", "complete"}, {"scenario", base.name},
                             {"scenario_file", sweep_path}});
    } else {
      std::printf("results: %s (%zu of %zu variants; join the parts with ftlab sweep --merge %s)\n",
                  part.c_str(), rows.size(), total, dir.c_str());
      CheckStandardStreams();
      ftlab::WriteFileAtomic(part, ftlab::SweepPartJson(sweep_path, axes, sets, shard, rows));
    }
    return worst;
  }

  int StudyCommand() {
    if (!merge_dir.empty() && (!shard_spec.empty() || !out_dir.empty())) {
      throw ftlab::ScenarioError("study --merge DIR takes no --shard or --out (it writes into DIR)");
    }
    const ftlab::Study st = ftlab::LoadStudy(study_path);
    const ftlab::Shard shard = shard_spec.empty() ? ftlab::Shard{} : ftlab::ParseShard(shard_spec);
    const std::string dir = !merge_dir.empty() ? merge_dir
                            : out_dir.empty()  ? "runs/" + st.name + "_study"
                                               : out_dir;
    // An unsharded study (or a merge) publishes one result set: its folder is held from now.
    std::unique_ptr<ftlab::RunFolderTransaction> tx;
    if (shard_spec.empty()) {
      tx = std::make_unique<ftlab::RunFolderTransaction>(
          dir, "ftlab study " + study_path,
          std::vector<std::string>{"study.csv", "report.md", "study.json", "study.yaml", "figures",
                                   "manifest.json"});
    } else {
      ftlab::ClaimOutputFolder(dir, {"parts"}, "study --out");
      for (const auto& op : st.operations) {  // each shard's part, before any run
        ftlab::ClaimOutputFile(ftlab::StudyPartsDir(dir, op.name) + "/" + ftlab::SweepPartName(shard),
                               ftlab::MadeFile::kSweepPart, "study --shard");
      }
    }
    ftlab::StudyRows rows;
    if (!merge_dir.empty()) {
      rows = ftlab::MergeStudyParts(st, merge_dir);
    } else {
      long mine = 0;
      for (const auto& op : st.operations) {
        const size_t n = ftlab::SweepSize(op.axes);
        if (n > static_cast<size_t>(shard.k - 1)) mine += static_cast<long>((n - shard.k + shard.n) / shard.n);
      }
      ftlab::Progress progress("study", mine);
      rows = ftlab::RunStudy(st, jobs, shard, &progress);
      progress.Done();
      if (ftlab::InterruptRequested()) throw ftlab::Interrupted("study interrupted (no results written)");
    }
    // A variant that is bad input (a combination no single value shows): no results at all.
    size_t failed = 0;
    for (size_t o = 0; o < rows.size(); ++o) {
      for (const auto& r : rows[o]) {
        if (r.exit_code == 2) {
          throw ftlab::ScenarioError(study_path + ": operation '" + st.operations[o].name +
                                     "', variant " + std::to_string(r.index) + ": " + r.message);
        }
        if (r.exit_code != 0 && !(r.exit_code == 1 && r.message.empty())) ++failed;
      }
    }
    if (!shard_spec.empty()) {
      size_t n = 0;
      for (size_t o = 0; o < rows.size(); ++o) {
        const std::string parts = ftlab::StudyPartsDir(dir, st.operations[o].name);
        ftlab::MakeDirectories(parts);
        const auto& op = st.operations[o];
        ftlab::WriteFileAtomic(parts + "/" + ftlab::SweepPartName(shard),
                               ftlab::SweepPartJson(op.scenario, op.axes, op.sets, shard, rows[o]));
        n += rows[o].size();
      }
      std::printf("results: %s/parts/*/%s (%zu of %zu variants; join the parts with ftlab study %s "
                  "--merge %s)\n", dir.c_str(), ftlab::SweepPartName(shard).c_str(), n,
                  ftlab::StudySize(st), study_path.c_str(), dir.c_str());
      return 0;
    }
    const std::string& staging = tx->staging();
    ftlab::WriteFileAtomic(staging + "/study.csv", ftlab::StudyCsv(st, rows));
    ftlab::WriteFileAtomic(staging + "/report.md", ftlab::StudyReport(st, rows, !no_figures));
    ftlab::WriteFileAtomic(staging + "/study.json", ftlab::StudySpecJson(st).dump(1) + "\n");
    ftlab::WriteFileAtomic(staging + "/study.yaml", ftlab::ReadInputFile(study_path, ftlab::kMiB, "study"));
    if (!no_figures && RunPlotScript("plot_study.py", "FTLAB_STUDY_PLOT_SCRIPT", staging) != 0) {
      throw ftlab::IoError("plotting the study failed: no results published");
    }
    bool all_hold = true;
    for (size_t c = 0; c < st.claims.size(); ++c) {
      const ftlab::ClaimOutcome out = ftlab::JudgeClaim(st, st.claims[c], rows);
      all_hold = all_hold && out.holds();
      std::printf("claim %zu %s: %zu of %zu variants meet every goal (%s)\n", c + 1,
                  out.holds() ? "holds" : "does NOT hold", out.passing, out.variants,
                  st.claims[c].statement.c_str());
    }
    size_t total = 0;
    for (const auto& r : rows) total += r.size();
    std::printf("results: %s/{report.md,study.csv%s} (%zu variants, %zu failed to run)\n", dir.c_str(),
                no_figures ? "" : ",figures/", total, failed);
    CheckStandardStreams();  // the report reached its reader, or nothing is published
    // A merge keeps the parts it joined (they are ftlab's and listed with the results).
    tx->Publish({{"kind", "study"}, {"name", st.name}, {"study_file", study_path},
                 {"status", merge_dir.empty() ? "complete" : "merged"}},
                merge_dir.empty() ? std::vector<std::string>{} : std::vector<std::string>{"parts"});
    return all_hold && failed == 0 ? 0 : 1;
  }

  int ValidateCommand() {
    for (const auto& p : validate_paths) {
      ftlab::Scenario s = ftlab::LoadScenario(p, sets);
      ftlab::PlanScenario(s);
      std::printf("%s: ok (%s, %zu phases, %zu loads, %zu expect bounds)\n", p.c_str(),
                  s.name.c_str(), s.phases.size(), s.loads.size(), s.expect.size());
    }
    return 0;
  }
};

int Main(int argc, char** argv) {
  ftlab::InstallInterruptHandlers();
  ftlab::KeepLargeAllocationsInHeap();
  ftlab::InstallMujocoHandlers();
  Cli c;
  // An unknown command is named as such (CLI11 would say only "A subcommand is required").
  std::string commands;
  for (const CLI::App* sub : c.app.get_subcommands([](const CLI::App*) { return true; })) {
    commands += (commands.empty() ? "" : ", ") + sub->get_name();
  }
  if (argc < 2) {
    std::fprintf(stderr, "ftlab: a command is required (%s); ftlab --help\n", commands.c_str());
    return kExitBadInput;
  }
  bool known = argv[1][0] == '-';
  for (const CLI::App* sub : c.app.get_subcommands([](const CLI::App*) { return true; })) {
    known = known || sub->get_name() == argv[1];
  }
  if (!known) {
    std::fprintf(stderr, "ftlab: unknown command '%s' (commands: %s); ftlab --help\n", argv[1],
                 commands.c_str());
    return kExitBadInput;
  }
  // The unit flags of ik and orient may stand anywhere, also between --orient's values
  // ("--orient rpy --deg 0 85 0"): taken out before CLI11 reads the rest.
  std::vector<char*> args(argv, argv + argc);
  bool flag_deg = false, flag_extrinsic = false;
  if (std::string(argv[1]) == "ik" || std::string(argv[1]) == "orient") {
    std::vector<char*> kept;
    for (char* a : args) {
      const std::string t = a;
      if (t == "--deg") {
        flag_deg = true;
      } else if (t == "--extrinsic") {
        flag_extrinsic = true;
      } else {
        kept.push_back(a);
      }
    }
    args = kept;
  }
  try {
    c.app.parse(static_cast<int>(args.size()), args.data());
    c.degrees = c.degrees || flag_deg;
    c.extrinsic = c.extrinsic || flag_extrinsic;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return c.app.exit(e);  // --help, --version
    // One line: what is wrong, and where help is.
    std::fprintf(stderr, "ftlab: %s (ftlab %s --help)\n", e.what(),
                 argc > 1 && argv[1][0] != '-' ? argv[1] : "");
    return kExitBadInput;
  }

  // An empty value ("--out ''") names nothing: refused, never read as "not given".
  for (const CLI::App* sub : c.app.get_subcommands()) {
    for (const CLI::Option* opt : sub->get_options()) {
      for (const std::string& r : opt->results()) {
        if (r.empty() && opt->get_expected_min() > 0 && !opt->get_name().empty()) {
          std::fprintf(stderr, "ftlab: %s %s '': expected a value (ftlab %s --help)\n",
                       sub->get_name().c_str(), opt->get_name().c_str(), sub->get_name().c_str());
          return kExitBadInput;
        }
      }
    }
  }
  // Inputs read once: every file the command reads is the bytes of its first reading (a
  // scenario edited while a sweep runs changes no variant; study.yaml is what ran).
  const ftlab::InputSnapshot inputs;
  try {
    if (!c.set_files.empty()) {
      std::vector<std::string> all;
      for (const auto& f : c.set_files) {
        const auto o = ftlab::ReadOverridesFile(f);
        all.insert(all.end(), o.begin(), o.end());
      }
      all.insert(all.end(), c.sets.begin(), c.sets.end());
      c.sets = all;
    }
    if (*c.tune) return c.TuneCommand();
    if (*c.run) return c.RunCommand();
    if (*c.orient) return c.OrientCommand();
    if (*c.ik) return c.IkCommand();
    if (*c.render) return c.RenderCommand();
    if (*c.check) return c.CheckCommand();
    if (*c.sweep) return c.SweepCommand();
    if (*c.study) return c.StudyCommand();
    if (*c.validate) return c.ValidateCommand();
  } catch (...) {
    return ReportFailure(std::current_exception());
  }
  return 0;
}

int main(int argc, char** argv) {
  // A closed pipe (ffmpeg gone, `ftlab ... | head`) is a write error to report, not a signal
  // that kills the process mid-publish.
  std::signal(SIGPIPE, SIG_IGN);
  const int code = Main(argc, argv);
  // What was printed must have reached stdout: a failed write (full disk, closed pipe) is an
  // error, never exit 0.
  errno = 0;
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    if (code != 0 && code != 1) return code;  // already failed, and said why
    std::fprintf(stderr, "ftlab: cannot write to standard output%s%s\n", errno ? ": " : "",
                 errno ? std::strerror(errno) : "");
    return kExitBadInput;
  }
  return code;
}
