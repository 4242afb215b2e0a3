// Renders a finished run from its saved states (scenario.yaml + timeseries.csv) to video/frames.
#pragma once

#include <string>
#include <vector>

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

struct RenderOutputs {
  std::string video_path;  ///< "" = no MP4
  std::string frames_dir;  ///< "" = no PNG frames
};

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

/// The run's last logged state rendered to an RGB image (for tests and the README figure).
std::vector<unsigned char> RenderFinalFrame(const std::string& run_dir, const RenderSpec& spec);

}  // namespace ftlab
