#include "render/replay.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "common/allocator.h"
#include "common/progress.h"
#include "io/atomic_file.h"
#include "io/input_file.h"
#include "io/run_folder.h"
#include "render/renderer.h"
#include "common/interrupt.h"
#include "render/video.h"
#include "scenario/scenario.h"
#include "model/arm_state.h"

namespace ftlab {
namespace {

using Clock = std::chrono::steady_clock;

// Replays logged rows into an mjData and renders them.
class Replayer {
 public:
  Replayer(const std::string& run_dir, const RenderSpec& spec)
      : scenario_(LoadScenario(run_dir + "/scenario.yaml")),
        arm_(ArmModel::Load(scenario_.model)),
        series_(ReadRunSeries(run_dir + "/timeseries.csv")),
        data_(arm_.MakeData()),
        renderer_(arm_.model(), spec.width, spec.height, spec.multisample, spec.shadows,
                  spec.reflections, spec.smooth_textures),
        spec_(spec) {
    for (int i = 0; i < kArmDof; ++i) {
      q_[i] = series_.Col("q" + std::to_string(i + 1));
      qd_[i] = series_.Col("qd" + std::to_string(i + 1));
      if (q_[i] < 0 || qd_[i] < 0) throw IoError(run_dir + "/timeseries.csv: missing joint columns");
    }
    for (int a = 0; a < 3; ++a) {
      const char* ax[3] = {"x", "y", "z"};
      F_r_[a] = series_.Col(std::string("F_r") + ax[a]);
      F_p_[a] = series_.Col(std::string("F_p") + ax[a]);
      T_r_[a] = series_.Col(std::string("T_r") + ax[a]);
      T_p_[a] = series_.Col(std::string("T_p") + ax[a]);
    }
    t_ = series_.Col("t");
    phase_ = series_.Col("phase");
    if (series_.rows.empty()) throw IoError(run_dir + "/timeseries.csv: no samples");
  }

  double duration() const { return scenario_.duration; }
  const RunSeries& series() const { return series_; }

  const std::vector<unsigned char>& Render(size_t row) {
    const std::vector<double>& r = series_.rows[row];
    mjData* d = data_.get();
    for (int i = 0; i < kArmDof; ++i) {
      d->qpos[arm_.qpos_adr(i)] = r[q_[i]];
      d->qvel[arm_.dof_adr(i)] = r[qd_[i]];
    }
    d->time = r[t_];
    // Poses of bodies, cameras and lights are all a picture needs (not collision or constraints).
    mj_kinematics(arm_.model(), d);
    mj_comPos(arm_.model(), d);
    mj_camlight(arm_.model(), d);
    Overlay ov;
    if (spec_.overlays && F_r_[0] >= 0 && std::isfinite(r[F_r_[0]])) {
      const Mat3 R_WB = BodyRotation(d, arm_.base_body());
      auto v = [&](const int* c) { return Vec3(R_WB * Vec3(r[c[0]], r[c[1]], r[c[2]])); };
      ov.has_force = true;
      ov.F_measured = v(F_r_);
      ov.F_commanded = v(F_p_);
      ov.T_measured = v(T_r_);
      ov.T_commanded = v(T_p_);
      const Vec3 dF = ov.F_commanded - ov.F_measured, dT = ov.T_commanded - ov.T_measured;
      char buf[256];
      std::snprintf(buf, sizeof(buf), "|F| %.3f N\n|dF| %.3f N\n|T| %.4f N*m\n|dT| %.4f N*m",
                    ov.F_measured.norm(), dF.norm(), ov.T_measured.norm(), dT.norm());
      ov.hud_right = buf;
    }
    if (spec_.overlays) {
      const int k = static_cast<int>(r[phase_]);
      const std::string name = k >= 0 && k < static_cast<int>(scenario_.phases.size())
                                   ? scenario_.phases[k].name : "";
      char buf[256];
      std::snprintf(buf, sizeof(buf), "t = %.4f s  (x%g slower)\nphase: %s", r[t_],
                    spec_.slow_motion, name.c_str());
      ov.hud_left = buf;
    }
    return renderer_.Render(d, spec_.camera, ov, arm_.tcp_site());
  }

  int width() const { return spec_.width; }
  int height() const { return spec_.height; }

 private:
  Scenario scenario_;
  ArmModel arm_;
  RunSeries series_;
  MjDataPtr data_;
  OffscreenRenderer renderer_;
  RenderSpec spec_;
  int q_[6], qd_[6], F_r_[3], F_p_[3], T_r_[3], T_p_[3], t_ = 0, phase_ = 1;
};

}  // namespace

int RunSeries::Col(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string& n = names[i];
    if (n == name || n.rfind(name + "[", 0) == 0) return static_cast<int>(i);
  }
  return -1;
}

RunSeries ReadRunSeries(const std::string& csv_path) {
  CheckInputFile(csv_path, 8192 * kMiB, "run's timeseries.csv (is this a finished run folder?)");
  std::ifstream in(csv_path);
  if (!in) throw IoError(csv_path + ": cannot open (is this a finished run folder?)");
  RunSeries s;
  std::string line;
  if (!std::getline(in, line)) throw IoError(csv_path + ": empty");
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) s.names.push_back(c);
  while (std::getline(in, line)) {
    if (s.rows.size() % 512 == 0 && InterruptRequested()) {
      throw Interrupted("interrupted while reading " + csv_path);
    }
    std::vector<double> row;
    row.reserve(s.names.size());
    const char* p = line.c_str();
    char* end = nullptr;
    while (*p) {
      row.push_back(std::strtod(p, &end));
      p = *end == ',' ? end + 1 : end;
      if (end == p && *p) break;
    }
    if (row.size() != s.names.size()) throw IoError(csv_path + ": malformed row");
    s.rows.push_back(std::move(row));
  }
  return s;
}

RenderStats RenderRun(const std::string& run_dir, const RenderSpec& spec,
                      const RenderOutputs& outputs) {
  if (!(spec.fps > 0) || !(spec.slow_motion > 0)) throw IoError("fps and slow motion must be > 0");
  const auto start = Clock::now();
  KeepLargeAllocationsInHeap();  // llvmpipe's per-frame blocks: no page faults each frame
  Replayer rp(run_dir, spec);
  if (InterruptRequested()) throw Interrupted("rendering interrupted before the first frame");
  std::unique_ptr<FfmpegWriter> video, frames;
  if (!outputs.video_path.empty()) {
    video = std::make_unique<FfmpegWriter>(FfmpegWriter::Kind::kMp4, outputs.video_path,
                                           spec.width, spec.height, spec.fps);
  }
  if (!outputs.frames_dir.empty()) {
    frames = std::make_unique<FfmpegWriter>(FfmpegWriter::Kind::kPngFrames, outputs.frames_dir,
                                            spec.width, spec.height, spec.fps);
  }
  RenderStats st;
  const long n = std::lround(rp.duration() * spec.fps * spec.slow_motion);
  const int tcol = rp.series().Col("t");
  size_t row = 0;
  Progress progress("video", n);  // on a terminal only
  for (long k = 0; k < n; ++k) {
    const double t = k / (spec.fps * spec.slow_motion);
    while (row + 1 < rp.series().rows.size() && rp.series().rows[row + 1][tcol] <= t + 1e-12) ++row;
    const auto r0 = Clock::now();
    const std::vector<unsigned char>& img = rp.Render(row);
    st.render_s += std::chrono::duration<double>(Clock::now() - r0).count();
    if (video) video->Push(img);
    if (frames) frames->Push(img);
    ++st.frames;
    progress.Tick();
    if (InterruptRequested()) throw Interrupted("rendering interrupted at frame " + std::to_string(k + 1));
  }
  progress.Done();
  if (video) video->Finish();
  if (frames) frames->Finish();
  st.total_s = std::chrono::duration<double>(Clock::now() - start).count();
  return st;
}

std::vector<unsigned char> RenderFinalFrame(const std::string& run_dir, const RenderSpec& spec) {
  Replayer rp(run_dir, spec);
  return rp.Render(rp.series().rows.size() - 1);
}

RenderStats RenderRunFolder(const std::string& run_dir, const RenderOverrides& o, bool frames,
                            const std::string& out, std::string* written) {
  const Scenario s = LoadScenario(run_dir + "/scenario.yaml");
  RenderSpec spec = s.render;
  if (!o.camera.empty()) spec.camera.name = o.camera;
  if (o.fps > 0) spec.fps = o.fps;
  if (o.slow_motion > 0) spec.slow_motion = o.slow_motion;
  if (o.width > 0) spec.width = o.width;
  if (o.height > 0) spec.height = o.height;
  if (o.no_msaa) spec.multisample = false;
  CheckFfmpeg();
  CheckRenderSpec(ArmModel::Load(s.model).model(), spec, !frames);
  // The output is made under a temporary name beside its place and appears whole.
  std::unique_ptr<FolderLock> lock;
  std::string target = out, fresh;
  if (out.empty()) {
    lock = std::make_unique<FolderLock>(run_dir, "ftlab render");
    target = run_dir + "/" + (frames ? "frames" : "video.mp4");
  } else if (frames && std::filesystem::exists(out)) {
    throw IoError(out + ": exists; frames written with --out need a new folder");
  }
  const std::filesystem::path t(target);
  const std::string dir = t.parent_path().empty() ? "." : t.parent_path().string();
  MakeDirectories(dir);
  fresh = dir + "/." + t.filename().string() + "." + std::to_string(getpid()) +
          (frames ? ".partial" : ".partial.mp4");
  RenderOutputs ro;
  (frames ? ro.frames_dir : ro.video_path) = fresh;
  RenderStats st;
  try {
    st = RenderRun(run_dir, spec, ro);
    ReplaceArtifact(dir, t.filename().string(), fresh);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove_all(fresh, ec);
    throw;
  }
  if (lock) UpdateManifest(run_dir, {t.filename().string()});
  *written = target;
  return st;
}

}  // namespace ftlab
