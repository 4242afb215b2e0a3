// A progress line for long work (sweeps, checks, video): count, rate and ETA, redrawn in place on
// a terminal at most every 0.2 s, and silent when the stream is not a terminal (logs, pipes, CI).
#pragma once

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace ftlab {

class Progress {
 public:
  /// enabled: draw at all (default: `out` is a terminal).
  Progress(std::string label, long total, std::FILE* out = stderr);
  Progress(std::string label, long total, std::FILE* out, bool enabled);
  ~Progress() { Done(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Counts `n` more items done (thread-safe).
  void Tick(long n = 1);
  /// Draws the final line and ends it (idempotent).
  void Done();
  bool enabled() const { return enabled_; }

  /// The line for `done` of `total` after `elapsed_s`: "label 5/16 (31%) 2.5/s ETA 4.4 s".
  static std::string Line(const std::string& label, long done, long total, double elapsed_s);

 private:
  void Draw(bool final);

  std::string label_;
  long total_ = 0, done_ = 0;
  std::FILE* out_;
  bool enabled_ = false, finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::mutex mu_;
};

}  // namespace ftlab
