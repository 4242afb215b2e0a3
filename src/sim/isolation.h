// A run in a process of its own: a law from a library that crashes (SIGSEGV, SIGBUS, abort),
// hangs or throws ends that run with one line, and the batch goes on.
#pragma once

#include <sys/types.h>

#include <functional>
#include <string>

#include "scenario/run_plan.h"
#include "scenario/scenario.h"
#include "sim/runner.h"

namespace ftlab {

/// A forked child process and the parent's end of the pipe the child writes to.
struct ChildProcess {
  pid_t pid = -1;
  int fd = -1;  ///< read end (close it when done)
};

/// Forks a child for code ftlab does not own, every front end the same way: stdio flushed first
/// (nothing buffered is written twice), a close-on-exec pipe, the child bound to die with its
/// parent (PR_SET_PDEATHSIG, and gone at once if the parent already ended before that took
/// hold). The child runs body(write_fd) and _exit()s with its value. Throws IoError (naming
/// `what`) if the pipe or the fork fails.
ChildProcess ForkChild(const std::string& what, const std::function<int(int fd)>& body);

/// Waits for `pid` to end (retrying on EINTR); its wait status.
int WaitChild(pid_t pid);

/// All of `n` bytes to `fd` (retrying on EINTR; a closed pipe ends it).
void WriteAllTo(int fd, const char* data, size_t n);

/// The line for a child that ended by signal: "the run crashed: signal 11 (Segmentation fault)
/// in its own process, with law library 'L' loaded".
std::string ChildSignalled(int status, const std::string& library);

/// True if a phase of `s` loads a law library (LawLibraryOf, batch.h).
bool UsesLawLibrary(const Scenario& s);

/// Runs `s` in a child process that sends its result back as JSON; *out gets the result and
/// *message the line that says why a run has none. Returns the exit code (3: the child crashed or
/// ended without a result).
int RunIsolated(const Scenario& s, const RunPlan& plan, RunResult* out, std::string* message);

}  // namespace ftlab
