// Simulate a scenario and write its results (ftlab run).
#include "app/cli.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/interrupt.h"
#include "io/atomic_file.h"
#include "io/run_folder.h"
#include "render/renderer.h"
#include "render/replay.h"
#include "render/video.h"
#include "scenario/run_plan.h"
#include "scenario/scenario.h"
#include "sim/batch.h"
#include "sim/law_watchdog.h"
#include "sim/runner.h"

namespace ftlab::cli {
namespace {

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

struct RunCli {
  explicit RunCli(Shared& s) : sets(s.sets) {}
  std::vector<std::string>& sets;
  std::string scenario_path, out_dir;
  bool video = false, frames = false, plots = false;

  int Run() {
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
};

}  // namespace

Command AddRunCommand(CLI::App& app, Shared& shared) {
  auto c = std::make_shared<RunCli>(shared);
  CLI::App* run = app.add_subcommand("run", "Simulate a scenario headlessly and write its results");
  run->add_option("scenario", c->scenario_path, "Scenario YAML file")->required();
  run->add_option("--out", c->out_dir,
                  "Output folder, replaced by this run (default: a new OUTPUTS_DIR/<timestamp>/, "
                  "OUTPUTS_DIR = outputs.dir, runs/<name>, with a 'latest' link)");
  run->add_option("--set", shared.sets, "Override a scenario value: key.path=value (repeatable)");
  run->add_flag("--video", c->video, "Also write video.mp4 (render: settings of the scenario)");
  run->add_flag("--frames", c->frames, "Also write PNG frames to frames/");
  run->add_flag("--plots", c->plots, "Also write PNG plots to plots/ (scripts/plot_run.py)");
  AddSetFileOption(run, shared);
  return {run, [c] { return c->Run(); }};
}

}  // namespace ftlab::cli
