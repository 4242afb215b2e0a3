// Orderly stop on SIGINT / SIGTERM: the handler only sets a flag; the run loop, sweeps and the
// renderer poll it, stop, and drop their uncommitted (.partial) outputs, so an interrupted run
// never leaves a file under a final name, nor .partial litter.
#pragma once

#include <stdexcept>
#include <string>

namespace ftlab {

/// Thrown by long work (rendering) that stops on an interrupt; exit code 128 + signal.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Installs the handlers for SIGINT and SIGTERM (a signal the parent set to be ignored, as for
/// background jobs of scripts, stays ignored). Idempotent.
void InstallInterruptHandlers();
/// A signal arrived (relaxed atomic load: cheap enough for every physics step).
bool InterruptRequested();
/// The signal that arrived (0 if none).
int InterruptSignal();

}  // namespace ftlab
