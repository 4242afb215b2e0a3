#include "sim/mujoco_errors.h"

#include <mujoco/mujoco.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace ftlab {
namespace {

thread_local std::string last_warning;

void OnMujocoError(const char* msg) {
  std::fprintf(stderr, "ftlab: MuJoCo error: %s\n", msg);
  std::fflush(stderr);
  std::_Exit(3);
}

void OnMujocoWarning(const char* msg) { last_warning = msg; }

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = OnMujocoError;
    mju_user_warning = OnMujocoWarning;
  });
}

std::string LastMujocoWarning() { return last_warning; }

}  // namespace ftlab
