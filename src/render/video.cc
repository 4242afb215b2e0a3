#include "render/video.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "io/atomic_file.h"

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

FfmpegWriter::FfmpegWriter(Kind kind, const std::string& path, int width, int height, double fps)
    : kind_(kind), path_(path), frame_bytes_(static_cast<size_t>(width) * height * 3) {
  const std::string ffmpeg = FindProgram("ffmpeg");
  if (ffmpeg.empty()) {
    throw IoError("ffmpeg not found on PATH: video and frames need it (Debian package ffmpeg; "
                  "scripts/setup.sh installs it)");
  }
  std::ostringstream cmd;
  cmd << "'" << ffmpeg << "' -hide_banner -loglevel error -y -f rawvideo -pix_fmt rgb24 -s "
      << width << "x" << height << " -framerate " << fps << " -i - ";
  if (kind == Kind::kMp4) {
    tmp_path_ = path + ".partial.mp4";
    cmd << "-c:v libx264 -preset ultrafast -crf 18 -threads 1 -pix_fmt yuv420p -f mp4 '" << tmp_path_ << "'";
  } else {
    MakeDirectories(path);
    cmd << "-f image2 '" << path << "/frame_%05d.png'";
  }
  pipe_ = popen(cmd.str().c_str(), "w");
  if (!pipe_) throw IoError("cannot start ffmpeg for " + path);
  worker_ = std::thread(&FfmpegWriter::Worker, this);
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
    if (pipe_) pclose(pipe_);
    if (!tmp_path_.empty()) std::remove(tmp_path_.c_str());
  }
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
  const int status = pclose(pipe_);
  pipe_ = nullptr;
  finished_ = true;
  if (failed_ || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    if (!tmp_path_.empty()) std::remove(tmp_path_.c_str());
    throw IoError(path_ + ": ffmpeg failed while encoding");
  }
  if (!tmp_path_.empty()) std::filesystem::rename(tmp_path_, path_);
}

}  // namespace ftlab
