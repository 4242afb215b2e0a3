// A run in a process of its own (a law from a library is code ftlab does not own), and the
// JSON its result crosses the pipe in.
#include "sim/isolation.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "common/errors.h"
#include "common/interrupt.h"
#include "sim/batch.h"
#include "sim/law_watchdog.h"

namespace ftlab {

namespace {
nlohmann::json BoundJson(const Bound& b) {
  return {{"metric", b.metric},
          {"min", b.min ? nlohmann::json(*b.min) : nlohmann::json()},
          {"max", b.max ? nlohmann::json(*b.max) : nlohmann::json()},
          {"where", b.where}};
}
}  // namespace

nlohmann::json RunResultJson(int code, const std::string& message, const RunResult& r) {
  nlohmann::json checks = nlohmann::json::array();
  for (const CheckResult& c : r.checks) {
    checks.push_back({{"bound", BoundJson(c.bound)},
                      {"value", c.value ? nlohmann::json(*c.value) : nlohmann::json()},
                      {"pass", c.pass},
                      {"null_reason", c.null_reason}});
  }
  return {{"exit_code", code},          {"message", message},
          {"status", static_cast<int>(r.status)},
          {"diagnostic", r.diagnostic}, {"metrics", r.metrics},
          {"ranking", r.ranking},       {"checks", checks},
          {"failures", r.failures},     {"null_reasons", r.null_reasons},
          {"steps", r.steps},
          {"sim_time_s", r.sim_time_s}, {"wall_time_s", r.wall_time_s},
          {"loop_time_s", r.loop_time_s}, {"metrics_document", r.metrics_document}};
}

int RunResultFromJson(const nlohmann::json& j, RunResult* r, std::string* message) {
  *message = j.at("message").get<std::string>();
  if (!j.contains("status")) return j.at("exit_code").get<int>();
  r->status = static_cast<RunResult::Status>(j.at("status").get<int>());
  r->diagnostic = j.at("diagnostic").get<std::string>();
  r->metrics = j.at("metrics");
  r->ranking = j.at("ranking");
  for (const auto& c : j.at("checks")) {
    CheckResult x;
    const auto& b = c.at("bound");
    x.bound.metric = b.at("metric").get<std::string>();
    if (!b.at("min").is_null()) x.bound.min = b.at("min").get<double>();
    if (!b.at("max").is_null()) x.bound.max = b.at("max").get<double>();
    x.bound.where = b.at("where").get<std::string>();
    if (!c.at("value").is_null()) x.value = c.at("value").get<double>();
    x.pass = c.at("pass").get<bool>();
    x.null_reason = c.at("null_reason").get<std::string>();
    r->checks.push_back(x);
  }
  r->failures = j.at("failures").get<std::vector<std::string>>();
  r->null_reasons = j.at("null_reasons").get<std::map<std::string, std::string>>();
  r->steps = j.at("steps").get<long>();
  r->sim_time_s = j.at("sim_time_s").get<double>();
  r->wall_time_s = j.at("wall_time_s").get<double>();
  r->loop_time_s = j.at("loop_time_s").get<double>();
  r->metrics_document = j.at("metrics_document").get<std::string>();
  return j.at("exit_code").get<int>();
}

std::string ReadFromChild(int fd, const std::function<bool()>& on_idle) {
  std::string text;
  char buf[1 << 16];
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    const int ready = poll(&p, 1, 100);
    if (ready > 0) {
      const ssize_t n = ::read(fd, buf, sizeof(buf));
      if (n > 0) {
        text.append(buf, static_cast<size_t>(n));
        continue;
      }
      if (n == 0 || errno != EINTR) break;
    }
    if (ready <= 0 && !on_idle()) break;
  }
  return text;
}

std::string LawLibraryOf(const Scenario& s) {
  for (const Phase& ph : s.phases) {
    if (ph.user_law && !ph.user_law->library.empty()) return ph.user_law->library;
  }
  return "";
}

bool UsesLawLibrary(const Scenario& s) { return !LawLibraryOf(s).empty(); }

void WriteAllTo(int fd, const char* data, size_t n) {
  for (size_t at = 0; at < n;) {
    const ssize_t k = write(fd, data + at, n - at);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return;
    at += static_cast<size_t>(k);
  }
}

ChildProcess ForkChild(const std::string& what, const std::function<int(int fd)>& body) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw IoError(what + " (pipe): " + std::strerror(errno));
  const pid_t parent = getpid();
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    const int err = errno;
    close(fds[0]);
    close(fds[1]);
    throw IoError(what + " (fork): " + std::strerror(err));
  }
  if (pid == 0) {
    close(fds[0]);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(1);  // the parent ended before the binding took hold
    _exit(body(fds[1]));
  }
  close(fds[1]);
  return {pid, fds[0]};
}

int WaitChild(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

std::string ChildSignalled(int status, const std::string& library) {
  return "the run crashed: signal " + std::to_string(WTERMSIG(status)) + " (" +
         strsignal(WTERMSIG(status)) + ") in its own process, with law library '" + library +
         "' loaded";
}

namespace {

void WriteAll(int fd, const std::string& text) { WriteAllTo(fd, text.data(), text.size()); }

}  // namespace

// The run in a child process of its own: a law from a library that crashes (SIGSEGV, SIGBUS,
// abort), hangs or throws ends this variant with one line, and the batch goes on. The child
// sends its result as JSON through a pipe; it dies with its parent (PR_SET_PDEATHSIG) and is
// stopped when the parent is interrupted.
int RunIsolated(const Scenario& s, const RunPlan& plan, RunResult* out, std::string* message) {
  ChildProcess child;
  try {
    child = ForkChild("cannot isolate the run", [&](int fd) {
      SetLawWatchdogReport([fd](const std::string& line, int code) {
        WriteAll(fd, nlohmann::json{{"exit_code", code}, {"message", line}}.dump());
      });
      nlohmann::json doc;
      try {
        RunOptions o;
        o.write_outputs = false;
        const RunResult r = RunScenario(s, plan, o);
        doc = RunResultJson(r.ExitCode(), r.diagnostic, r);
      } catch (const InputError& e) {
        doc = {{"exit_code", 2}, {"message", e.what()}};
      } catch (const Interrupted& e) {
        doc = {{"exit_code", 128 + (InterruptSignal() ? InterruptSignal() : 2)}, {"message", e.what()}};
      } catch (const std::exception& e) {
        doc = {{"exit_code", 3}, {"message", std::string("internal error: ") + e.what()}};
      } catch (...) {
        doc = {{"exit_code", 3}, {"message", "the run threw an exception that is no std::exception"}};
      }
      WriteAll(fd, doc.dump());
      return 0;
    });
  } catch (const IoError& e) {
    *message = e.what();
    return 2;
  }
  const pid_t pid = child.pid;
  int64_t term_sent_ms = -1, waited_ms = 0;
  const std::string text = ReadFromChild(child.fd, [&] {
    waited_ms += 100;
    if (InterruptRequested()) {  // SIGTERM, then SIGKILL 2 s later; read on until it ends
      if (term_sent_ms < 0) {
        kill(pid, SIGTERM);
        term_sent_ms = waited_ms;
      } else if (waited_ms - term_sent_ms > 2000) {
        kill(pid, SIGKILL);
      }
    }
    return true;
  });
  close(child.fd);
  const int status = WaitChild(pid);
  std::string library;
  for (const Phase& ph : s.phases) {
    if (ph.user_law && !ph.user_law->library.empty()) library = ph.user_law->library;
  }
  if (!text.empty()) {
    try {
      return RunResultFromJson(nlohmann::json::parse(text), out, message);
    } catch (const std::exception&) {
      // a partial result (the child died while sending): reported as its crash below
    }
  }
  if (InterruptRequested()) {
    *message = "interrupted";
    return 128 + (InterruptSignal() ? InterruptSignal() : 2);
  }
  if (WIFSIGNALED(status)) {
    *message = ChildSignalled(status, library) +
               "; this variant has no results, the others are not affected";
  } else {
    *message = "the run's process ended (exit " + std::to_string(WEXITSTATUS(status)) +
               ") without a result, with law library '" + library + "' loaded";
  }
  return 3;
}

}  // namespace ftlab
