// Rendering benchmark: 640x480 render-only and end-to-end (render + H.264 encode) frame rates,
// MSAA off and 4x, on a finished run, printed with their ratio in one run. After a warm-up
// render, each rate is the best of --repeat alternating measurements (this machine is shared).
//   ftlab_bench_render RUN_DIR [--video-seconds 10] [--repeat 3]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>

#include "common/allocator.h"
#include "render/replay.h"
#include "scenario/scenario.h"

int main(int argc, char** argv) {
  std::string run_dir;
  double seconds = 10.0;
  int repeat = 3;
  CLI::App app{"ftlab rendering benchmark"};
  app.add_option("run_dir", run_dir, "A finished run folder")->required();
  app.add_option("--video-seconds", seconds, "Video length per measurement (s at 30 fps)");
  app.add_option("--repeat", repeat, "Measurements per rate (the best counts)")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  ftlab::KeepLargeAllocationsInHeap();  // as the ftlab CLI does
  const ftlab::Scenario s = ftlab::LoadScenario(run_dir + "/scenario.yaml");
  std::printf("%-10s %14s %14s %10s\n", "MSAA", "render fps", "end-to-end fps", "ratio");
  for (bool msaa : {false, true}) {
    ftlab::RenderSpec spec = s.render;
    spec.width = 640;
    spec.height = 480;
    spec.multisample = msaa;
    spec.fps = 30;
    spec.slow_motion = seconds / s.duration;  // the run stretched to `seconds` of video
    ftlab::RenderOutputs out;
    out.video_path = "/tmp/ftlab_bench_render.mp4";
    {  // warm-up (llvmpipe compiles its shaders)
      ftlab::RenderSpec w = spec;
      w.slow_motion = 1.0 / s.duration;
      ftlab::RenderRun(run_dir, w, {});
    }
    double fps_only = 0, fps_both = 0, load = 0;
    for (int r = 0; r < repeat; ++r) {
      const auto only = ftlab::RenderRun(run_dir, spec, {});
      const auto both = ftlab::RenderRun(run_dir, spec, out);
      // Steady-state rates: the one-time load (scenario, model, CSV) is left out of both.
      load = only.total_s - only.render_s;
      fps_only = std::max(fps_only, only.frames / only.render_s);
      fps_both = std::max(fps_both, both.frames / (both.total_s - load));
    }
    std::printf("%-10s %14.1f %14.1f %10.2f   (one-time load %.2f s)\n", msaa ? "4x" : "off",
                fps_only, fps_both, fps_both / fps_only, load);
  }
  std::remove("/tmp/ftlab_bench_render.mp4");
  return 0;
}
