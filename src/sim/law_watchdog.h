// A watchdog over users' control laws from shared libraries: a call of the law (make, Reset,
// Update) that runs longer than its budget (`law.update_timeout_s`), or that keeps running after
// SIGINT/SIGTERM, ends the process with one line. A law cannot be unwound from another thread,
// so ending the process is the only safe stop: in a variant's own process (a sweep, check,
// study or tune run isolated by RunIsolated), the line becomes that variant's result and the
// other variants go on; in `ftlab run`, nothing is published (the staging folder is removed by
// the next run of that folder).
//
// Lock-free and fork-safe: calls are tracked in a fixed table of atomic slots, scanned by one
// thread per process (started in the child again after a fork).
#pragma once

#include <functional>
#include <string>

namespace ftlab {

/// Tracks one run's law for the run's life. Cheap: Begin/End are two relaxed atomic stores and
/// a monotonic clock read.
class LawWatch {
 public:
  /// `what` names the law and its library for the line; budget_s > 0.
  LawWatch(const std::string& what, double budget_s);
  ~LawWatch();
  LawWatch(const LawWatch&) = delete;
  LawWatch& operator=(const LawWatch&) = delete;

  /// Brackets one call of the law made at simulated time t.
  void Begin(double t);
  void End();

  /// RAII bracket.
  class Call {
   public:
    Call(LawWatch* w, double t) : w_(w) {
      if (w_) w_->Begin(t);
    }
    ~Call() {
      if (w_) w_->End();
    }
    Call(const Call&) = delete;
    Call& operator=(const Call&) = delete;

   private:
    LawWatch* w_;
  };

 private:
  int slot_ = -1;
};

/// What the watchdog does with its line before the process ends (`exit_code`): by default it
/// prints "ftlab: LINE" to stderr. A variant's child process sends it to its parent instead.
/// The handler runs on the watchdog's thread and must only write and return.
void SetLawWatchdogReport(std::function<void(const std::string& line, int exit_code)> report);

}  // namespace ftlab
