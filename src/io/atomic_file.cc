#include "io/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

namespace ftlab {

namespace {

// A temporary name no other writer uses (this process's id and a counter): two writers of one
// path each write their own file, and the last rename wins with a whole file.
std::string TemporaryName(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  return path + "." + std::to_string(getpid()) + "-" + std::to_string(counter++) + ".partial";
}

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_path_(TemporaryName(path_)) {
  file_ = std::fopen(tmp_path_.c_str(), "wb");
  if (!file_) throw IoError(tmp_path_ + ": cannot create: " + std::strerror(errno));
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 16);
}

AtomicFile::~AtomicFile() {
  if (file_) {
    std::fclose(file_);
    std::remove(tmp_path_.c_str());
  }
}

void AtomicFile::Write(const char* data, size_t size) {
  if (std::fwrite(data, 1, size, file_) != size) {
    throw IoError(tmp_path_ + ": write failed: " + std::strerror(errno));
  }
}

void AtomicFile::Commit() {
  if (!file_) throw IoError(path_ + ": committed twice");
  const bool ok = std::fflush(file_) == 0 && fsync(fileno(file_)) == 0;
  const int err = errno;
  std::fclose(file_);
  file_ = nullptr;
  if (!ok) {
    std::remove(tmp_path_.c_str());
    throw IoError(tmp_path_ + ": write failed: " + std::strerror(err));
  }
  // The last guard: a device, FIFO, socket, folder or link at the path is never replaced.
  struct stat st {};
  if (lstat(path_.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    std::remove(tmp_path_.c_str());
    throw IoError(path_ + ": is no regular file (a link, folder, device, FIFO or socket); ftlab "
                  "replaces only regular files it made");
  }
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    const int rename_err = errno;
    std::remove(tmp_path_.c_str());
    throw IoError(path_ + ": cannot rename into place: " + std::strerror(rename_err));
  }
}

void WriteFileAtomic(const std::string& path, const std::string& contents) {
  AtomicFile f(path);
  f.Write(contents);
  f.Commit();
}

void MakeDirectories(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(dir + ": cannot create directory: " + ec.message());
}

}  // namespace ftlab
