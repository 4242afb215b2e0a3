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
