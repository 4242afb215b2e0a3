// The baseline a user would try first: forward-dynamics compliance control, the design of FZI's
// cartesian_compliance_controller (a force loop through J^T on top of joint position tracking).
// Pure math (no MuJoCo).
//
// A virtual copy of the arm, with the arm's own joint-space inertia M, is driven by a Cartesian
// net wrench through J^T; its joint positions q_c are the command of a stiff joint position
// controller, as a position-controlled industrial arm would take them:
//   virtual model:   qdd_c = M^-1 J^T W,  qd_c += dt qdd_c,  q_c += dt qd_c   (each sample)
//   joint tracking:  tau = M (w_q^2 (q_c - q) + 2 w_q (qd_c - qd)) + bias   (critically damped)
//   net wrench W = (W_F; W_T), with the virtual TCP's velocity (v_c; w_c) = J qd_c, its pose
//   p_c = p + J_v (q_c - q), R_c = exp(J_w (q_c - q)) R and e_R = log(R_hold R_c^T):
//     before the touch:  W_F = D_t (v_p - v_c)
//     in contact:        W_F = K_pF (e_F + K_iF * integral e_F) - D_t v_c,  e_F = F_p - F_r
//     with motion (n the force axis, P_n = n n^T, P_t = I - P_n):
//                        W_F = P_n [K_pF (e_n + K_iF int e_n) - D_t v_c]
//                              + P_t [K_x (p_p - p_c) + D_t (v_p - v_c)],  e_n = P_n e_F
//     always:            W_T = [in contact: K_pT (e_T + K_iT int e_T)] - D_r w_c + K_o e_R
// The force error moves the virtual arm until it vanishes: a still contact needs no integral
// (K_iF = 0 is FZI's PD without D). The force is never fed forward as a torque.
#pragma once

#include <memory>
#include <string>

#include "control/control_law.h"
#include "control/law_registry.h"

namespace ftlab {

/// The baseline's parameters (the defaults are the ones `ftlab tune` found on follow_line; see
/// docs/guide/baseline.md).
struct ComplianceParams {
  double force_kp = 7.0;               ///< K_pF: virtual wrench per newton of force error
  double force_ki = 59.4;              ///< K_iF, 1/s
  double torque_kp = 4.56;             ///< K_pT
  double torque_ki = 418;               ///< K_iT, 1/s
  double damping = 500.0;              ///< D_t, N*s/m, on the virtual TCP's velocity
  double rotational_damping = 5.0;     ///< D_r, N*m*s/rad
  double orientation_stiffness = 500;  ///< K_o, N*m/rad
  double path_stiffness = 20000.0;     ///< K_x, N/m, in the motion directions
  double position_bandwidth = 100.0;   ///< w_q, rad/s, of the joint position tracking
};

/// "compliance": see the file comment. Joint torques.
class ComplianceLaw : public ControlLaw {
 public:
  explicit ComplianceLaw(const ComplianceParams& p) : p_(p) {}
  const std::string& name() const override;
  void Reset(const LawInput& in) override;
  LawOutput Update(const LawInput& in) override;

 private:
  ComplianceParams p_;
  Vec6 q_c_ = Vec6::Zero(), qd_c_ = Vec6::Zero();  // the virtual arm
  Vec3 force_integral_ = Vec3::Zero();             // N*s
  Vec3 torque_integral_ = Vec3::Zero();            // N*m*s
};

/// The factory behind `law: compliance` (its parameters as `law.params.*`).
LawFactory ComplianceLawFactory();

}  // namespace ftlab
