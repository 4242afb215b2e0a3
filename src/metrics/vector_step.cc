#include "metrics/vector_step.h"

#include <algorithm>
#include <cmath>

#include "metrics/step_metrics.h"

namespace ftlab {

void CombineComponentSteps(const std::vector<StepMetrics>& components, VectorStepMetrics* out) {
  std::vector<std::optional<double>> settling;
  for (const StepMetrics& m : components) {
    if (m.overshoot_pct) out->overshoot_pct = std::max(out->overshoot_pct.value_or(0.0), *m.overshoot_pct);
    settling.push_back(m.settling_time_s);
    if (!m.settling_time_s) out->never_settles = true;
    const auto& miss = m.settling_miss;
    if (miss && (!out->settling_miss || miss->error / miss->band >
                                            out->settling_miss->error / out->settling_miss->band)) {
      out->settling_miss = miss;
    }
  }
  if (!settling.empty() && !out->never_settles) {
    double worst = 0;
    for (const auto& s : settling) worst = std::max(worst, *s);
    out->settling_time_s = worst;
    double worst_interp = 0;
    for (const StepMetrics& m : components) {
      worst_interp = std::max(worst_interp, m.settling_time_interp_s.value_or(0.0));
    }
    out->settling_time_interp_s = worst_interp;
    out->axis_spread_pct = SettlingSpreadPct(settling);
  }
}

VectorStepMetrics AnalyzeVectorStep(const std::vector<double>& t, const std::vector<Vec3>& y,
                                    const Vec3& y0, const Vec3& y1, double t0, double t_settle_end,
                                    double t_phase_end, double t_load, double load_modulus,
                                    double t_load_end) {
  VectorStepMetrics out;
  const size_t n = t.size();
  if (n == 0) return out;
  std::vector<double> comp(n), err(n);
  for (size_t k = 0; k < n; ++k) err[k] = (y[k] - y1).norm();

  // Per stepping component: overshoot and settling within the settle window.
  const double modulus = (y1 - y0).norm();
  std::vector<StepMetrics> components;
  for (int c = 0; c < 3 && modulus > 0; ++c) {
    if (std::abs(y1[c] - y0[c]) < 0.05 * modulus) continue;
    for (size_t k = 0; k < n; ++k) comp[k] = y[k][c];
    components.push_back(AnalyzeStep(t, comp, y0[c], y1[c], t0, t_settle_end));
    if (components.back().settling_miss) components.back().settling_miss->axis = c;
  }
  CombineComponentSteps(components, &out);
  // Steady state of the vector error over the last 10% of the settled window.
  if (!out.never_settles) {
    const double settle_abs = t0 + out.settling_time_s.value_or(0.0);
    const StepMetrics e = AnalyzeStep(t, err, 0.0, 0.0, settle_abs, t_settle_end);
    // (AnalyzeStep with a zero step returns the mean |err| of the last 10% as the _abs twin.)
    out.steady_state_error_abs = e.steady_state_error_abs;
    if (e.steady_state_error_abs && y1.norm() > 0) {
      out.steady_state_error_pct = 100.0 * *e.steady_state_error_abs / y1.norm();
    }
  }
  // RMS over the whole phase.
  double sum = 0;
  size_t cnt = 0;
  for (size_t k = 0; k < n; ++k) {
    if (t[k] < t0 || t[k] > t_phase_end) continue;
    sum += err[k] * err[k];
    ++cnt;
  }
  if (cnt) out.error_rms = std::sqrt(sum / cnt);
  if (std::isfinite(t_load)) {
    const DisturbanceMetrics d =
        AnalyzeDisturbance(t, err, 0.0, t_load, t_load_end, 0.02 * load_modulus);
    out.disturbance_peak = d.peak;
    out.recovery_time_s = d.recovery_s;
    out.recovery_time_interp_s = d.recovery_interp_s;
    out.recovery_miss = d.recovery_miss;
  }
  return out;
}

}  // namespace ftlab
