// Per-joint DC-motor torque drive: armature circuit, gear, PI current loop (pure math; no MuJoCo).
#pragma once

#include <string>

namespace ftlab {

/// Motor + gear parameters of one joint (SI units).
///
/// Armature: L di/dt = u - R i - k_e w_m, motor torque k_t i, w_m = N w_joint, joint torque
/// N k_t i. The rotor inertia reflected through the gear, J_m N^2, is the MJCF joint armature
/// (MuJoCo integrates the mechanics; the drive integrates the electrics).
struct MotorParams {
  double resistance = 0.5;        ///< R, ohm
  double inductance = 0.5e-3;     ///< L, H
  double torque_constant = 0.1;   ///< k_t, N*m/A
  double back_emf = 0.1;          ///< k_e, V*s/rad (= k_t in SI for a BLDC/DC motor)
  double gear_ratio = 101.0;      ///< N (harmonic drive)
  double rotor_inertia = 1.0e-5;  ///< J_m, kg*m^2
  double voltage_max = 48.0;      ///< |u| limit, V (UR's 48 V DC bus)
  double current_max = 14.8;      ///< |i| limit of the current reference, A

  double JointTorquePerAmp() const { return gear_ratio * torque_constant; }
  double ReflectedInertia() const { return rotor_inertia * gear_ratio * gear_ratio; }
  /// False with a reason if any value is non-positive or not finite.
  bool IsValid(std::string* error) const;
};

/// Representative motors for the UR5e's joint sizes (frameless BLDC + 101:1 harmonic drive, 48 V):
/// size 3 (base, shoulder, elbow; 150 N*m) and size 1 (wrists; 28 N*m). Not vendor data: chosen so
/// that peak torque = N k_t i_max matches UR's published maxima, the no-load joint speed
/// U/(k_e N) exceeds UR's 3.14 rad/s, and J_m N^2 = 0.10 kg*m^2 is the MJCF armature.
MotorParams Ur5eSize3Motor();
MotorParams Ur5eSize1Motor();

/// PI current regulator u = kp (i_ref - i) + ki * integral(i_ref - i), clamped to +-voltage_max
/// with conditional integration (no windup), evaluated every `period` seconds.
struct CurrentLoopGains {
  double kp = 0.0;      ///< V/A
  double ki = 0.0;      ///< V/(A*s)
  double period = 1e-4; ///< s (10 kHz, as industrial drives)

  /// Pole-zero cancellation: ki/kp = R/L and kp = L*bandwidth, so i/i_ref = w_c/(s + w_c), a
  /// first-order response without overshoot (as long as the voltage does not saturate).
  static CurrentLoopGains ForBandwidth(const MotorParams& m, double bandwidth_rad_s, double period);
};

/// One joint's torque drive: the current reference is tau*/(k_t N), clamped to +-current_max.
class TorqueDrive {
 public:
  TorqueDrive() = default;
  TorqueDrive(const MotorParams& motor, const CurrentLoopGains& gains);
  /// A drive whose motor differs from the one its controller assumes: the current reference is
  /// tau*/(k_t N) with the controller's `nominal_torque_per_amp` (N*m/A at the joint), while the
  /// motor delivers its own k_t N i.
  TorqueDrive(const MotorParams& motor, const CurrentLoopGains& gains, double nominal_torque_per_amp);

  /// Advances the drive by `dt` seconds (a whole number of current-loop periods, or less) with
  /// the joint speed `joint_speed` (rad/s, from MuJoCo) held constant. Each period: PI sample
  /// (zero-order hold of u), then the exact solution of the armature's first-order ODE.
  void Step(double tau_ref, double joint_speed, double dt);

  /// Direct voltage drive (no current loop), for open-loop tests: same integration.
  void StepVoltage(double voltage, double joint_speed, double dt);

  double current() const { return i_; }          ///< A
  double voltage() const { return u_; }          ///< V, last applied
  double torque() const { return motor_.JointTorquePerAmp() * i_; }  ///< N*m at the joint
  /// The joint torque the controller infers from the measured current: nominal k_t N i.
  double torque_estimate() const { return nominal_per_amp_ * i_; }
  const MotorParams& motor() const { return motor_; }
  void Reset() { i_ = u_ = integral_ = 0.0; }
  /// Steady state delivering joint torque `tau` at rest (the drive already holds the arm when a
  /// run starts): i = tau/(k_t N), u = R i, and the PI integral that holds that voltage.
  void Preset(double tau);

 private:
  void Integrate(double u, double joint_speed, double h);

  MotorParams motor_;
  CurrentLoopGains gains_;
  double nominal_per_amp_ = 0.0;  // the controller's k_t N
  double i_ = 0.0, u_ = 0.0, integral_ = 0.0;
  double phase_ = 0.0;  // time left until the next PI sample, s
  double decay_h_ = -1.0, decay_ = 0.0;  // exp(-h R / L) for the last step h
};

}  // namespace ftlab
