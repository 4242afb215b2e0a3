// Rendering benchmark: 640x480 render-only and end-to-end (render + H.264 encode) frame rates,
// MSAA off and 4x, on a finished run, printed with their ratio in one run; then the contact
// overlays (arrows at the contact, loads, marker, legend; the default) against the earlier TCP
// overlays (`render.overlays: tcp`), each rate's ratio measured in the same run. After a warm-up
// render, each rate is the best of --repeat alternating measurements (this machine is shared).
//   ftlab_bench_render RUN_DIR [--video-seconds 10] [--repeat 3]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <vector>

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
  struct Rates {
    double only = 0, both = 0, load = 0;
  };
  // Best-of-repeat render-only and end-to-end rates of the styles, measured alternately.
  auto measure = [&](bool msaa, const std::vector<ftlab::OverlayStyle>& styles) {
    std::vector<Rates> rates(styles.size());
    std::vector<ftlab::RenderSpec> specs;
    for (ftlab::OverlayStyle style : styles) {
      ftlab::RenderSpec spec = s.render;
      spec.width = 640;
      spec.height = 480;
      spec.multisample = msaa;
      spec.overlays = style;
      spec.fps = 30;
      spec.slow_motion = seconds / s.duration;  // the run stretched to `seconds` of video
      ftlab::RenderSpec w = spec;               // warm-up (llvmpipe compiles its shaders)
      w.slow_motion = 1.0 / s.duration;
      ftlab::RenderRun(run_dir, w, {});
      specs.push_back(spec);
    }
    ftlab::RenderOutputs out;
    out.video_path = "/tmp/ftlab_bench_render.mp4";
    for (int r = 0; r < repeat; ++r) {
      for (size_t k = 0; k < specs.size(); ++k) {
        const auto only = ftlab::RenderRun(run_dir, specs[k], {});
        const auto both = ftlab::RenderRun(run_dir, specs[k], out);
        // Steady-state rates: the one-time load (scenario, model, CSV, framing) is left out.
        rates[k].load = only.total_s - only.render_s;
        rates[k].only = std::max(rates[k].only, only.frames / only.render_s);
        rates[k].both = std::max(rates[k].both, both.frames / (both.total_s - rates[k].load));
      }
    }
    return rates;
  };
  std::printf("%-10s %14s %14s %10s\n", "MSAA", "render fps", "end-to-end fps", "ratio");
  std::vector<Rates> off;
  for (bool msaa : {false, true}) {
    const Rates r = measure(msaa, {s.render.overlays})[0];
    std::printf("%-10s %14.1f %14.1f %10.2f   (one-time load %.2f s)\n", msaa ? "4x" : "off",
                r.only, r.both, r.both / r.only, r.load);
  }
  std::printf("\noverlays (MSAA off)   render fps   end-to-end fps\n");
  const auto styles = measure(false, {ftlab::OverlayStyle::kContact, ftlab::OverlayStyle::kTcp});
  std::printf("contact (default)   %12.1f %16.1f\n", styles[0].only, styles[0].both);
  std::printf("tcp (earlier)       %12.1f %16.1f\n", styles[1].only, styles[1].both);
  std::printf("contact / tcp       %12.2f %16.2f   (goals: >= 0.80 render, >= 0.90 end to end)\n",
              styles[0].only / styles[1].only, styles[0].both / styles[1].both);
  std::remove("/tmp/ftlab_bench_render.mp4");
  return 0;
}
