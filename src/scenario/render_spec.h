// How to render a run (pure data; read from a scenario's `render:` block and the command line).
#pragma once

#include <string>

#include "common/types.h"

namespace ftlab {

/// Where the camera looks from.
struct CameraSpec {
  std::string name;                    ///< an MJCF camera; "" = the free camera below
  Vec3 lookat = Vec3(0.35, 0.0, 0.35);  ///< m
  double distance = 1.7;                ///< m
  double azimuth = -130.0;              ///< deg (front-left view of the arm and the workpiece face)
  double elevation = -18.0;             ///< deg
  bool track_tool = false;             ///< free camera: look at the TCP each frame
};

struct RenderSpec {
  CameraSpec camera;
  int width = 640, height = 480;  ///< pixels, within the model's offscreen buffer
  double fps = 30.0;              ///< frames per second of video
  double slow_motion = 1.0;       ///< video seconds per simulated second
  bool multisample = true;        ///< 4x MSAA
  bool overlays = true;           ///< force/torque arrows and HUD
  bool shadows = false;           ///< shadow maps (slow on software GL)
  bool reflections = false;       ///< floor reflections (slow on software GL)
  /// Trilinear (mipmapped) texture filtering as MuJoCo sets it; false: nearest texels. The floor's
  /// checker has texels far smaller than pixels, so it looks the same, and llvmpipe renders a
  /// frame ~20% faster.
  bool smooth_textures = false;
};

}  // namespace ftlab
