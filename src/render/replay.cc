#include "render/replay.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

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
#include "io/output_path.h"
#include "io/run_folder.h"
#include "render/framing.h"
#include "render/overlays.h"
#include "render/renderer.h"
#include "scenario/run_plan.h"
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
      : scenario_(LoadScenarioForReplay(run_dir + "/scenario.yaml")),
        arm_(ArmModel::Load(scenario_.model)),
        series_(ReadRunSeries(run_dir + "/timeseries.csv")),
        cols_(series_),
        data_(arm_.MakeData()),
        renderer_(arm_.model(), spec.width, spec.height, spec.multisample, spec.shadows,
                  spec.reflections, spec.smooth_textures),
        overlays_(scenario_, arm_, arm_.model(), series_, spec.overlays, spec.force_scale,
                  spec.torque_scale),
        spec_(spec) {
    if (series_.rows.empty()) throw IoError(run_dir + "/timeseries.csv: no samples");
    cols_.AttachProbes(scenario_, arm_, series_);
    scenario_.render.slow_motion = spec.slow_motion;  // the HUD states the video's
    view_ = ResolveView(spec, arm_.model(), data_.get(), arm_, series_, overlays_);
  }

  double duration() const { return scenario_.duration; }
  const RunSeries& series() const { return series_; }
  const ViewSpec& view() const { return view_; }
  const OverlayComposer& overlays() const { return overlays_; }
  const mjData* data() const { return data_.get(); }
  const ArmModel& arm() const { return arm_; }

  const std::vector<unsigned char>& Render(size_t row) {
    const std::vector<double>& r = series_.rows[row];
    mjData* d = data_.get();
    ReplayRow(arm_, cols_, r, d);
    overlays_.Compose(r, d, ViewForward(d), &overlay_);
    return renderer_.Render(d, view_, overlay_, arm_.tcp_site());
  }

  /// The camera's viewing direction in W at d's kinematics.
  Vec3 ViewForward(const mjData* d) const {
    if (view_.fixed_id >= 0) return -Vec3(d->cam_xmat[9 * view_.fixed_id + 2],
                                          d->cam_xmat[9 * view_.fixed_id + 5],
                                          d->cam_xmat[9 * view_.fixed_id + 8]);
    Vec3 f, u, r;
    FreeCameraAxes(view_.free, &f, &u, &r);
    return f;
  }

 private:
  Scenario scenario_;
  ArmModel arm_;
  RunSeries series_;
  JointColumns cols_;
  MjDataPtr data_;
  OffscreenRenderer renderer_;
  OverlayComposer overlays_;
  RenderSpec spec_;
  ViewSpec view_;
  Overlay overlay_;
};

}  // namespace

int RunSeries::Col(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string& n = names[i];
    if (n == name || n.rfind(name + "[", 0) == 0) return static_cast<int>(i);
  }
  return -1;
}

JointColumns::JointColumns(const RunSeries& s) {
  for (int i = 0; i < kArmDof; ++i) {
    q[i] = s.Col("q" + std::to_string(i + 1));
    qd[i] = s.Col("qd" + std::to_string(i + 1));
    if (q[i] < 0 || qd[i] < 0) throw IoError("timeseries.csv: missing joint columns q/qd" + std::to_string(i + 1));
  }
  t = s.Col("t");
  if (t < 0) throw IoError("timeseries.csv: missing the column t");
}

void JointColumns::AttachProbes(const Scenario& s, const ArmModel& arm, const RunSeries& series) {
  const std::vector<ops::PartColumn> columns = ops::PartColumns();
  for (size_t k = 0; k < s.phases.size(); ++k) {
    for (const ProbePlan& p : ResolveProbes(s, arm, k)) {  // as the run planned them
      const int col = series.Col(columns[p.q_slot].name);
      if (col >= 0) probes.push_back({col, p.qpos_adr});
    }
  }
}

void ReplayRow(const ArmModel& arm, const JointColumns& c, const std::vector<double>& r,
               mjData* d) {
  const mjModel* m = arm.model();
  for (int i = 0; i < kArmDof; ++i) {
    d->qpos[arm.qpos_adr(i)] = r[c.q[i]];
    d->qvel[arm.dof_adr(i)] = r[c.qd[i]];
  }
  // A watched joint (the nut) keeps its last logged position outside its phase (NaN there).
  for (const auto& [col, qpos] : c.probes) {
    if (std::isfinite(r[col])) d->qpos[qpos] = r[col];
  }
  d->time = r[c.t];
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_camlight(m, d);
}

RunSeries ReadRunSeries(const std::string& csv_path) {
  // Read whole (about 2.2x its size resident): 1 GiB is hours of a run at the default logging.
  CheckInputFile(csv_path, 1024 * kMiB, "run's timeseries.csv (is this a finished run folder?)");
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
  const double frames_wanted = rp.duration() * spec.fps * spec.slow_motion;
  if (!(frames_wanted <= kMaxFrames)) {
    throw RenderError("render: " + std::to_string(rp.duration()) + " s at " + std::to_string(spec.fps) +
                      " fps and slow motion " + std::to_string(spec.slow_motion) + " is " +
                      std::to_string(frames_wanted) + " frames; expected at most " +
                      std::to_string(kMaxFrames) + " (lower fps or slow_motion)");
  }
  const long n = std::lround(frames_wanted);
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

RenderedFrame RenderFrameAt(const std::string& run_dir, const RenderSpec& spec, double t) {
  Replayer rp(run_dir, spec);
  const int tcol = rp.series().Col("t");
  RenderedFrame f;
  while (f.row + 1 < rp.series().rows.size() && rp.series().rows[f.row + 1][tcol] <= t + 1e-12) ++f.row;
  f.rgb = rp.Render(f.row);
  f.view = rp.view();
  return f;
}

void SelectCamera(const mjModel* m, const std::string& name, CameraSpec* camera) {
  CameraPreset preset;
  const bool is_preset = PresetFromName(name, &preset);
  const bool is_camera = mj_name2id(m, mjOBJ_CAMERA, name.c_str()) >= 0;
  if (is_preset && is_camera) {
    throw RenderError("camera '" + name + "' is both a preset and a camera of the model; set " +
                      "render.camera.preset or render.camera.name in the scenario instead");
  }
  if (is_preset) {
    camera->name.clear();
    camera->preset = preset;
  } else {
    camera->name = name;  // checked (naming the model's cameras and the presets) with the spec
  }
}

RenderStats RenderRunFolder(const std::string& run_dir, const RenderOverrides& o, bool frames,
                            const std::string& out, std::string* written,
                            const std::function<void(const RenderStats&, const std::string&)>& before_publish) {
  // (The overrides' bounds: RenderCommandOptions::IsValid, for every front end.)
  const Scenario s = LoadScenarioForReplay(run_dir + "/scenario.yaml");
  RenderSpec spec = s.render;
  const ArmModel arm = ArmModel::Load(s.model);  // once, for the camera and the size checks
  if (!o.camera.empty()) SelectCamera(arm.model(), o.camera, &spec.camera);
  if (o.fps > 0) spec.fps = o.fps;
  if (o.slow_motion > 0) spec.slow_motion = o.slow_motion;
  if (o.width > 0) spec.width = o.width;
  if (o.height > 0) spec.height = o.height;
  if (o.no_msaa) spec.multisample = false;
  CheckFfmpeg();
  CheckRenderSpec(arm.model(), spec, !frames);
  // The output is made under a temporary name beside its place and appears whole; it replaces
  // only what ftlab made (ClaimOutputFile, the run folder's manifest), decided before rendering.
  std::unique_ptr<FolderLock> lock;
  std::string target = out, fresh;
  if (out.empty()) {
    ClaimOutputFolder(run_dir, {}, "render");  // a real folder, not a link
    lock = std::make_unique<FolderLock>(run_dir, "ftlab render");
    CheckManifest(run_dir);  // a tampered manifest is one line now, not after the video
    target = run_dir + "/" + (frames ? "frames" : "video.mp4");
    struct stat st {};
    if (lstat(target.c_str(), &st) == 0 && !ListedInManifest(run_dir, frames ? "frames" : "video.mp4")) {
      throw IoError(target + ": exists and was not made by ftlab (not in " + run_dir +
                    "/manifest.json); ftlab does not replace it: move it away or give --out");
    }
  } else if (frames) {
    struct stat st {};
    if (lstat(out.c_str(), &st) == 0) {
      throw IoError("render --out " + out + ": exists; frames written with --out need a new folder");
    }
  } else {
    ClaimOutputFile(out, MadeFile::kVideo, "render --out");
  }
  const std::filesystem::path t(target);
  const std::string dir = t.parent_path().empty() ? "." : t.parent_path().string();
  MakeDirectories(dir);
  RemoveStaleTemporaries(dir, "." + t.filename().string() + ".");  // of killed renders
  fresh = dir + "/." + t.filename().string() + "." + std::to_string(getpid()) +
          (frames ? ".partial" : ".partial.mp4");
  RenderOutputs ro;
  (frames ? ro.frames_dir : ro.video_path) = fresh;
  RenderStats st;
  try {
    st = RenderRun(run_dir, spec, ro);
    if (before_publish) before_publish(st, target);  // e.g. the report: a failed write publishes nothing
    if (out.empty()) {
      ReplaceArtifact(dir, t.filename().string(), fresh);
    } else if (frames) {
      if (std::rename(fresh.c_str(), target.c_str()) != 0) {  // checked absent above
        throw IoError(target + ": cannot write: " + std::strerror(errno));
      }
    } else {
      ClaimOutputFile(out, MadeFile::kVideo, "render --out");  // again: it may have changed
      if (std::rename(fresh.c_str(), target.c_str()) != 0) {
        throw IoError(target + ": cannot write: " + std::strerror(errno));
      }
    }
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
