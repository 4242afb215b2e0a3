// Re-render a finished run from its saved states (ftlab render).
#include "app/cli.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "render/replay.h"

namespace ftlab::cli {
namespace {

struct RenderCli {
  explicit RenderCli(Shared&) {}
  std::string render_dir;
  ftlab::RenderOverrides o;  // the overrides CLI11 fills
  bool frames = false;
  std::string render_out;

  int Run() {
    std::string written;
    ftlab::RenderRunFolder(render_dir, o, frames, render_out, &written,
                           [](const ftlab::RenderStats& st, const std::string& target) {
                             std::printf("rendered %ld frames to %s (%.0f fps end to end)\n",
                                         st.frames, target.c_str(),
                                         st.frames / std::max(st.total_s, 1e-9));
                             CheckStandardStreams();  // before the video replaces the old one
                           });
    return 0;
  }
};

}  // namespace

Command AddRenderCommand(CLI::App& app, Shared& shared) {
  auto c = std::make_shared<RenderCli>(shared);
  CLI::App* render = app.add_subcommand("render", "Re-render a finished run from its saved states");
  render->add_option("run_dir", c->render_dir, "Run folder (with scenario.yaml, timeseries.csv)")->required();
  render->add_option("--camera", c->o.camera, "A camera preset (side, oblique, path, cell, free, track) or an MJCF camera (default: the scenario's)");
  render->add_option("--fps", c->o.fps, "Frames per second (at most 1000, as render.fps)")
      ->check(NumberIn(0, 1000, true, false));
  render->add_option("--slowmo", c->o.slow_motion, "Slow-motion factor (at most 1e4, as render.slow_motion)")
      ->check(NumberIn(0, 1e4, true, false));
  render->add_option("--width", c->o.width, "Width (pixels)")->check(kPixels);
  render->add_option("--height", c->o.height, "Height (pixels)")->check(kPixels);
  render->add_flag("--no-msaa", c->o.no_msaa, "Disable 4x multisampling");
  render->add_flag("--frames", c->frames, "Write PNG frames instead of video.mp4");
  render->add_option("--out", c->render_out,
                     "Write the video (a .mp4 file) or the frames (a folder) there instead of "
                     "into the run folder, which is then only read");
  return {render, [c] { return c->Run(); }};
}

}  // namespace ftlab::cli
