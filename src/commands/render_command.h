// `ftlab render` and ftlab.render as library functions: a finished run folder rendered again
// from its saved states. Options are checked once (IsValid), for both front ends.
#pragma once

#include <functional>
#include <string>

#include "render/replay.h"

namespace ftlab {

struct RenderCommandOptions {
  std::string run_dir;        ///< the run folder (scenario.yaml, timeseries.csv)
  RenderOverrides overrides;  ///< camera, fps, slow motion, size, MSAA (0 / "": the scenario's)
  bool frames = false;        ///< PNG frames instead of video.mp4
  std::string out;            ///< write there instead (an .mp4, or a new folder of frames)

  /// True if the options can be run: fps in (0, 1000], slow motion in (0, 1e4], width and
  /// height in (0, 16384] (each 0: the scenario's); else *why (may be null) names the option.
  bool IsValid(std::string* why) const;
};

struct RenderCommandResult {
  RenderStats stats;
  std::string written;  ///< the video or the frames' folder
  /// "rendered N frames to PATH (F fps end to end)".
  std::string BriefReport() const;
};

/// Renders (RenderRunFolder: ffmpeg, the camera and the size checked before anything is drawn,
/// the output published whole). `before_publish`, if set, is called with the result once the
/// output is whole and before it replaces the old one. Throws RenderError for invalid options
/// (IsValid's message).
RenderCommandResult RunRenderCommand(
    const RenderCommandOptions& options,
    const std::function<void(const RenderCommandResult&)>& before_publish = nullptr);

}  // namespace ftlab
