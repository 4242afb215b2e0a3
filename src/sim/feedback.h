// The Force-Torque Sensor block of the seed's Fig. 2: each controller sample, the three feedback
// paths of the tool's wrench on the environment, in B about the TCP: the FT sensor (through its
// realism model), eq. 12 (J^T)^-1 Q_r from the joint torques, and the physics' ground truth.
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

#include "common/types.h"
#include "control/ft_feedback.h"
#include "model/arm_model.h"
#include "model/arm_state.h"

namespace ftlab {

/// One sample's feedback paths.
struct FtFeedback {
  Mat6 J = Mat6::Zero();      ///< TCP Jacobian in B, rows (linear; angular)
  Vec6 twist = Vec6::Zero();  ///< TCP (v; w) in B
  Wrench sensor;              ///< sensor path: raw reading -> realism model -> tool wrench
  Wrench computed;            ///< eq. 12: damped (J^T)^-1 (tau_act + passive - bias)
  Wrench truth;               ///< the referee (sim/contact_stage): contacts' and fixture's
  Wrench raw;                 ///< the sensor's raw reading in S, before its realism model
  /// The tool's inertial wrench from the model (B, about the TCP): what the sensor reads beyond
  /// the contact's and the weight while the tool accelerates (subtracted from `sensor` with
  /// FtSensorSpec::inertia_compensation).
  Wrench inertia;
};

/// Computes the feedback paths from `d` (positions current, qacc of the last step) for the
/// drive torques `tau_act` (N*m) delivered over the last step.
class FeedbackStage {
 public:
  /// `weld_fixture`: the sensor reading is synthesised from the ground truth (MuJoCo's site
  /// sensors disagree with qacc when a weld closes the loop: MuJoCo issue #2533).
  FeedbackStage(const ArmModel& arm, const FtSensorSpec& sensor, bool weld_fixture);
  /// Fills `fb` at controller time t (s); dt is the controller period (s) for the sensor's
  /// filter. No allocation after the first call.
  void Compute(const mjModel* m, mjData* d, const ArmState& state, const Vec6& tau_act,
               const Wrench& truth, double t, double dt, FtFeedback* fb) {
    Compute(m, d, d, state, tau_act, truth, t, dt, fb);
  }
  /// The same with the controller's own model data `model_d` (at the plant's joint state): the
  /// tool's centre of mass and the passive torques the compensation and eq. 12 use come from it,
  /// the sensor's physics from the plant (m, d). `truth` is the last step's referee wrench
  /// (ContactStage), which a weld fixture's synthesised reading is made from.
  void Compute(const mjModel* m, mjData* d, const mjData* model_d, const ArmState& state,
               const Vec6& tau_act, const Wrench& truth, double t, double dt, FtFeedback* fb);
  bool synthesised_sensor() const { return weld_fixture_; }
  /// Keeps the sensor's pose of the step whose force/torque readings `d` holds (after mj_forward,
  /// or after mj_step2 before the next mj_step1: the kinematics the readings were computed at).
  /// Compute then turns the reading into the tool's wrench in that pose, not in the one the
  /// next mj_step1 moved on to. Call it before each Compute (after mj_forward alike).
  void Capture(const mjData* d);

 private:
  const ArmModel& arm_;
  // The tool's inertial wrench in W about the TCP: the change of its momentum since the last
  // sample (the model's bodies below the sensor, moving rigidly with the TCP's twist).
  Wrench ToolInertia(const mjData* model_d, const Vec3& v_T, const Vec3& w, const Vec3& p_WT,
                     double dt);

  bool weld_fixture_;
  bool inertia_compensation_;
  FtSensorModel sensor_model_;
  std::vector<mjtNum> scratch_;
  std::vector<int> tool_bodies_;  // the subtree of the FT body
  struct Pose {
    Mat3 R_WS = Mat3::Identity();
    Vec3 p_WS = Vec3::Zero(), p_WT = Vec3::Zero(), c_W = Vec3::Zero();  // c_W: the plant's tool
  };
  Pose read_;  // the readings' pose
  bool have_momentum_ = false;
  Vec3 P_prev_ = Vec3::Zero(), H_prev_ = Vec3::Zero();  // linear; angular about the COM
};

}  // namespace ftlab
