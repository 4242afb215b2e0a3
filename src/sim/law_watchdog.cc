#include "sim/law_watchdog.h"

#include <pthread.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <thread>

#include "common/interrupt.h"
#include "io/run_folder.h"

namespace ftlab {
namespace {

constexpr int kSlots = 256;
constexpr int64_t kSignalGraceNs = 1'000'000'000;  // a law still running 1 s after a signal
constexpr int kPeriodMs = 20;

struct Slot {
  std::atomic<int> used{0};
  std::atomic<int64_t> start_ns{0};  // 0: not in a call
  std::atomic<int64_t> budget_ns{0};
  std::atomic<double> t{0.0};
  char what[240] = {};  // written before `used` is published
};

Slot g_slots[kSlots];
std::atomic<pid_t> g_watch_pid{0};
std::function<void(const std::string&, int)> g_report;

int64_t NowNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

[[noreturn]] void Stop(const std::string& line, int code) {
  RemoveStagingFolders();  // nothing of the run is published, nothing of it is left
  if (g_report) {
    g_report(line, code);
  } else {
    const std::string out = "ftlab: " + line + "\n";
    (void)!write(2, out.data(), out.size());
  }
  _exit(code);
}

std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", s);
  return buf;
}

void Loop() {
  int64_t signal_seen = 0;
  while (true) {
    std::this_thread::sleep_for(std::chrono::milliseconds(kPeriodMs));
    const int64_t now = NowNs();
    if (InterruptRequested() && signal_seen == 0) signal_seen = now;
    for (Slot& s : g_slots) {
      if (!s.used.load(std::memory_order_acquire)) continue;
      const int64_t start = s.start_ns.load(std::memory_order_relaxed);
      if (start == 0) continue;
      const int64_t budget = s.budget_ns.load(std::memory_order_relaxed);
      if (now - start > budget) {
        Stop("control law " + std::string(s.what) + " did not return within " +
                 Seconds(budget * 1e-9) + " s (law.update_timeout_s) at t = " +
                 Seconds(s.t.load()) + " s; the run was stopped (no results of it)",
             3);
      }
      if (signal_seen != 0 && now - std::max(start, signal_seen) > kSignalGraceNs) {
        const int sig = InterruptSignal() ? InterruptSignal() : 2;
        Stop("interrupted (signal " + std::to_string(sig) + ") while control law " +
                 std::string(s.what) + " was running at t = " + Seconds(s.t.load()) +
                 " s and did not return; stopped (no results of the run)",
             128 + sig);
      }
    }
  }
}

// After a fork only the forking thread lives: the parent's calls in flight are not the child's,
// and its watchdog thread is gone (the child's first LawWatch starts its own).
void ClearAfterFork() {
  for (Slot& s : g_slots) {
    s.used.store(0);
    s.start_ns.store(0);
  }
}

const int kAtFork = pthread_atfork(nullptr, nullptr, ClearAfterFork);

}  // namespace

LawWatch::LawWatch(const std::string& what, double budget_s) {
  (void)kAtFork;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    // Claimed with 2 (being filled), published with 1.
    if (g_slots[i].used.compare_exchange_strong(expected, 2)) {
      Slot& s = g_slots[i];
      std::snprintf(s.what, sizeof(s.what), "%s", what.c_str());
      s.budget_ns.store(static_cast<int64_t>(budget_s * 1e9));
      s.start_ns.store(0);
      s.used.store(1, std::memory_order_release);
      slot_ = i;
      break;
    }
  }
  const pid_t me = getpid();
  if (g_watch_pid.exchange(me) != me) std::thread(Loop).detach();
}

LawWatch::~LawWatch() {
  if (slot_ < 0) return;
  g_slots[slot_].start_ns.store(0);
  g_slots[slot_].used.store(0, std::memory_order_release);
}

void LawWatch::Begin(double t) {
  if (slot_ < 0) return;  // more than kSlots runs at once: unwatched
  g_slots[slot_].t.store(t, std::memory_order_relaxed);
  g_slots[slot_].start_ns.store(NowNs(), std::memory_order_relaxed);
}

void LawWatch::End() {
  if (slot_ >= 0) g_slots[slot_].start_ns.store(0, std::memory_order_relaxed);
}

void SetLawWatchdogReport(std::function<void(const std::string& line, int exit_code)> report) {
  g_report = std::move(report);
}

}  // namespace ftlab
