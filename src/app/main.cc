// ftlab command line: a thin CLI11 front end over the library, one file per command
// (src/app/*_command.cc). Exit codes: 0 success, 1 a check failed, 2 bad input or usage, 3 a
// simulation diverged or faulted, 128 + signal interrupted.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "app/cli.h"
#include "common/allocator.h"
#include "common/interrupt.h"
#include "common/version.h"
#include "io/input_file.h"
#include "model/mujoco_errors.h"
#include "scenario/scenario.h"

namespace {

using ftlab::cli::kExitBadInput;

// The unit flags of ik and orient may stand anywhere, also between --orient's values
// ("--orient rpy --deg 0 85 0"): taken out before CLI11 reads the rest.
std::vector<char*> TakeUnitFlags(std::vector<char*> args, ftlab::cli::Shared* shared) {
  const std::string command = args.size() > 1 ? args[1] : "";
  if (command != "ik" && command != "orient") return args;
  std::vector<char*> kept;
  for (char* a : args) {
    const std::string t = a;
    if (t == "--deg") {
      shared->degrees = true;
    } else if (t == "--extrinsic") {
      shared->extrinsic = true;
    } else {
      kept.push_back(a);
    }
  }
  return kept;
}

// An empty value ("--out ''") names nothing: refused, never read as "not given". True if none.
bool NoEmptyValues(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands()) {
    for (const CLI::Option* opt : sub->get_options()) {
      for (const std::string& r : opt->results()) {
        if (r.empty() && opt->get_expected_min() > 0 && !opt->get_name().empty()) {
          std::fprintf(stderr, "ftlab: %s %s '': expected a value (ftlab %s --help)\n",
                       sub->get_name().c_str(), opt->get_name().c_str(), sub->get_name().c_str());
          return false;
        }
      }
    }
  }
  return true;
}

int Main(int argc, char** argv) {
  ftlab::InstallInterruptHandlers();
  ftlab::KeepLargeAllocationsInHeap();
  ftlab::InstallMujocoHandlers();
  CLI::App app{"ftlab: robot force-torque testbed on MuJoCo"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("ftlab ") + ftlab::Version());
  ftlab::cli::Shared shared;
  const std::vector<ftlab::cli::Command> commands = {
      ftlab::cli::AddRunCommand(app, shared),      ftlab::cli::AddRenderCommand(app, shared),
      ftlab::cli::AddValidateCommand(app, shared), ftlab::cli::AddOrientCommand(app, shared),
      ftlab::cli::AddIkCommand(app, shared),       ftlab::cli::AddCheckCommand(app, shared),
      ftlab::cli::AddSweepCommand(app, shared),    ftlab::cli::AddStudyCommand(app, shared),
      ftlab::cli::AddTuneCommand(app, shared)};
  // An unknown command is named as such (CLI11 would say only "A subcommand is required").
  std::string names;
  bool known = argc > 1 && argv[1][0] == '-';
  for (const auto& c : commands) {
    names += (names.empty() ? "" : ", ") + c.app->get_name();
    known = known || (argc > 1 && c.app->get_name() == argv[1]);
  }
  if (argc < 2) {
    std::fprintf(stderr, "ftlab: a command is required (%s); ftlab --help\n", names.c_str());
    return kExitBadInput;
  }
  if (!known) {
    std::fprintf(stderr, "ftlab: unknown command '%s' (commands: %s); ftlab --help\n", argv[1],
                 names.c_str());
    return kExitBadInput;
  }
  std::vector<char*> args = TakeUnitFlags(std::vector<char*>(argv, argv + argc), &shared);
  try {
    app.parse(static_cast<int>(args.size()), args.data());
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // One line: what is wrong, and where help is.
    std::fprintf(stderr, "ftlab: %s (ftlab %s --help)\n", e.what(),
                 argv[1][0] != '-' ? argv[1] : "");
    return kExitBadInput;
  }
  if (!NoEmptyValues(app)) return kExitBadInput;
  // Inputs read once: every file the command reads is the bytes of its first reading (a
  // scenario edited while a sweep runs changes no variant; study.yaml is what ran).
  const ftlab::InputSnapshot inputs;
  try {
    if (!shared.set_files.empty()) {
      std::vector<std::string> all;
      for (const auto& f : shared.set_files) {
        const auto o = ftlab::ReadOverridesFile(f);
        all.insert(all.end(), o.begin(), o.end());
      }
      all.insert(all.end(), shared.sets.begin(), shared.sets.end());
      shared.sets = all;
    }
    for (const auto& c : commands) {
      if (*c.app) return c.run();
    }
  } catch (...) {
    return ftlab::cli::ReportFailure(std::current_exception());
  }
  return 0;
}

}  // namespace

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
