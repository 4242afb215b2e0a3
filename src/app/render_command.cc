// Re-render a finished run from its saved states (ftlab render).
#include "app/cli.h"

#include <cstdio>
#include <memory>
#include <string>

#include "commands/render_command.h"

namespace ftlab::cli {
namespace {

struct RenderCli {
  explicit RenderCli(Shared&) {}
  ftlab::RenderCommandOptions o;  // the options CLI11 fills

  int Run() {
    ftlab::RunRenderCommand(o, [](const ftlab::RenderCommandResult& r) {
      std::fputs(r.BriefReport().c_str(), stdout);
      CheckStandardStreams();  // before the video replaces the old one
    });
    return 0;
  }
};

}  // namespace

Command AddRenderCommand(CLI::App& app, Shared& shared) {
  auto c = std::make_shared<RenderCli>(shared);
  CLI::App* render = app.add_subcommand("render", "Re-render a finished run from its saved states");
  render->add_option("run_dir", c->o.run_dir, "Run folder (with scenario.yaml, timeseries.csv)")->required();
  render->add_option("--camera", c->o.overrides.camera, "A camera preset (side, oblique, path, cell, free, track) or an MJCF camera (default: the scenario's)");
  render->add_option("--fps", c->o.overrides.fps, "Frames per second (at most 1000, as render.fps)")
      ->check(NumberIn(0, 1000, true, false));
  render->add_option("--slowmo", c->o.overrides.slow_motion, "Slow-motion factor (at most 1e4, as render.slow_motion)")
      ->check(NumberIn(0, 1e4, true, false));
  render->add_option("--width", c->o.overrides.width, "Width (pixels)")->check(kPixels);
  render->add_option("--height", c->o.overrides.height, "Height (pixels)")->check(kPixels);
  render->add_flag("--no-msaa", c->o.overrides.no_msaa, "Disable 4x multisampling");
  render->add_flag("--frames", c->o.frames, "Write PNG frames instead of video.mp4");
  render->add_option("--out", c->o.out,
                     "Write the video (a .mp4 file) or the frames (a folder) there instead of "
                     "into the run folder, which is then only read");
  return {render, [c] { return c->Run(); }};
}

}  // namespace ftlab::cli
