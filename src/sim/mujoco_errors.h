// MuJoCo error/warning handlers for headless runs: MuJoCo's defaults wait for Enter on stdin.
#pragma once

#include <string>

namespace ftlab {

/// Installs mju_user_error / mju_user_warning once per process (idempotent, thread-safe).
/// Errors (MuJoCo's unrecoverable faults, e.g. out of stack memory) print one line to stderr and
/// exit the process with code 3 (a diverged/failed simulation); they never wait for input.
/// Warnings are recorded per thread; the run loop detects them through mjData::warning counters.
void InstallMujocoHandlers();

/// The text of the last MuJoCo warning issued on this thread ("" if none).
std::string LastMujocoWarning();

}  // namespace ftlab
