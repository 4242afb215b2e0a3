// How to render a run (pure data; read from a scenario's `render:` block and the command line).
#pragma once

#include <string>

#include "common/types.h"

namespace ftlab {

/// The free camera's named views. The auto-framed ones are placed once per run from its logged
/// path: kSide looks at the tool and the contact across the force (and the main load), kOblique
/// the same from 40 deg around and higher, kPath frames the whole TCP path from the side.
enum class CameraPreset { kSide, kOblique, kPath, kCell, kFree, kTrack };
inline constexpr const char* kPresetNames[] = {"side", "oblique", "path", "cell", "free", "track"};
/// The preset's name in scenarios and on the command line ("side", ...).
inline const char* PresetName(CameraPreset p) { return kPresetNames[static_cast<int>(p)]; }
/// The preset named `name`; false if there is none.
inline bool PresetFromName(const std::string& name, CameraPreset* p) {
  for (int i = 0; i < 6; ++i) {
    if (name == kPresetNames[i]) {
      *p = static_cast<CameraPreset>(i);
      return true;
    }
  }
  return false;
}

/// Where the camera looks from.
struct CameraSpec {
  std::string name;                    ///< an MJCF camera; "" = the free camera below
  CameraPreset preset = CameraPreset::kSide;  ///< free camera: kFree and kTrack use the keys below
  Vec3 lookat = Vec3(0.35, 0.0, 0.35);  ///< m
  double distance = 1.7;                ///< m
  double azimuth = -130.0;              ///< deg (front-left view of the arm and the workpiece face)
  double elevation = -18.0;             ///< deg
};

/// What is drawn over the scene: kContact the measured and commanded force (and torque) at the
/// contact point beside the tool, the loads where they act, a contact marker, a legend and the
/// HUD; kTcp the earlier arrows along the tool at the TCP and the HUD; kNone nothing.
enum class OverlayStyle { kContact, kTcp, kNone };

struct RenderSpec {
  CameraSpec camera;
  int width = 640, height = 480;  ///< pixels, within the model's offscreen buffer
  double fps = 30.0;              ///< frames per second of video
  double slow_motion = 1.0;       ///< video seconds per simulated second
  bool multisample = true;        ///< 4x MSAA
  OverlayStyle overlays = OverlayStyle::kContact;
  double force_scale = 0.0;   ///< m per N of the force arrows; 0 = chosen from the run (legend)
  double torque_scale = 0.0;  ///< m per N*m of the torque arrows; 0 = chosen from the run
  bool shadows = false;           ///< shadow maps (slow on software GL)
  bool reflections = false;       ///< floor reflections (slow on software GL)
  /// Trilinear (mipmapped) texture filtering as MuJoCo sets it; false: nearest texels. The floor's
  /// checker has texels far smaller than pixels, so it looks the same, and llvmpipe renders a
  /// frame ~20% faster.
  bool smooth_textures = false;
};

}  // namespace ftlab
