// A physics test bench without the arm: a tool tip (a sphere on three slide joints) pressed on a
// flat face with a constant normal force and pushed along it, in MuJoCo directly. It measures what
// a contact setting makes of Coulomb friction: the creep while the tangential force stays below
// the cone (stick), the force at which the tip breaks away, and the friction ratio F_t/F_n, the
// normal force's steadiness and the contact's openings while it slides at a given speed. Every
// force is the contact list's (mj_contactForce), the ground truth.
#pragma once

#include <array>
#include <string>

namespace ftlab {

/// One contact setting of the probe (MuJoCo's option and geom attributes) and its load.
struct ContactSettings {
  double mu = 0.5;                                     ///< sliding friction of both geoms
  double timestep = 5e-4;                              ///< s
  double time_constant = 0.005;                        ///< s, solref[0]
  double damping_ratio = 1.0;                          ///< solref[1]
  std::array<double, 3> solimp = {0.95, 0.99, 0.001};  ///< dmin, dmax, width (m)
  double impratio = 1.0;                               ///< frictional-to-normal impedance ratio
  std::string cone = "elliptic";                       ///< "elliptic" or "pyramidal"
  int condim = 3;                    ///< 3 (sliding) or 6 (with torsional and rolling)
  int noslip_iterations = 0;         ///< MuJoCo's post-solve that removes the friction's slip
  std::string integrator = "Euler";  ///< "Euler" or "RK4"
  std::string solver = "Newton";     ///< "Newton", "CG" or "PGS"
  int iterations = 50;               ///< the solver's iteration limit
  double tip_radius = 0.01;          ///< m: the shipped probe's 10 mm sphere
  double tip_mass = 0.5;             ///< kg
  double normal_force = 20.0;        ///< N, pressing the tip on the face
  /// kg: an inertia on one of the tip's slide joints, whose axes are skewed 45° between the
  /// face's normal and the push. The contact's inverse inertia then couples its normal and
  /// tangential directions, as an arm's does at its tool (0: a point mass, no coupling).
  double coupling = 0.0;
  /// The settings as one line ("mu 0.5 dt 0.5 ms solref 0.005 1 ...") for tables.
  std::string Describe() const;
};

/// The probe's MJCF (tip and face) for `c`.
std::string ContactProbeMjcf(const ContactSettings& c);

/// What the tip did under a constant tangential force below the cone.
struct StickResult {
  double load_ratio = 0;   ///< F_t applied / (mu F_n)
  double creep_speed = 0;  ///< m/s, the tip's mean speed along the push, settled
};

/// Pushes the tip with F_t = load_ratio * mu * F_n (ramped in 0.1 s), held `hold_s`; the creep is
/// measured over the hold's second half.
StickResult ProbeStick(const ContactSettings& c, double load_ratio, double hold_s = 1.0);

/// F_t / F_n at which the tip breaks away (its speed first exceeds 1 mm/s) under a tangential
/// force ramped at mu F_n per `ramp_s` seconds (from 0 to 1.5 mu F_n over 1.5 ramp_s).
double ProbeBreakaway(const ContactSettings& c, double ramp_s = 2.0);

/// What the tip did while dragged along the face at a constant speed.
struct SlideResult {
  double speed = 0;           ///< m/s, commanded
  double slip_speed = 0;      ///< m/s, the tip's mean speed over the window
  double friction_ratio = 0;  ///< mean F_t / mean F_n over the window
  double fn_mean = 0, fn_min = 0, fn_max = 0, fn_std = 0;  ///< N, the normal force
  double open_fraction = 0;  ///< share of the window's steps without contact force
  bool finite = true;        ///< the simulation stayed finite
};

/// Drags the tip by a damped spring whose end moves at `speed` for `duration` s (after 0.2 s of
/// settling under the normal force); the window is the second half of the drag.
SlideResult ProbeSlide(const ContactSettings& c, double speed, double duration = 1.0);

}  // namespace ftlab
