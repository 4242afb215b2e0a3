// Frame sinks: H.264/yuv420p MP4 or PNG frames, encoded by the ffmpeg program on its own thread.
#pragma once

#include <sys/types.h>

#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace ftlab {

/// Full path of `program` on PATH, or "" if absent.
std::string FindProgram(const std::string& program);
/// Throws IoError unless ffmpeg is on PATH (video and frames need it): checked before a run.
void CheckFfmpeg();

/// "" if `path` is a complete MP4 (an ftyp box first, a moov and an mdat, boxes ending exactly at
/// the end of the file), else what is wrong (one line naming the file).
std::string CheckMp4File(const std::string& path);

/// Streams RGB frames to `ffmpeg`, which writes `path` (an .mp4: libx264, yuv420p, constant frame
/// rate; or a folder: frame_00000.png, ...). Frames are queued (bounded) and written by a worker
/// thread, so rendering and encoding overlap. The MP4 appears under its name only after Finish()
/// succeeds. Throws IoError if ffmpeg is missing or fails.
class FfmpegWriter {
 public:
  enum class Kind { kMp4, kPngFrames };
  FfmpegWriter(Kind kind, const std::string& path, int width, int height, double fps);
  ~FfmpegWriter();
  FfmpegWriter(const FfmpegWriter&) = delete;
  FfmpegWriter& operator=(const FfmpegWriter&) = delete;

  void Push(const std::vector<unsigned char>& rgb);  ///< width*height*3 bytes, top-down
  void Finish();
  long frames() const { return pushed_; }

 private:
  void Worker();
  int Close();  ///< closes the pipe, waits for ffmpeg; its wait status
  Kind kind_;
  std::string path_, tmp_path_;
  size_t frame_bytes_;
  std::FILE* pipe_ = nullptr;
  pid_t pid_ = -1;
  int log_fd_ = -1;
  std::thread worker_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::vector<unsigned char>> queue_;
  bool closing_ = false, failed_ = false, finished_ = false;
  long pushed_ = 0;
};

}  // namespace ftlab
