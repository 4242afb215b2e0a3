// Auto-framing: a free camera that shows a set of points (the tool, the contact, the arrows) from
// a side view chosen from the operation's directions. Pure geometry (no MuJoCo).
#pragma once

#include <vector>

#include "common/types.h"
#include "render/renderer.h"

namespace ftlab {

struct FramingInput {
  std::vector<Vec3> points;      ///< W, m: what must be in the picture
  Vec3 force_dir = Vec3::Zero();  ///< W: the operation's main force direction (0: none)
  Vec3 load_dir = Vec3::Zero();   ///< W: the main external load's direction (0: none)
  Vec3 torque_dir = Vec3::Zero(); ///< W: the commanded torque's direction (0: none)
  Vec3 path_dir = Vec3::Zero();   ///< W: force control with motion: the path's start to end
  Vec3 arm_dir = Vec3::Zero();    ///< W: from the tool to the arm's elbow (the camera avoids it)
  Vec3 away_from = Vec3::Zero();  ///< W, m: the robot's base; the camera stands on the far side
  double fovy_deg = 45.0;         ///< the free camera's vertical field of view
  double aspect = 4.0 / 3.0;      ///< width / height of the image
  double around_deg = 0.0;        ///< turn the view about the vertical by this much
  double elevation_deg = -20.0;   ///< < 0: from above
  double fill = 0.6;              ///< fraction of the image the points' extent takes, at most
  double min_distance = 0.45;     ///< m
};

/// The side view: it looks across force_dir and load_dir (their plane faces the camera), or,
/// without a load across them, force_dir and torque_dir, or force_dir and the vertical; horizontal in azimuth, from `elevation_deg`, on the side of the
/// points away from `away_from`; distance and look-at make every point fit the image's `fill`.
/// With a path (force control with motion) it looks at the surface instead, across the path and
/// 50 deg off the force, from the side of the path away from the arm's elbow (from above when
/// that is undecided): the path shows at its length, the force beside it, the arm behind.
FreeCamera FrameSide(const FramingInput& in);

/// The camera frame of a MuJoCo free camera: forward (into the image), up and right, in W.
void FreeCameraAxes(const FreeCamera& c, Vec3* forward, Vec3* up, Vec3* right);

/// Where a world point appears in a width x height image from the free camera (pixels, origin
/// top left, y down); false if it is behind the camera.
bool ProjectToImage(const FreeCamera& c, double fovy_deg, int width, int height, const Vec3& p_W,
                    double* x, double* y);

}  // namespace ftlab
