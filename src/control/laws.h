// ftlab's built-in control laws: joint PD, the digital PID joint regulators (TDigital PID-RP)
// and the 3-D force/torque PID regulators through J^T (Digital PID-F, PID-T). Pure math.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "control/control_law.h"
#include "control/ft_feedback.h"
#include "control/joint_pd.h"
#include "control/position_regulator.h"

namespace ftlab {

/// "joint_pd": tau = JointPdTorque(gains, q_p, q, qd, bias) (see joint_pd.h). Joint torques.
class JointPdLaw : public ControlLaw {
 public:
  explicit JointPdLaw(const JointPdGains& gains) : gains_(gains) {}
  const std::string& name() const override;
  void Reset(const LawInput&) override {}
  LawOutput Update(const LawInput& in) override;

 private:
  JointPdGains gains_;
};

/// "joint_pid": digital PID joint regulators with inverse-dynamics feed-forward following the
/// joint program (q_p, qd_p, qdd_p) (see position_regulator.h). Joint torques.
class JointPidLaw : public ControlLaw {
 public:
  JointPidLaw(const PositionGains& gains, double ts) : gains_(gains), regulator_(gains, ts) {}
  const std::string& name() const override;
  void Reset(const LawInput&) override { regulator_.Reset(); }
  LawOutput Update(const LawInput& in) override;
  const PositionGains& gains() const { return gains_; }

 private:
  PositionGains gains_;
  JointPositionRegulator regulator_;
};

/// Parameters of ForceTorquePidLaw.
struct FtLawParams {
  FtRegulatorGains gains;               ///< the 3-D PIDs and reference model (eqs. 13-14)
  double translational_damping = 200.0;  ///< N*s/m, D_t: Cartesian damping (0 at rest)
  double rotational_damping = 5.0;       ///< N*m*s/rad, D_r
  double orientation_stiffness = 0.0;    ///< N*m/rad, K_o: holds R_hold where the contact is free
  // Force-torque control with motion (LawInput::follow_path): the motion directions, normal to
  // the force axis, follow the path program p_p, v_p.
  double path_stiffness = 20000.0;       ///< N/m, K_p on the path error in the motion directions
  double path_integral = 20.0;           ///< 1/s, K_i: U += K_p K_i * integral of the error
                                         ///< across the path (all of it at rest)
  /// The force axis decoupled from the motion through the arm's inertia (see the law's formula).
  bool inertial_decoupling = true;
  /// N/m, K_a: before the touch U_F += K_a * integral of (v_p - v), the lag behind the approach's
  /// planned advance (0 = damping only: a dry joint friction above D_t |v_p| then stalls it).
  double approach_stiffness = 0.0;
  /// N*m/rad, K_q: before the touch each joint pushes with K_q times its own lag behind the
  /// planned advance, int (qd_p - qd) with qd_p = J^-1 (v_p; 0), as a joint position loop does
  /// (0 = off). Each joint breaks its own stiction, whatever its lever on the TCP.
  double approach_joint_stiffness = 0.0;
};

/// ft_pid's modes, each a part with its own state and tests; ForceTorquePidLaw composes them.
namespace ft_pid {

/// The free rotations' command every mode adds: D_r (w_p - w) + K_o e_R, e_R = log(R_hold R^T),
/// w_p the held orientation's rate (zero where it is held still).
Vec3 FreeRotation(const FtLawParams& p, const LawInput& in, const Vec3& w_p = Vec3::Zero());

/// Before the touch: U_F = D_t (v_p - v) + K_a int (v_p - v), U_T = FreeRotation, and
/// (U_F; U_T) += J^-T (K_q int (qd_p - qd) + 2 sqrt(K_q M_jj) (qd_p - qd)), qd_p = J^-1 (v_p; 0):
/// the joints' lag behind the planned advance (K_a = 0 or K_q = 0: that term off).
class ApproachPush {
 public:
  void Reset();
  void Update(const FtLawParams& p, const LawInput& in, Vec3* U_F, Vec3* U_T);

 private:
  Vec3 lag_ = Vec3::Zero();        // m: integral of v_p - v
  Vec6 joint_lag_ = Vec6::Zero();  // rad: integral of J^-1 (v_p; 0) - qd
};

/// In contact, still: (U_F, U_T) = regulator(F_p, T_p, F_r, T_r) + (-D_t v, FreeRotation).
void HoldContact(const FtLawParams& p, const LawInput& in, ForceTorqueRegulator* regulator,
                 Vec3* U_F, Vec3* U_T);

/// In contact with motion (LawInput::follow_path; n the force axis, P_n = n n^T, P_t = I - P_n,
/// e = P_t (p_p - p)):
///   U_F = P_n [Reg_F(F_p, F_r; P_n) - D_t v] + P_t [K_p (e + K_i int e_x) + D_t (v_p - v)]
/// (e_x: e across the path while it moves, all of e at rest), U_T = Reg_T + FreeRotation with
/// w_p = log(R_hold,k R_hold,k-1^T) / dt, the rate at which the held orientation turns (with the
/// path, or with a sensed surface's normal): the damping brakes the tool's rotation relative to
/// its reference, so a tool that turns with the surface does not lag by D_r w / K_o. The
/// regulator's PIDs act on P_n (F_m - F_r) only (no integral winds up across n, where it would
/// turn into a bias as a sensed axis turns). With inertial_decoupling, U_F -= n (c^T L W)/(c^T L c),
/// W = (P_t (U_F - F_r); U_T - T_r) the net wrench outside the axis, L = J M^-1 J^T, c = (n; 0):
/// the normal push that wrench's acceleration gives against the surface (only while the sensed
/// push n . F_r is at least |F_p| / 2, i.e. the surface holds the tool). The motion directions
/// are position controlled, complementary to it (friction is a disturbance there: feeding the
/// measured tangential force forward is positive feedback while the contact sticks).
class PathFollowing {
 public:
  void Reset() {
    integral_.setZero();
    k_last_ = -2;
  }
  void Update(const FtLawParams& p, const LawInput& in, ForceTorqueRegulator* regulator,
              Vec3* U_F, Vec3* U_T);

 private:
  Vec3 integral_ = Vec3::Zero();    // m*s: the integral of the path error
  Mat3 R_last_ = Mat3::Identity();  // the last sample's R_hold (k_last_)
  long k_last_ = -2;
};

}  // namespace ft_pid

/// "ft_pid": the seed's force-torque control (eqs. 11-15), a TCP wrench from one of its modes:
/// ft_pid::ApproachPush before the touch, ft_pid::HoldContact in contact, ft_pid::PathFollowing
/// in contact with motion. Contact and motion share one regulator (its integrators carry over
/// when the motion starts or stops). The run adds Q_p = J^T (U_F; U_T) + bias.
class ForceTorquePidLaw : public ControlLaw {
 public:
  explicit ForceTorquePidLaw(const FtLawParams& p) : p_(p), regulator_(p.gains) {}
  const std::string& name() const override;
  void Reset(const LawInput& in) override {
    regulator_.Reset(in.F_p, in.T_p);
    path_.Reset();
    approach_.Reset();
  }
  LawOutput Update(const LawInput& in) override;

 private:
  FtLawParams p_;
  ft_pid::ApproachPush approach_;
  ForceTorqueRegulator regulator_;
  ft_pid::PathFollowing path_;
};


}  // namespace ftlab
