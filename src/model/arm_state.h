// What the controller senses each sample, read from mjData in named frames (B = robot base).
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

#include "common/types.h"
#include "model/arm_model.h"

namespace ftlab {

/// One sample of the arm's state. Frames: W world, B robot base, S FT site, T TCP.
struct ArmState {
  double t = 0.0;       ///< s
  Vec6 q, qd;           ///< rad, rad/s
  Vec6 bias;            ///< N*m: MuJoCo qfrc_bias (gravity + Coriolis) at (q, qd)
  Vec3 p_BT;            ///< m: TCP position in B
  Mat3 R_BT;            ///< TCP orientation in B
  Vec3 f_S, tau_S;      ///< N, N*m: raw FT sensor reading in S (parent on child subtree)
  Vec3 f_B, tau_B;      ///< the same reading expressed in B
  Mat6 M;               ///< joint-space inertia of the arm dofs (with armature), N*m*s^2/rad
  std::vector<mjtNum> full_m;  ///< scratch for mj_fullM (sized once: no allocation per sample)
};

/// Fills `state` from `d`. Positions and velocities must be current (after mj_step1 or mj_forward);
/// the FT sensor values are those of the last acceleration stage (one physics step old after
/// mj_step1). No allocation.
void SenseArm(const ArmModel& arm, const mjData* d, ArmState* state);
/// The same, with the dynamics terms (M, bias) from `model_data`: the controller's own model's
/// data at the same joint state (`d` is the plant's: joints, poses and the sensor reading).
void SenseArm(const ArmModel& arm, const mjData* d, const mjData* model_data, ArmState* state);

/// Rotation of body `body` in the world, from d->xmat.
Mat3 BodyRotation(const mjData* d, int body);
/// Rotation of site `site` in the world, from d->site_xmat.
Mat3 SiteRotation(const mjData* d, int site);

}  // namespace ftlab
