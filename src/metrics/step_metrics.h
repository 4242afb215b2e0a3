// Step-response and disturbance metrics over sampled signals, as defined in docs/metrics.md
// (pure math; recomputable from timeseries.csv).
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

namespace ftlab {

/// The steady-state error is the mean over the last 10% of the settled window, and over at least
/// this many samples at the end of the window (docs/metrics.md).
constexpr size_t kSteadyStateMinSamples = 3;

/// Why a settling or recovery time is null: the signal was outside its band at the window's end
/// (it never settles), not a metric that does not apply. Times in the analysis' unit.
struct BandMiss {
  double t_left = 0;  ///< the first sample of the last stretch outside the band
  double t_end = 0;   ///< the window's last sample (outside)
  double error = 0;   ///< |y - y1| there
  double band = 0;    ///< the band's half-width
  int axis = -1;      ///< the vector component that misses (-1: a scalar or the modulus)
};

/// Metrics of one regulated signal y(t) whose setpoint steps from y0 to y1 at t0.
struct StepMetrics {
  std::optional<double> overshoot_pct;           ///< 100*max(0, max (y-y1)*sign(y1-y0)) / s
  std::optional<double> settling_time_s;         ///< from t0; nullopt if it never settles (2%)
  /// The same at the interpolated band crossing (sub-sample; ranks tuning candidates only).
  std::optional<double> settling_time_interp_s;
  std::optional<double> steady_state_error_pct;  ///< over the last 10% of the settled window
  std::optional<double> steady_state_error_abs;  ///< same window, units of y
  std::optional<double> error_rms;               ///< RMS of y - y1 over [t0, t_end], units of y
  std::optional<BandMiss> settling_miss;         ///< set when it never settles
};

/// Analyses samples (t[i], y[i]) with t ascending, restricted to t0 <= t <= t_end.
/// s = |y1 - y0| must be > 0 for overshoot/settling (else they are nullopt). The percentage
/// steady-state error is nullopt for y1 = 0 (the _abs twin still applies).
StepMetrics AnalyzeStep(const std::vector<double>& t, const std::vector<double>& y, double y0,
                        double y1, double t0, double t_end);

/// Response to a load applied at t_load, until t_next (exclusive).
struct DisturbanceMetrics {
  std::optional<double> peak;        ///< max |y - y1| in [t_load, t_next), units of y
  std::optional<double> recovery_s;  ///< from t_load until |y-y1| stays within band; nullopt if never
  std::optional<double> recovery_interp_s;  ///< the same at the interpolated band crossing
  std::optional<BandMiss> recovery_miss;    ///< set when it never recovers
};

/// band_abs: the recovery band in units of y (docs/metrics.md: 2% of the load's modulus).
DisturbanceMetrics AnalyzeDisturbance(const std::vector<double>& t, const std::vector<double>& y,
                                      double y1, double t_load, double t_next, double band_abs);

/// Where y - y1, linear between a sample outside the band (t_out, e_out; |e_out| > band) and the
/// next one inside (t_in, e_in), crosses the band's edge on e_out's side: the sub-sample time a
/// signal enters its band, by which tuning ranks candidates that tie at the sample period.
double BandCrossing(double t_out, double e_out, double t_in, double e_in, double band);

/// 100*(max-min)/max over the given settling times; nullopt if any is missing or all are 0.
std::optional<double> SettlingSpreadPct(const std::vector<std::optional<double>>& times);

}  // namespace ftlab
