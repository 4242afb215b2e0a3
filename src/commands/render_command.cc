#include "commands/render_command.h"

#include <algorithm>
#include <cstdio>

#include "commands/text.h"
#include "render/renderer.h"

namespace ftlab {

bool RenderCommandOptions::IsValid(std::string* why) const {
  // 0 = unset (the scenario's value).
  auto check = [&](const char* name, double v, double hi) {
    if (v == 0 || (v > 0 && v <= hi)) return true;
    if (why) {
      *why = std::string("render ") + name + " " + std::to_string(v) +
             ": expected a number in (0, " + std::to_string(hi) + "] (or 0: the scenario's)";
    }
    return false;
  };
  if (run_dir.empty()) {
    if (why) *why = "render: a run folder is required";
    return false;
  }
  return check("fps", overrides.fps, 1000) && check("slow motion", overrides.slow_motion, 1e4) &&
         check("width", overrides.width, 16384) && check("height", overrides.height, 16384);
}

std::string RenderCommandResult::BriefReport() const {
  return Format("rendered %ld frames to %s (%.0f fps end to end)\n", stats.frames, written.c_str(),
                stats.frames / std::max(stats.total_s, 1e-9));
}

RenderCommandResult RunRenderCommand(
    const RenderCommandOptions& o,
    const std::function<void(const RenderCommandResult&)>& before_publish) {
  if (std::string why; !o.IsValid(&why)) throw RenderError(why);
  RenderCommandResult r;
  r.stats = RenderRunFolder(o.run_dir, o.overrides, o.frames, o.out, &r.written,
                            [&](const RenderStats& st, const std::string& target) {
                              if (!before_publish) return;
                              RenderCommandResult now{st, target};
                              before_publish(now);
                            });
  return r;
}

}  // namespace ftlab
