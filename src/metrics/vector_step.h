// Metrics of a regulated 3-D vector (force or torque) per docs/metrics.md (pure math).
#pragma once

#include <optional>
#include <vector>

#include "common/types.h"
#include "metrics/step_metrics.h"

namespace ftlab {

struct VectorStepMetrics {
  std::optional<double> overshoot_pct;        ///< max over stepping components
  std::optional<double> settling_time_s;      ///< max over stepping components (2% of each step)
  std::optional<double> axis_spread_pct;      ///< (max-min)/max of those settling times
  std::optional<double> steady_state_error_pct;  ///< 100 mean|y - y1| (last 10% settled) / |y1|
  std::optional<double> steady_state_error_abs;  ///< same, in units of y
  std::optional<double> error_rms;            ///< RMS of |y - y_p| over [t0, t_phase_end] (y_p: the program)
  std::optional<double> disturbance_peak;     ///< max |y - y1| in [t_load, t_load_end)
  std::optional<double> recovery_time_s;      ///< from t_load, band 2% of the load's modulus
  /// Sub-sample twins of settling and recovery, at the interpolated band crossings (BandCrossing):
  /// they rank tuning candidates that tie at the sample period; never reported as metrics.
  std::optional<double> settling_time_interp_s, recovery_time_interp_s;
  bool never_settles = false;                 ///< a stepping component left its band at the end
  std::optional<BandMiss> settling_miss;      ///< then: the component furthest out of its band
  std::optional<BandMiss> recovery_miss;      ///< never recovers from the load
};

/// Folds the step metrics of the stepping components into `out`: the largest overshoot, the
/// slowest settling and the axis spread, or never_settles if one component does not settle.
void CombineComponentSteps(const std::vector<StepMetrics>& components, VectorStepMetrics* out);

/// y(t) steps from y0 to y1 at t0 (components stepping >= 5% of |y1 - y0|). Settling and steady
/// state are judged in [t0, t_settle_end] (up to the load); RMS over [t0, t_phase_end]; the load
/// at t_load (NaN: none) with modulus load_modulus is judged in [t_load, t_load_end) (until the
/// next event: its release or another load).
VectorStepMetrics AnalyzeVectorStep(const std::vector<double>& t, const std::vector<Vec3>& y,
                                    const Vec3& y0, const Vec3& y1, double t0, double t_settle_end,
                                    double t_phase_end, double t_load, double load_modulus,
                                    double t_load_end);

}  // namespace ftlab
