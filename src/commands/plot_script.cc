#include "commands/plot_script.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "common/errors.h"
#include "common/interrupt.h"
#include "render/video.h"

extern char** environ;

namespace ftlab {

int RunPlotScript(const char* script_name, const char* env_override, const std::string& run_dir) {
  const char* script_env = std::getenv(env_override);
  std::string script =
      script_env ? script_env : std::string(FTLAB_SOURCE_DIR) + "/scripts/" + script_name;
  std::string python = "/usr/bin/python3";
  if (access(python.c_str(), X_OK) != 0) python = FindProgram("python3");
  if (python.empty()) {
    std::fprintf(stderr,
                 "ftlab: plots need python3 with matplotlib (Debian: python3-matplotlib)\n");
    return 2;
  }
  // Spawned and waited for with the interrupt flag polled (std::system would hold SIGINT and
  // SIGTERM off until the plots are done): an interrupt stops the plotting within 20 ms.
  const char* args[] = {python.c_str(), script.c_str(), run_dir.c_str(), nullptr};
  pid_t pid = 0;
  if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, const_cast<char* const*>(args),
                  environ) != 0) {
    std::fprintf(stderr, "ftlab: cannot start %s: %s\n", python.c_str(), std::strerror(errno));
    return 2;
  }
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (InterruptRequested()) {
      kill(pid, SIGTERM);
      waitpid(pid, &status, 0);
      throw Interrupted("interrupted while plotting (no results written)");
    }
    usleep(20000);
  }
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok)
    std::fprintf(stderr, "ftlab: plotting failed: %s %s %s\n", python.c_str(), script.c_str(),
                 run_dir.c_str());
  return ok ? 0 : 2;
}

}  // namespace ftlab
