// Simulate a scenario and write its results (ftlab run).
#include "app/cli.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "commands/run_command.h"
#include "common/interrupt.h"
#include "io/run_folder.h"
#include "sim/batch.h"
#include "sim/isolation.h"
#include "sim/law_watchdog.h"

namespace ftlab::cli {
namespace {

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
  const ftlab::ChildProcess child = ftlab::ForkChild("cannot start the run's process", [&](int fd) {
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
    return code;
  });
  const pid_t pid = child.pid;
  const int status = WaitPassingSignals(pid);
  unsigned char sent = 0;
  const bool said = ::read(child.fd, &sent, 1) == 1;
  close(child.fd);
  if (said && WIFEXITED(status) && WEXITSTATUS(status) == sent) return sent;
  ftlab::RemoveStagingOf(out_dir, pid);
  if (WIFSIGNALED(status) && ftlab::InterruptRequested()) {
    std::fprintf(stderr, "ftlab: %s: interrupted (nothing published)\n", scenario_path.c_str());
    return 128 + ftlab::InterruptSignal();
  }
  if (WIFSIGNALED(status)) {
    std::fprintf(stderr, "ftlab: %s: %s; nothing published\n", scenario_path.c_str(),
                 ftlab::ChildSignalled(status, library).c_str());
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
  ftlab::RunCommandOptions o;  // the options CLI11 fills

  int Run() {
    o.sets = sets;
    ftlab::PreparedRun prepared = ftlab::PrepareRunCommand(o);
    auto run = [&] {
      return ftlab::ExecuteRunCommand(prepared, [](const ftlab::RunCommandResult& r) {
        std::fputs(r.BriefReport().c_str(), stdout);
        std::fflush(stdout);
        std::fputs(r.Problems().c_str(), stderr);
        CheckStandardStreams();  // the report reached its reader, or nothing is published
      });
    };
    // A law from a library is code ftlab does not own: the run goes on in a child process.
    const std::string library = ftlab::LawLibraryOf(prepared.scenario);
    return library.empty() ? run()
                           : RunInOwnProcess(o.scenario, library, prepared.out_dir, run);
  }
};

}  // namespace

Command AddRunCommand(CLI::App& app, Shared& shared) {
  auto c = std::make_shared<RunCli>(shared);
  CLI::App* run = app.add_subcommand("run", "Simulate a scenario headlessly and write its results");
  run->add_option("scenario", c->o.scenario, "Scenario YAML file")->required();
  run->add_option("--out", c->o.out_dir,
                  "Output folder, replaced by this run (default: a new OUTPUTS_DIR/<timestamp>/, "
                  "OUTPUTS_DIR = outputs.dir, runs/<name>, with a 'latest' link)");
  run->add_option("--set", shared.sets, "Override a scenario value: key.path=value (repeatable)");
  run->add_flag("--video", c->o.video, "Also write video.mp4 (render: settings of the scenario)");
  run->add_flag("--frames", c->o.frames, "Also write PNG frames to frames/");
  run->add_flag("--plots", c->o.plots, "Also write PNG plots to plots/ (scripts/plot_run.py)");
  AddSetFileOption(run, shared);
  return {run, [c] { return c->Run(); }};
}

}  // namespace ftlab::cli
