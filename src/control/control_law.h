// The control-law interface: what a phase's regulator reads each controller sample and what it
// commands (pure math; no MuJoCo). A phase's *task* (src/sim/tasks.h) writes the setpoints; the
// *law* turns the sensed state, the feedback and those setpoints into a command.
#pragma once

#include <string>

#include "common/types.h"

namespace ftlab {

/// Everything a law may read at one controller sample. Frames: B robot base; the wrench is the
/// one the tool exerts on the environment, about the TCP, expressed in B.
struct LawInput {
  long k = 0;       ///< controller sample index from the run's start
  double t = 0.0;   ///< s, time of the sample, k * dt
  double dt = 0.0;  ///< s, controller period (zero-order hold until the next sample)
  // Sensed arm state.
  Vec6 q = Vec6::Zero(), qd = Vec6::Zero();  ///< rad, rad/s
  Mat6 M = Mat6::Identity();                 ///< joint-space inertia, N*m*s^2/rad
  Vec6 bias = Vec6::Zero();                  ///< N*m, gravity + Coriolis torques at (q, qd)
  Vec3 p_BT = Vec3::Zero();                  ///< m, TCP position
  Mat3 R_BT = Mat3::Identity();              ///< TCP orientation
  Mat6 J = Mat6::Zero();                     ///< TCP Jacobian (rows: linear; angular)
  Vec6 twist = Vec6::Zero();                 ///< TCP (v; w), m/s and rad/s
  Wrench feedback;                           ///< (F_r, T_r): the phase's feedback path, N, N*m
  Vec6 torque_limit = Vec6::Constant(1e300);  ///< N*m, per joint
  // Setpoints of the task (which ones are meaningful depends on the task's kind).
  Vec6 q_p = Vec6::Zero(), qd_p = Vec6::Zero(), qdd_p = Vec6::Zero();  ///< joint program
  Vec3 F_p = Vec3::Zero(), T_p = Vec3::Zero();  ///< wrench program (eq. 11), N, N*m
  bool in_contact = false;                      ///< force tasks: the touch was detected
  Vec3 v_p = Vec3::Zero();                      ///< m/s, TCP velocity: the approach before the
                                                ///< touch, the path's with follow_path
  bool follow_path = false;                     ///< force tasks with motion: in contact, the
                                                ///< directions normal to force_axis follow p_p
  Vec3 p_p = Vec3::Zero();                      ///< m, the path program's position
  Vec3 force_axis = Vec3::UnitX();              ///< unit: the force-controlled direction
  Mat3 R_hold = Mat3::Identity();               ///< orientation held in free directions
  bool regulate = true;                         ///< false: feed-forward only (PIDs paused)
};

/// A law's command: joint torques, or a TCP wrench (U_F; U_T) in B that the run maps to joint
/// torques as Q_p = J^T (U_F; U_T) + bias (eq. 15), clamped to the torque limits.
struct LawOutput {
  enum class Kind { kJointTorque, kTcpWrench };
  Kind kind = Kind::kJointTorque;
  Vec6 value = Vec6::Zero();  ///< N*m, or (N; N*m)
};

/// A regulator behind one interface (the seed's TDigital PID-RP, Digital PID-F / PID-T, ...).
/// A law owns its state (integrators, filters); it is created for a phase and Reset at the
/// phase's first sample and again at first touch. It must not allocate in Update.
class ControlLaw {
 public:
  virtual ~ControlLaw() = default;
  /// The law's name as the scenario key `law:` spells it.
  virtual const std::string& name() const = 0;
  /// (Re)starts the law at `in` (F_p, T_p: the wrench to start the reference model from).
  virtual void Reset(const LawInput& in) = 0;
  /// The command for this sample.
  virtual LawOutput Update(const LawInput& in) = 0;
};

}  // namespace ftlab
