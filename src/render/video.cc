#include "render/video.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "io/atomic_file.h"
#include "io/output_path.h"

extern char** environ;

namespace ftlab {

std::string FindProgram(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(ss, dir, ':');) {
    const std::string full = dir + "/" + program;
    if (!dir.empty() && access(full.c_str(), X_OK) == 0) return full;
  }
  return "";
}

void CheckFfmpeg() {
  if (FindProgram("ffmpeg").empty()) {
    throw IoError("ffmpeg not found on PATH: video and frames need it (Debian package ffmpeg; "
                  "scripts/setup.sh installs it)");
  }
}

namespace {

// The ffmpeg arguments: raw RGB frames on stdin; the MP4 with ftlab's handler name (how a later
// render knows the file is ftlab's to replace); -xerror: an error while writing (a full disk at
// the trailer) ends ffmpeg with a failure status instead of exit 0 and a broken file.
std::vector<std::string> FfmpegArgs(const std::string& ffmpeg, FfmpegWriter::Kind kind,
                                    const std::string& out, int width, int height, double fps) {
  std::ostringstream size, rate;
  size << width << "x" << height;
  rate.precision(17);
  rate << fps;
  std::vector<std::string> a = {ffmpeg, "-nostdin", "-hide_banner", "-loglevel", "error", "-xerror",
                                "-y", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", size.str(),
                                "-framerate", rate.str(), "-i", "-"};
  if (kind == FfmpegWriter::Kind::kMp4) {
    for (const char* x : {"-c:v", "libx264", "-preset", "ultrafast", "-crf", "18", "-threads", "1",
                          "-pix_fmt", "yuv420p", "-metadata:s:v:0"}) {
      a.push_back(x);
    }
    a.push_back(std::string("handler_name=") + kVideoHandler);
    a.insert(a.end(), {"-f", "mp4", out});
  } else {
    a.insert(a.end(), {"-f", "image2", out + "/frame_%05d.png"});
  }
  return a;
}

// The last non-empty line ffmpeg wrote to its error log (fd), for the one-line diagnostic.
std::string LastLine(int fd) {
  std::string text;
  char buf[4096];
  for (off_t at = 0;;) {
    const ssize_t n = pread(fd, buf, sizeof(buf), at);
    if (n <= 0) break;
    text.append(buf, static_cast<size_t>(n));
    at += n;
    if (text.size() > (1u << 20)) text.erase(0, text.size() - 8192);
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) text.pop_back();
  const size_t nl = text.find_last_of('\n');
  return nl == std::string::npos ? text : text.substr(nl + 1);
}

bool FsyncPath(const std::string& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = fsync(fd) == 0;
  close(fd);
  return ok;
}

uint64_t BigEndian(const unsigned char* p, int n) {
  uint64_t v = 0;
  for (int i = 0; i < n; ++i) v = (v << 8) | p[i];
  return v;
}

}  // namespace

std::string CheckMp4File(const std::string& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return path + ": cannot open: " + std::strerror(errno);
  struct stat st {};
  fstat(fd, &st);
  const uint64_t size = static_cast<uint64_t>(st.st_size);
  bool ftyp = false, moov = false, mdat = false;
  uint64_t at = 0;
  std::string problem;
  while (at < size && problem.empty()) {
    unsigned char h[16];
    if (size - at < 8 || pread(fd, h, 8, static_cast<off_t>(at)) != 8) {
      problem = "a truncated box header at byte " + std::to_string(at);
      break;
    }
    uint64_t box = BigEndian(h, 4);
    const std::string type(reinterpret_cast<const char*>(h + 4), 4);
    if (box == 1) {
      if (pread(fd, h + 8, 8, static_cast<off_t>(at + 8)) != 8) {
        problem = "a truncated box header at byte " + std::to_string(at);
        break;
      }
      box = BigEndian(h + 8, 8);
    } else if (box == 0) {
      box = size - at;
    }
    if (box < 8 || box > size - at) {
      problem = "box '" + type + "' at byte " + std::to_string(at) + " runs past the end";
      break;
    }
    if (at == 0 && type != "ftyp") problem = "no ftyp box first";
    ftyp = ftyp || type == "ftyp";
    moov = moov || type == "moov";
    mdat = mdat || type == "mdat";
    at += box;
  }
  close(fd);
  if (problem.empty() && !(ftyp && moov && mdat)) {
    problem = std::string("no ") + (!ftyp ? "ftyp" : !moov ? "moov (index: the trailer was not written)" : "mdat") + " box";
  }
  return problem.empty() ? "" : path + ": not a complete MP4: " + problem;
}

FfmpegWriter::FfmpegWriter(Kind kind, const std::string& path, int width, int height, double fps)
    : kind_(kind), path_(path), frame_bytes_(static_cast<size_t>(width) * height * 3) {
  const std::string ffmpeg = FindProgram("ffmpeg");
  if (ffmpeg.empty()) {
    throw IoError("ffmpeg not found on PATH: video and frames need it (Debian package ffmpeg; "
                  "scripts/setup.sh installs it)");
  }
  std::string out = path;
  if (kind == Kind::kMp4) {
    tmp_path_ = path + ".partial.mp4";
    out = tmp_path_;
  } else {
    MakeDirectories(path);
  }
  // ffmpeg's errors go to an unnamed file of ours (read after it ends), its stdin is our pipe;
  // the arguments are passed as they are (no shell: any character in a path is safe).
  log_fd_ = open("/tmp", O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (log_fd_ < 0) {
    char name[] = "/tmp/ftlab-ffmpeg-XXXXXX";
    log_fd_ = mkostemp(name, O_CLOEXEC);
    if (log_fd_ >= 0) unlink(name);
  }
  int fds[2];
  if (log_fd_ < 0 || pipe2(fds, O_CLOEXEC) != 0) {
    throw IoError("cannot start ffmpeg for " + path + ": " + std::strerror(errno));
  }
  const std::vector<std::string> args = FfmpegArgs(ffmpeg, kind, out, width, height, fps);
  std::vector<char*> argv;
  for (const auto& x : args) argv.push_back(const_cast<char*>(x.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[0], 0);
  posix_spawn_file_actions_adddup2(&fa, log_fd_, 1);
  posix_spawn_file_actions_adddup2(&fa, log_fd_, 2);
  const int err = posix_spawn(&pid_, ffmpeg.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(fds[0]);
  if (err != 0) {
    close(fds[1]);
    throw IoError("cannot start ffmpeg for " + path + ": " + std::strerror(err));
  }
  pipe_ = fdopen(fds[1], "w");
  if (!pipe_) {
    close(fds[1]);
    throw IoError("cannot start ffmpeg for " + path);
  }
  worker_ = std::thread(&FfmpegWriter::Worker, this);
}

int FfmpegWriter::Close() {
  if (pipe_) std::fclose(pipe_);
  pipe_ = nullptr;
  int status = -1;
  if (pid_ > 0) {
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
  }
  return status;
}

FfmpegWriter::~FfmpegWriter() {
  if (!finished_) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      closing_ = true;
      queue_.clear();  // abandoned (an error or an interrupt): the frames not yet sent are dropped
    }
    cv_.notify_all();
    if (worker_.joinable()) worker_.join();
    Close();
    if (!tmp_path_.empty()) std::remove(tmp_path_.c_str());
  }
  if (log_fd_ >= 0) close(log_fd_);
}

void FfmpegWriter::Worker() {
  while (true) {
    std::vector<unsigned char> frame;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [&] { return !queue_.empty() || closing_; });
      if (queue_.empty()) return;
      frame = std::move(queue_.front());
      queue_.pop_front();
    }
    cv_.notify_all();
    if (!failed_ && std::fwrite(frame.data(), 1, frame.size(), pipe_) != frame.size()) failed_ = true;
  }
}

void FfmpegWriter::Push(const std::vector<unsigned char>& rgb) {
  if (rgb.size() != frame_bytes_) throw IoError(path_ + ": frame size mismatch");
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [&] { return queue_.size() < 8; });  // bounded: memory stays flat
  queue_.push_back(rgb);
  ++pushed_;
  lock.unlock();
  cv_.notify_all();
}

void FfmpegWriter::Finish() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    closing_ = true;
  }
  cv_.notify_all();
  worker_.join();
  const bool flushed = std::fflush(pipe_) == 0;
  const int status = Close();
  finished_ = true;
  // Done only when done: ffmpeg's status, the frames all taken, no error in its log, the file
  // complete (an MP4's boxes end at its end, its index written) and on the disk (fsync).
  std::string problem;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    problem = WIFSIGNALED(status) ? "ffmpeg was killed by signal " + std::to_string(WTERMSIG(status))
                                  : "ffmpeg failed (exit " + std::to_string(WEXITSTATUS(status)) + ")";
  } else if (failed_ || !flushed) {
    problem = "ffmpeg did not take every frame";
  } else if (!LastLine(log_fd_).empty()) {
    problem = "ffmpeg reported an error";
  }
  const std::string said = LastLine(log_fd_);
  if (problem.empty() && kind_ == Kind::kMp4) problem = CheckMp4File(tmp_path_);
  if (problem.empty() && kind_ == Kind::kMp4 && !FsyncPath(tmp_path_)) problem = "cannot sync it to disk";
  if (problem.empty() && kind_ == Kind::kPngFrames) {
    long n = 0;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(path_, ec)) {
      if (!FsyncPath(e.path().string())) problem = e.path().string() + ": cannot sync it to disk";
      ++n;
    }
    if (problem.empty() && n != pushed_) {
      problem = std::to_string(n) + " frames written of " + std::to_string(pushed_);
    }
  }
  if (!problem.empty()) {
    if (!tmp_path_.empty()) std::remove(tmp_path_.c_str());
    throw IoError(path_ + ": " + problem + (said.empty() ? "" : ": " + said) + " (nothing published)");
  }
  if (!tmp_path_.empty() && std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp_path_.c_str());
    throw IoError(path_ + ": cannot rename into place: " + std::strerror(err));
  }
}

}  // namespace ftlab
