// Discrete PID regulator at sample time Ts (pure math; no MuJoCo).
#pragma once

#include <limits>
#include <string>

namespace ftlab {

/// Gains and limits of one DiscretePid.
struct PidGains {
  double kp = 0.0;   ///< output per unit error
  double ki = 0.0;   ///< output per (unit error * s)
  double kd = 0.0;   ///< output per (unit error / s)
  double tf = 0.0;   ///< s, derivative low-pass time constant (0 = unfiltered)
  double ts = 1e-3;  ///< s, sample time
  double u_min = -std::numeric_limits<double>::infinity();  ///< output limit
  double u_max = std::numeric_limits<double>::infinity();
  bool derivative_on_measurement = true;  ///< no derivative kick on setpoint steps
  bool IsValid(std::string* error) const;
};

/// u_k = clamp(kp e_k + I_k + D_k + ff_k, u_min, u_max), e_k = r_k - y_k, with
///   I_k = I_{k-1} + ki Ts e_k            (skipped when the output is saturated and e_k pushes it
///                                          further: conditional-integration anti-windup)
///   D_k = (tf D_{k-1} - kd (x_k - x_{k-1})) / (tf + Ts) with x = y (on measurement, sign -) or
///         x = -e (on error): the backward-Euler filtered derivative kd s / (tf s + 1).
/// The first sample has no derivative (no previous value).
class DiscretePid {
 public:
  DiscretePid() = default;
  explicit DiscretePid(const PidGains& gains) : g_(gains) {}

  /// One sample: reference r, measurement y, feed-forward ff (added before the limit).
  double Update(double r, double y, double ff = 0.0);
  void Reset() { integral_ = derivative_ = 0.0, has_prev_ = false, saturated_ = false; }
  /// Sets the integral so that the next output starts at `u` for zero error (bumpless start).
  void PresetIntegral(double u) { integral_ = u; }

  double integral() const { return integral_; }
  bool saturated() const { return saturated_; }
  const PidGains& gains() const { return g_; }

 private:
  PidGains g_;
  double integral_ = 0.0, derivative_ = 0.0, prev_x_ = 0.0;
  bool has_prev_ = false, saturated_ = false;
};

}  // namespace ftlab
