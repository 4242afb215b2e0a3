// A run in a process of its own: a law from a library that crashes (SIGSEGV, SIGBUS, abort),
// hangs or throws ends that run with one line, and the batch goes on.
#pragma once

#include <string>

#include "scenario/run_plan.h"
#include "scenario/scenario.h"
#include "sim/runner.h"

namespace ftlab {

/// True if a phase of `s` loads a law library (LawLibraryOf, batch.h).
bool UsesLawLibrary(const Scenario& s);

/// Runs `s` in a child process that sends its result back as JSON; *out gets the result and
/// *message the line that says why a run has none. Returns the exit code (3: the child crashed or
/// ended without a result).
int RunIsolated(const Scenario& s, const RunPlan& plan, RunResult* out, std::string* message);

}  // namespace ftlab
