#include "common/progress.h"

#include <unistd.h>

#include <cmath>

namespace ftlab {

Progress::Progress(std::string label, long total, std::FILE* out)
    : Progress(std::move(label), total, out, out && isatty(fileno(out))) {}

Progress::Progress(std::string label, long total, std::FILE* out, bool enabled)
    : label_(std::move(label)), total_(total), out_(out), enabled_(enabled && out) {
  start_ = last_draw_ = std::chrono::steady_clock::now();
}

std::string Progress::Line(const std::string& label, long done, long total, double elapsed_s) {
  char buf[160];
  const double rate = elapsed_s > 0 ? done / elapsed_s : 0.0;
  const int pct = total > 0 ? static_cast<int>(std::floor(100.0 * done / total)) : 100;
  int n = std::snprintf(buf, sizeof(buf), "%s %ld/%ld (%d%%) %.3g/s", label.c_str(), done, total,
                        pct, rate);
  if (done < total && rate > 0) {
    std::snprintf(buf + n, sizeof(buf) - n, " ETA %.1f s", (total - done) / rate);
  } else if (done >= total) {
    std::snprintf(buf + n, sizeof(buf) - n, " in %.1f s", elapsed_s);
  }
  return buf;
}

void Progress::Tick(long n) {
  std::lock_guard<std::mutex> lock(mu_);
  done_ += n;
  if (!enabled_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(200) || done_ >= total_) return;  // Done() ends it
  last_draw_ = now;
  Draw(false);
}

void Progress::Done() {
  std::lock_guard<std::mutex> lock(mu_);
  if (finished_) return;
  finished_ = true;
  if (enabled_) Draw(true);
}

void Progress::Draw(bool final) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(out_, "\r\033[K%s%s", Line(label_, done_, total_, elapsed).c_str(), final ? "\n" : "");
  std::fflush(out_);
}

}  // namespace ftlab
