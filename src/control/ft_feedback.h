// Force-torque feedback (the seed's eq. 12 and the sensor path), the FT sensor's realism model,
// and the 3-D force/torque regulators (eqs. 13-14). Pure math; no MuJoCo.
#pragma once

#include <array>
#include <cstdint>
#include <random>

#include "common/types.h"
#include "control/pid.h"

namespace ftlab {

/// The wrench the tool exerts on the environment, about the TCP, in the frame of the inputs (W),
/// from a raw FT reading (what the flange exerts on the sensor's tool side, in S, torque about
/// the site), quasi-statically: the tool-side mass m (COM c_W) is subtracted with gravity g_W.
///   F = R_WS f_S + m g,   T = R_WS tau_S + (p_S - p_T) x R_WS f_S + (c - p_T) x m g.
/// With no contact the result is 0 (the sensor then carries exactly the tool's weight).
Wrench ToolWrenchFromSensor(const Vec3& f_S, const Vec3& tau_S, const Mat3& R_WS,
                            const Vec3& p_WS, const Vec3& p_WT, const Vec3& c_W, double m,
                            const Vec3& g_W);

/// Inverse of ToolWrenchFromSensor: the raw reading (f_S, tau_S in S) a sensor would give for the
/// tool wrench W (in W, about the TCP), quasi-statically.
void SensorFromToolWrench(const Wrench& W, const Mat3& R_WS, const Vec3& p_WS, const Vec3& p_WT,
                          const Vec3& c_W, double m, const Vec3& g_W, Vec3* f_S, Vec3* tau_S);

/// (F; T) = (J^T)^-1 Q (eq. 12) as damped least squares, W = J (J^T J + lambda^2 I)^-1 Q, with
/// J = (Jp; Jr) the 6x6 TCP Jacobian (rows: linear, angular; same frame as the result) and Q the
/// joint torques the tool's wrench balances (N*m). lambda grows near singularities: lambda^2 =
/// lambda_max^2 (1 - (s_min/eps)^2) when the smallest singular value s_min < eps, else 0.
/// lambda_max = 0: the exact solve (J must be invertible).
Wrench WrenchFromJointTorques(const Mat6& J, const Vec6& Q, double eps = 0.02,
                              double lambda_max = 0.05);

/// Eq. 12 for one Jacobian, factorised once for several torque vectors (the run loop maps the
/// drive torques and the constraint torques through the same J each sample). The singular values
/// are needed only near a singularity: s_min >= 1/||J^-1||_F is a cheap lower bound from the LU
/// inverse, and the SVD runs only when that bound is below eps.
class WrenchMap {
 public:
  explicit WrenchMap(const Mat6& J, double eps = 0.02, double lambda_max = 0.05);
  /// (J^T)^-1 Q, undamped (non-finite if J is singular).
  Wrench Exact(const Vec6& Q) const;
  /// The damped least-squares map of WrenchFromJointTorques.
  Wrench Damped(const Vec6& Q) const;
  /// lambda^2 of the damped map (0 away from singularities).
  double lambda2() const { return lambda2_; }

 private:
  Mat6 J_;
  Mat6 J_inv_T_;  ///< (J^T)^-1
  double lambda2_ = 0.0;
  Mat6 damped_;   ///< J (J^T J + lambda^2 I)^-1, when lambda2_ > 0
};

/// Realism of a force/torque sensor, applied to its raw reading in its own frame.
struct FtSensorSpec {
  Vec3 force_bias = Vec3::Zero();   ///< N
  Vec3 torque_bias = Vec3::Zero();  ///< N*m
  double force_noise = 0.0;         ///< N, standard deviation per axis (white, Gaussian)
  double torque_noise = 0.0;        ///< N*m
  double filter_time_constant = 0.0;  ///< s, first-order low-pass (0 = none)
  double sample_time = 0.0;         ///< s, sample-and-hold (0 = every controller sample)
  uint64_t seed = 1;                ///< noise is deterministic
  Vec3 force_drift = Vec3::Zero();   ///< N/s: the bias grows linearly with the run's time
  Vec3 torque_drift = Vec3::Zero();  ///< N*m/s
  double scale_error_pct = 0.0;      ///< gain error of every axis: reading = (1 + e) value
  Vec3 misalignment = Vec3::Zero();  ///< rad: rotation vector of the sensing axes against the
                                     ///< mounting frame the controller assumes
  /// Rated range per axis of the raw reading (a sensor of the ATI Axia80 / Robotiq FT 300 class);
  /// a run whose sensor load exceeds it stops as an overload (0 = no check).
  double force_range = 500.0;       ///< N
  double torque_range = 50.0;       ///< N*m
  /// The feedback stage subtracts the tool's inertial wrench (the model's mass, centre of mass
  /// and inertia of everything below the sensor, accelerated as the TCP's measured twist
  /// changes) as well as its weight.
  bool inertia_compensation = false;
};

/// Bias + noise, then a first-order low-pass (exact discretisation), then sample-and-hold.
class FtSensorModel {
 public:
  FtSensorModel() = default;
  explicit FtSensorModel(const FtSensorSpec& spec);
  /// Raw reading at time t (s), called every dt (s).
  Wrench Measure(const Wrench& raw, double t, double dt);

 private:
  FtSensorSpec spec_;
  // The sensing axes' misalignment R and gain (1 + e), made once; `axes_exact_`: neither applies.
  Mat3 axes_ = Mat3::Identity();
  double gain_ = 1.0;
  bool axes_exact_ = true;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Wrench filtered_, held_;
  bool started_ = false;
  double next_sample_ = 0.0;
};

/// Integral-only PID gains (ki in 1/s).
inline PidGains IntegralGains(double ki) {
  PidGains g;
  g.ki = ki;
  return g;
}

/// Gains of the 3-D force and torque regulators (the same PID on each axis: identical dynamics
/// along X, Y, Z). Output U = ff * setpoint + PID(setpoint - feedback).
struct FtRegulatorGains {
  /// ki = 800 1/s on force and torque (docs/guide/force-torque.md: chosen by the solref sweep); kp = kd = 0.
  PidGains force = IntegralGains(800.0);   ///< on the force error (N -> N)
  PidGains torque = IntegralGains(800.0);  ///< on the torque error (N*m -> N*m)
  bool feedforward = true;     ///< add the setpoint itself (J^T F_p alone settles in the contact)
  /// s: time constant tau_c of the environment's response to a commanded wrench, modelled as
  /// 1/(tau_c s + 1)^2 (MuJoCo's critically damped soft constraint, solref = (tau_c, 1)).
  /// 0: no model (plain eq. 13: PID on F_p - F_r, feed-forward F_p). Default: identified on
  /// arm6 (docs/guide/force-torque.md: a J^T force step's response ~ 1/(tau s + 1)^2, tau ~ 3 ms for solref 2..20 ms).
  double reference_time_constant = 0.003;
  /// s: desired response tau_d. The setpoint goes through 1/(tau_d s + 1)^2 giving F_d, and the
  /// feed-forward inverts the environment: u = F_d + 2 tau_c dF_d + tau_c^2 ddF_d, so the wrench
  /// follows F_d whatever the environment's stiffness; the PIDs act on F_d - F_r (0 nominally:
  /// no wind-up on steps; loads and model errors are integrated away). 0 = tau_c (u = F_d).
  double response_time_constant = 0.004;
};

/// Eqs. 13-14: dF = F_p - F_r, dT = T_p - T_r (reported), U_F = [F_p] + PID_F(F_m - F_r),
/// U_T = [T_p] + PID_T(T_m - T_r), where (F_m, T_m) is the setpoint through the reference model
/// (or the setpoint itself without one). The same gains on every axis.
class ForceTorqueRegulator {
 public:
  ForceTorqueRegulator() = default;
  explicit ForceTorqueRegulator(const FtRegulatorGains& gains);
  /// With regulate = false only the feed-forward acts (the PIDs neither run nor integrate).
  /// With force_directions = P (a projector, e.g. n n^T for a force regulated along n only), the
  /// force PIDs act on P (F_m - F_r): the error normal to the regulated directions is zero, so no
  /// integrator winds up there. That matters when the axis turns (a sensed, curved surface): the
  /// model's F_m lags the turning F_p, and an integral wound up across the old axis would turn
  /// into the new one as a bias.
  void Update(const Vec3& F_p, const Vec3& T_p, const Vec3& F_r, const Vec3& T_r, Vec3* U_F,
              Vec3* U_T, bool regulate = true, const Mat3* force_directions = nullptr);
  /// Clears the integrators and starts the reference model at (F, T) (e.g. the wrench at touch).
  void Reset(const Vec3& F = Vec3::Zero(), const Vec3& T = Vec3::Zero());
  const Vec3& F_model() const { return mf_[1]; }
  const Vec3& T_model() const { return mt_[1]; }

 private:
  FtRegulatorGains gains_;
  std::array<DiscretePid, 3> pid_f_, pid_t_;
  // Desired-response cascades (x1, x2) for force and torque.
  Vec3 mf_[2] = {Vec3::Zero(), Vec3::Zero()}, mt_[2] = {Vec3::Zero(), Vec3::Zero()};
};

}  // namespace ftlab
