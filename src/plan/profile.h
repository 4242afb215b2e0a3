// Time-scaling profiles s(t): 0 -> 1 over a duration, and the durations that limits require
// (pure math; no MuJoCo).
#pragma once

#include <string>
#include <vector>

#include "common/errors.h"

namespace ftlab {

/// s, ds/dt, d2s/dt2 at one time.
struct ProfileSample {
  double s = 0.0, ds = 0.0, dds = 0.0;
};

/// A rest-to-rest profile from s = 0 to s = 1.
///   quintic:     s = 10 u^3 - 15 u^4 + 6 u^5, u = t/T; zero velocity and acceleration at both
///                ends; peak ds = 1.875/T, peak dds = 5.7735/T^2 (10/sqrt(3)).
///   trapezoidal: constant acceleration for ta = r T, cruise, constant deceleration for ta
///                (r = 0.5: triangular); peak ds = 1/(T (1 - r)), dds = ds_peak / ta.
class Profile {
 public:
  enum class Kind { kQuintic, kTrapezoidal };

  static Profile Quintic(double duration);
  static Profile Trapezoidal(double duration, double accel_fraction);

  /// The shortest profile of `kind` that moves every distance[i] (>= 0, any unit) within
  /// max_velocity[i] and max_acceleration[i] (> 0), all dimensions synchronised on one s(t).
  /// Zero distances give a zero-length profile. Throws InputError for bad limits.
  static Profile ForLimits(Kind kind, const std::vector<double>& distance,
                           const std::vector<double>& max_velocity,
                           const std::vector<double>& max_acceleration);

  ProfileSample At(double t) const;  ///< clamps t to [0, duration]
  double duration() const { return T_; }
  Kind kind() const { return kind_; }
  double peak_velocity() const;      ///< max ds/dt
  double peak_acceleration() const;  ///< max |d2s/dt2|

  static Kind ParseKind(const std::string& name);  ///< "quintic" | "trapezoidal"

 private:
  Kind kind_ = Kind::kQuintic;
  double T_ = 0.0;
  double r_ = 0.5;  // accel fraction (trapezoidal)
};

/// A quintic ramp m0 -> m1 over N samples, evaluated n samples after its start: exactly m1 from
/// n >= N on (N <= 0: a step). A ramp time is rounded to whole controller samples.
double QuinticRamp(double m0, double m1, long n, long N);

}  // namespace ftlab
