// The ftlab command line: one file per command (src/app/*_command.cc), each registering its
// CLI11 subcommand with its options and what it does; main.cc parses and dispatches.
#pragma once

#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "commands/check_command.h"

namespace ftlab {
struct Bound;
}

namespace ftlab::cli {

constexpr int kExitBadInput = 2;

/// Options that several commands take. main applies --set-file to `sets`, and the unit flags
/// found anywhere on an ik or orient line to `degrees` and `extrinsic`, before a command runs.
struct Shared {
  std::vector<std::string> sets;       ///< --set key.path=value
  std::vector<std::string> set_files;  ///< --set-file FRAGMENT
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool degrees = false, extrinsic = false;
};

/// A command: its subcommand, and what it does once its options are parsed (its exit code;
/// it throws for bad input, which main reports as one line).
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command AddRunCommand(CLI::App& app, Shared& shared);
Command AddRenderCommand(CLI::App& app, Shared& shared);
Command AddValidateCommand(CLI::App& app, Shared& shared);
Command AddOrientCommand(CLI::App& app, Shared& shared);
Command AddIkCommand(CLI::App& app, Shared& shared);
Command AddCheckCommand(CLI::App& app, Shared& shared);
Command AddSweepCommand(CLI::App& app, Shared& shared);
Command AddStudyCommand(CLI::App& app, Shared& shared);
Command AddTuneCommand(CLI::App& app, Shared& shared);

// Helpers of the commands (cli_util.cc).

/// A number for a table: "%.6g" (as the check tables print it).
inline std::string Num(double x) { return ftlab::ReportNumber(x); }
using ftlab::BoundText;  ///< ">= min, <= max" of an expect: bound
/// Every orientation form's name, comma-separated.
std::string FormNames();
/// An --orient value of `ik`: one finite number, else InputError.
double ParseNumber(const std::string& text);
/// A command-line number checked as scenario keys are: finite, in range, said as a person would.
CLI::Validator NumberIn(double lo, double hi, bool lo_open, bool integer);
extern const CLI::Validator kPositive, kFinite, kJobs, kPixels;
/// A command's failure as one line on stderr; its exit code (128 + signal when interrupted).
int ReportFailure(const std::exception_ptr& failure);
/// What was printed has reached stdout and stderr, or IoError: called before a set is published.
void CheckStandardStreams();
/// The --set-file option of `sub`.
void AddSetFileOption(CLI::App* sub, Shared& shared);

}  // namespace ftlab::cli
