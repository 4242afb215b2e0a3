// Helpers shared by the commands of the ftlab CLI.
#include "app/cli.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "common/errors.h"
#include "common/interrupt.h"
#include "io/atomic_file.h"
#include "orientation/rotation.h"
#include "render/video.h"
#include "scenario/scenario.h"

namespace ftlab::cli {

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

void AddSetFileOption(CLI::App* sub, Shared& shared) {
  sub->add_option("--set-file", shared.set_files,
                  "Overrides from a scenario fragment (key.path: value per line, as tune writes; "
                  "--set wins)");
}

}  // namespace ftlab::cli
