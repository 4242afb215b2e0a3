#include "model/mujoco_errors.h"

#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace ftlab {
namespace {

thread_local std::string last_warning;
thread_local std::string last_error;
thread_local std::jmp_buf* active_guard = nullptr;

void OnMujocoError(const char* msg) {
  last_error = FoldLines(msg);
  if (active_guard) std::longjmp(*active_guard, 1);
  std::fprintf(stderr, "ftlab: MuJoCo error: %s\n", last_error.c_str());
  std::fflush(stderr);
  std::_Exit(3);
}

void OnMujocoWarning(const char* msg) { last_warning = FoldLines(msg); }

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = OnMujocoError;
    mju_user_warning = OnMujocoWarning;
  });
}

std::string LastMujocoWarning() { return last_warning; }

std::string FoldLines(const std::string& text) {
  std::string out;
  bool space = false;
  for (char c : text) {
    if (c == ' ' || c == '\n' || c == '\t' || c == '\r') {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += c;
  }
  return out;
}

std::string GuardedMjCall(void (*fn)(const mjModel*, mjData*), const mjModel* m, mjData* d) {
  InstallMujocoHandlers();
  std::jmp_buf env;
  std::jmp_buf* const outer = active_guard;
  // Only trivially destructible locals live between setjmp and the longjmp target.
  if (setjmp(env) != 0) {
    active_guard = outer;
    return last_error.empty() ? "MuJoCo error" : last_error;
  }
  active_guard = &env;
  fn(m, d);
  active_guard = outer;
  return "";
}

}  // namespace ftlab
