#include "metrics/step_metrics.h"

#include <algorithm>
#include <cmath>

namespace ftlab {
namespace {

// Index range [begin, end) of samples with lo <= t <= hi.
std::pair<size_t, size_t> Window(const std::vector<double>& t, double lo, double hi) {
  const size_t b = std::lower_bound(t.begin(), t.end(), lo) - t.begin();
  const size_t e = std::upper_bound(t.begin(), t.end(), hi) - t.begin();
  return {b, std::max(b, e)};
}

// Time from t_start after which |y - y1| <= band until the window ends; nullopt if the last sample
// is outside the band. `interp`: the same at the interpolated crossing (BandCrossing).
// `miss`: why, when the last sample is outside (from where the last stretch outside starts).
std::optional<double> TimeToStayWithin(const std::vector<double>& t, const std::vector<double>& y,
                                       size_t b, size_t e, double y1, double band, double t_start,
                                       std::optional<double>* interp,
                                       std::optional<BandMiss>* miss) {
  *interp = std::nullopt;
  *miss = std::nullopt;
  if (b >= e) return std::nullopt;
  if (std::abs(y[e - 1] - y1) > band) {
    size_t left = e - 1;
    while (left > b && std::abs(y[left - 1] - y1) > band) --left;
    *miss = BandMiss{t[left], t[e - 1], std::abs(y[e - 1] - y1), band};
    return std::nullopt;
  }
  for (size_t i = e; i-- > b;) {
    if (std::abs(y[i] - y1) > band) {
      *interp = BandCrossing(t[i], y[i] - y1, t[i + 1], y[i + 1] - y1, band) - t_start;
      return t[i + 1] - t_start;
    }
  }
  *interp = 0.0;
  return 0.0;
}

}  // namespace

StepMetrics AnalyzeStep(const std::vector<double>& t, const std::vector<double>& y, double y0,
                        double y1, double t0, double t_end) {
  StepMetrics out;
  const auto [b, e] = Window(t, t0, t_end);
  if (b >= e) return out;
  double sum_sq = 0.0;
  for (size_t i = b; i < e; ++i) sum_sq += (y[i] - y1) * (y[i] - y1);
  out.error_rms = std::sqrt(sum_sq / static_cast<double>(e - b));

  const double s = std::abs(y1 - y0);
  double settle_abs = t0;  // start of the settled window
  if (s > 0.0) {
    const double dir = y1 > y0 ? 1.0 : -1.0;
    double worst = 0.0;
    for (size_t i = b; i < e; ++i) worst = std::max(worst, (y[i] - y1) * dir);
    out.overshoot_pct = 100.0 * worst / s;
    out.settling_time_s = TimeToStayWithin(t, y, b, e, y1, 0.02 * s, t0, &out.settling_time_interp_s,
                                           &out.settling_miss);
    if (!out.settling_time_s) return out;  // never settles: no steady state either
    settle_abs = t0 + *out.settling_time_s;
  }
  const double t_last = t[e - 1];
  auto [sb, se] = Window(t, t_last - 0.1 * (t_last - settle_abs), t_last);
  sb = std::min(sb, e >= b + kSteadyStateMinSamples ? e - kSteadyStateMinSamples : b);
  double sum_abs = 0.0;
  for (size_t i = sb; i < se; ++i) sum_abs += std::abs(y[i] - y1);
  out.steady_state_error_abs = sum_abs / static_cast<double>(se - sb);
  if (y1 != 0.0) out.steady_state_error_pct = 100.0 * *out.steady_state_error_abs / std::abs(y1);
  return out;
}

DisturbanceMetrics AnalyzeDisturbance(const std::vector<double>& t, const std::vector<double>& y,
                                      double y1, double t_load, double t_next, double band_abs) {
  DisturbanceMetrics out;
  auto [b, e] = Window(t, t_load, t_next);
  if (e > b && t[e - 1] >= t_next) --e;  // t_next is exclusive
  if (b >= e) return out;
  double peak = 0.0;
  for (size_t i = b; i < e; ++i) peak = std::max(peak, std::abs(y[i] - y1));
  out.peak = peak;
  out.recovery_s = TimeToStayWithin(t, y, b, e, y1, band_abs, t_load, &out.recovery_interp_s,
                                    &out.recovery_miss);
  return out;
}

double BandCrossing(double t_out, double e_out, double t_in, double e_in, double band) {
  const double edge = e_out > 0 ? band : -band;
  return t_out + (t_in - t_out) * (e_out - edge) / (e_out - e_in);
}

std::optional<double> SettlingSpreadPct(const std::vector<std::optional<double>>& times) {
  if (times.empty()) return std::nullopt;
  double lo = INFINITY, hi = 0.0;
  for (const auto& x : times) {
    if (!x) return std::nullopt;
    lo = std::min(lo, *x);
    hi = std::max(hi, *x);
  }
  if (hi <= 0.0) return std::nullopt;
  return 100.0 * (hi - lo) / hi;
}

}  // namespace ftlab
