// Renders a finished run from its saved states (scenario.yaml + timeseries.csv) to video/frames.
#pragma once

#include <mujoco/mujoco.h>

#include <functional>
#include <string>
#include <vector>

#include "model/arm_model.h"
#include "render/renderer.h"
#include "scenario/scenario.h"
#include "scenario/render_spec.h"

namespace ftlab {

/// A run's time series: column names (with units) and rows.
struct RunSeries {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  /// Index of the column whose name (before "[unit]") is `name`; -1 if absent.
  int Col(const std::string& name) const;
};
/// Reads DIR/timeseries.csv; throws IoError naming the file.
RunSeries ReadRunSeries(const std::string& csv_path);

/// The columns a replay needs (joint positions and velocities, time); throws IoError naming
/// the first one missing.
struct JointColumns {
  explicit JointColumns(const RunSeries& series);
  /// The joints the phases' parts watch (the screw's nut) replay from their columns too.
  void AttachProbes(const Scenario& s, const ArmModel& arm, const RunSeries& series);
  int q[6], qd[6], t;
  std::vector<std::pair<int, int>> probes;  ///< a watched joint's column and qpos address
};
/// Sets d's joints to `row`'s and computes what a picture needs: body, camera and light poses
/// (not collision or constraints).
void ReplayRow(const ArmModel& arm, const JointColumns& c, const std::vector<double>& row,
               mjData* d);

struct RenderOutputs {
  std::string video_path;  ///< "" = no MP4
  std::string frames_dir;  ///< "" = no PNG frames
};

/// The most frames one render makes (9 h at 30 fps): a larger request is refused at once.
constexpr double kMaxFrames = 1e6;

struct RenderStats {
  long frames = 0;
  double render_s = 0.0;  ///< wall time inside the renderer
  double total_s = 0.0;   ///< wall time including encoding
};

/// Frames at video times k/fps, showing the simulation at t_k = k/(fps*slow_motion) (the logged
/// sample at or before it: a run is replayed exactly from its joint states), k = 0 ..
/// round(duration*fps*slow_motion) - 1. Throws RenderError / IoError / ScenarioError.
RenderStats RenderRun(const std::string& run_dir, const RenderSpec& spec,
                      const RenderOutputs& outputs);

/// One picture of a run: the logged sample at or before t (s; the last one if t is past the end).
struct RenderedFrame {
  std::vector<unsigned char> rgb;  ///< width*height*3, rows top-down
  ViewSpec view;                   ///< the camera it was drawn from (presets resolved)
  size_t row = 0;                  ///< the sample's row in timeseries.csv (0 = the first)
};
RenderedFrame RenderFrameAt(const std::string& run_dir, const RenderSpec& spec, double t);

/// Points `camera` at `name`: a preset (side, oblique, path, cell, free, track) or an MJCF
/// camera of m. Throws RenderError if it is both.
void SelectCamera(const mjModel* m, const std::string& name, CameraSpec* camera);

/// What a re-render may change of the scenario's `render:` settings ("" / 0 / false: keep).
struct RenderOverrides {
  std::string camera;
  double fps = 0.0, slow_motion = 0.0;
  int width = 0, height = 0;
  bool no_msaa = false;
};

/// Renders a finished run folder (`ftlab render`, `ftlab.render`): ffmpeg, the camera and the
/// size are checked before anything is drawn. Without `out` it replaces only RUN_DIR/video.mp4
/// (or frames/, with `frames`), whole, under the folder's lock (io/run_folder.h), and updates
/// the manifest for it; with `out` it writes there (an .mp4, or a new folder of frames) and only
/// reads the run folder. *written: the path written. `before_publish` (if set) is called with
/// the stats and the target once the output is whole and before it is renamed into place: an
/// exception there (a report that cannot be written) publishes nothing.
RenderStats RenderRunFolder(
    const std::string& run_dir, const RenderOverrides& overrides, bool frames,
    const std::string& out, std::string* written,
    const std::function<void(const RenderStats&, const std::string&)>& before_publish = nullptr);

}  // namespace ftlab
