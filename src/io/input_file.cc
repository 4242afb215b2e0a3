#include "io/input_file.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>

#include "common/interrupt.h"

namespace ftlab {
namespace {

std::string Size(size_t bytes) {
  return bytes >= kMiB && bytes % kMiB == 0 ? std::to_string(bytes / kMiB) + " MiB"
                                            : std::to_string(bytes) + " bytes";
}

struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) close(fd);
  }
};

}  // namespace

namespace {

// The inputs of the batch in flight: path (absolute, normalised) -> the bytes first read.
std::mutex g_pin_mu;
int g_pin_depth = 0;
unsigned long g_pin_generation = 0;
std::map<std::string, std::string>& Pinned() {
  static auto* m = new std::map<std::string, std::string>();
  return *m;
}

std::string Key(const std::string& path) {
  std::error_code ec;
  const auto abs = std::filesystem::absolute(path, ec);
  return (ec ? std::filesystem::path(path) : abs).lexically_normal().string();
}

std::string ReadNow(const std::string& path, size_t max_bytes, const std::string& what);

}  // namespace

InputSnapshot::InputSnapshot() {
  std::lock_guard<std::mutex> lock(g_pin_mu);
  if (g_pin_depth++ == 0) {
    Pinned().clear();
    ++g_pin_generation;
  }
}

InputSnapshot::~InputSnapshot() {
  std::lock_guard<std::mutex> lock(g_pin_mu);
  if (--g_pin_depth == 0) Pinned().clear();
}

unsigned long InputSnapshotGeneration() {
  std::lock_guard<std::mutex> lock(g_pin_mu);
  return g_pin_depth > 0 ? g_pin_generation : 0;
}

std::string ReadInputFile(const std::string& path, size_t max_bytes, const std::string& what) {
  std::string key;
  {
    std::lock_guard<std::mutex> lock(g_pin_mu);
    if (g_pin_depth > 0) {
      key = Key(path);
      const auto it = Pinned().find(key);
      if (it != Pinned().end()) {
        if (it->second.size() > max_bytes) {
          throw IoError(path + ": " + what + " file is " + Size(it->second.size()) +
                        ", more than the " + Size(max_bytes) + " a " + what + " may have");
        }
        return it->second;
      }
    }
  }
  std::string bytes = ReadNow(path, max_bytes, what);
  if (!key.empty() && bytes.size() <= kMaxPinnedBytes) {
    std::lock_guard<std::mutex> lock(g_pin_mu);
    if (g_pin_depth > 0) return Pinned().emplace(key, std::move(bytes)).first->second;
  }
  return bytes;
}

namespace {

std::string ReadNow(const std::string& path, size_t max_bytes, const std::string& what) {
  // Non-blocking open: a FIFO without a writer does not hang here.
  Fd f{open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (f.fd < 0) throw IoError(path + ": cannot open " + what + " file: " + std::strerror(errno));
  struct stat st {};
  if (fstat(f.fd, &st) != 0) throw IoError(path + ": cannot stat: " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw IoError(path + ": is a folder, expected a " + what + " file");
  if (S_ISREG(st.st_mode) && static_cast<size_t>(st.st_size) > max_bytes) {
    throw IoError(path + ": " + what + " file is " + Size(st.st_size) + ", more than the " +
                  Size(max_bytes) + " a " + what + " may have");
  }
  std::string out;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(f.fd, buf, sizeof(buf));
    if (n > 0) {
      out.append(buf, static_cast<size_t>(n));
      if (out.size() > max_bytes) {
        throw IoError(path + ": " + what + " input is more than the " + Size(max_bytes) +
                      " a " + what + " may have (a device or a pipe that does not end?)");
      }
      continue;
    }
    if (n == 0) break;
    if (errno == EINTR) {
      if (InterruptRequested()) throw Interrupted("interrupted while reading " + path);
      continue;
    }
    if (errno == EAGAIN || errno == EWOULDBLOCK) {  // a pipe with nothing yet
      pollfd p{f.fd, POLLIN, 0};
      poll(&p, 1, 100);
      if (InterruptRequested()) throw Interrupted("interrupted while reading " + path);
      continue;
    }
    throw IoError(path + ": cannot read " + what + " file: " + std::strerror(errno));
  }
  return out;
}

}  // namespace

void CheckInputFile(const std::string& path, size_t max_bytes, const std::string& what) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) {
    throw IoError(path + ": cannot open " + what + " file: " + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode)) {
    throw IoError(path + ": is no regular file, expected a " + what + " file");
  }
  if (static_cast<size_t>(st.st_size) > max_bytes) {
    throw IoError(path + ": " + what + " file is " + Size(st.st_size) + ", more than the " +
                  Size(max_bytes) + " a " + what + " may have");
  }
}

}  // namespace ftlab
