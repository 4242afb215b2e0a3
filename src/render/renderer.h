// Offscreen rendering of a MuJoCo scene through OSMesa (no display needed), with force/torque
// arrows and a text HUD.
#pragma once

#include "common/errors.h"
#include <mujoco/mujoco.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/types.h"
#include "scenario/render_spec.h"
#include "model/arm_model.h"

namespace ftlab {

/// Rendering failure (no GL context, size beyond the offscreen buffer). Maps to exit code 2.
class RenderError : public InputError {
 public:
  using InputError::InputError;
};

/// What is drawn over the scene, in the world frame (the overlay composers fill it).
struct Overlay {
  struct Arrow {
    Vec3 from, vec;  ///< m: tail and tail-to-head
    float rgba[4];
    double width;    ///< m
  };
  /// A flat disc: a short cylinder along `axis`.
  struct Marker {
    Vec3 center, axis;  ///< m; unit axis of the disc
    double radius, thickness;
    float rgba[4];
  };
  /// A line piece from `from` to `to` (an OpenGL line: it costs next to nothing to draw).
  struct Segment {
    Vec3 from, to;    ///< m
    double width_px;  ///< line width, pixels
    float rgba[4];
  };
  /// A legend line: a box of the colour with the text in it.
  struct Label {
    float rgb[3];
    std::string text;
  };
  std::vector<Arrow> arrows;
  std::vector<Marker> markers;
  std::vector<Segment> segments;
  std::vector<Label> legend;        ///< bottom left, first on top
  std::string hud_left, hud_right;  ///< text, lines separated by '\n'
  void Clear() {
    arrows.clear();
    markers.clear();
    segments.clear();
    legend.clear();
    hud_left.clear();
    hud_right.clear();
  }
};

/// The free camera's pose (MuJoCo's mjvCamera conventions: degrees, elevation < 0 looks down).
struct FreeCamera {
  Vec3 lookat = Vec3::Zero();
  double distance = 1.0, azimuth = 0.0, elevation = 0.0;
  bool track_tcp = false;  ///< look at the TCP each frame instead of `lookat`
};

/// A camera to render from: an MJCF camera (fixed_id >= 0) or the free camera.
struct ViewSpec {
  int fixed_id = -1;
  FreeCamera free;
};

/// One OSMesa context + MuJoCo render context for a model, at a fixed size. Not thread-safe: use
/// a renderer from one thread (several may share a thread: each makes its context current when it
/// draws). The model's <visual><global offwidth offheight> bound the size.
/// Throws RenderError unless width x height fits 16x16..the model's offscreen buffer, and, for
/// a video, both are even.
void CheckRenderSize(const mjModel* m, int width, int height, bool video);
/// The checks a render can make before anything is simulated or drawn: the size (above) and
/// the camera's name (naming the model's cameras).
void CheckRenderSpec(const mjModel* m, const RenderSpec& spec, bool video);

class OffscreenRenderer {
 public:
  /// multisample: 4x MSAA (offsamples = 4; MuJoCo's offscreen framebuffer, read back with
  /// mjr_readPixels) or none (drawn straight into OSMesa's buffer in our memory: no read-back
  /// copy); shadows/reflections: MuJoCo's shadow maps and floor reflections (5x slower together on
  /// llvmpipe); smooth_textures: see RenderSpec. Throws RenderError.
  OffscreenRenderer(const mjModel* m, int width, int height, bool multisample,
                    bool shadows = false, bool reflections = false, bool smooth_textures = true);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Renders d (kinematics must be current) and returns RGB rows top-down (width*height*3).
  const std::vector<unsigned char>& Render(const mjData* d, const ViewSpec& view,
                                           const Overlay& overlay, int tcp_site);
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_, height_;
  bool shadows_, reflections_;
};

}  // namespace ftlab
