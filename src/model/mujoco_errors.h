// MuJoCo error/warning handlers for headless runs: MuJoCo's defaults wait for Enter on stdin and
// end the process; ftlab turns an error inside a run into that run's failure instead.
#pragma once

#include <mujoco/mujoco.h>

#include <string>

namespace ftlab {

/// Installs mju_user_error / mju_user_warning once per process (idempotent, thread-safe).
/// An error raised inside GuardedMjCall leaves MuJoCo and is returned by it (the run it belongs
/// to stops with exit 3; other runs of a sweep go on). An error raised outside any guard (a
/// defect: every MuJoCo call of a run is guarded) prints one line and exits with code 3; it never
/// waits for input. Warnings are recorded per thread; runs detect them through mjData::warning.
void InstallMujocoHandlers();

/// The text of the last MuJoCo warning issued on this thread ("" if none).
std::string LastMujocoWarning();

/// Calls fn(m, d) and returns "" or the text of the MuJoCo error it raised, folded into one line.
/// MuJoCo's C frames are left by longjmp (as MuJoCo's own Python bindings do), so `fn` must be a
/// MuJoCo C function (mj_step, mj_step1, mj_forward, ...): no C++ frame is skipped. After an
/// error `d` is in an undefined state and must only be deleted.
std::string GuardedMjCall(void (*fn)(const mjModel*, mjData*), const mjModel* m, mjData* d);

/// `text` with every run of whitespace (newlines included) folded into one space, trimmed.
std::string FoldLines(const std::string& text);

}  // namespace ftlab
