#include "metrics/streaming.h"

#include <algorithm>
#include <cmath>

namespace ftlab {

void StayWithin::Add(double t, double y) {
  any_ = true;
  const double e = y - y1_;
  if (std::abs(e) > band_) {
    if (!last_outside_) t_left_ = t;
    last_outside_ = ever_outside_ = true;
  } else if (last_outside_) {
    last_outside_ = false;
    t_back_in_ = t;
    t_cross_ = BandCrossing(t_prev_, e_prev_, t, e, band_);
  }
  t_prev_ = t;
  e_prev_ = e;
}

std::optional<double> StayWithin::Since(double t_start) const { return Entered(t_back_in_, t_start); }

std::optional<double> StayWithin::SinceInterpolated(double t_start) const {
  return Entered(t_cross_, t_start);
}

std::optional<BandMiss> StayWithin::Missed() const {
  if (!any_ || !last_outside_) return std::nullopt;
  return BandMiss{t_left_, t_prev_, std::abs(e_prev_), band_};
}

std::optional<double> StayWithin::Entered(double t_in, double t_start) const {
  if (!any_ || last_outside_) return std::nullopt;
  if (!ever_outside_) return 0.0;
  return t_in - t_start;
}

void TailMean::Add(double t, double v) {
  kept_.emplace_back(t, v);
  // Any later end T >= t has its window start at or after T - 0.1 (T - t0) >= t - 0.1 (t - t0);
  // the margin keeps rounding from ever dropping a sample the final window would count.
  const double drop_before = t - 0.1 * (t - t0_) - 1e-9 * (1.0 + std::abs(t));
  while (kept_.size() - head_ > kSteadyStateMinSamples && kept_[head_].first < drop_before) ++head_;
  if (head_ > 64 && 2 * head_ > kept_.size()) {
    kept_.erase(kept_.begin(), kept_.begin() + static_cast<std::ptrdiff_t>(head_));
    head_ = 0;
  }
}

std::optional<double> TailMean::Mean(double start) const {
  if (head_ >= kept_.size()) return std::nullopt;
  const double t_last = kept_.back().first;
  if (t_last < start) return std::nullopt;
  const double lo = t_last - 0.1 * (t_last - start);
  double sum = 0.0;
  long n = 0;
  for (size_t i = head_; i < kept_.size(); ++i) {
    const auto& [t, v] = kept_[i];
    if (t < lo && i + kSteadyStateMinSamples < kept_.size()) continue;
    sum += v;
    ++n;
  }
  return sum / static_cast<double>(n);
}

StepAccumulator::StepAccumulator(double y0, double y1, double t0, double t_end, bool steady_state)
    : y0_(y0),
      y1_(y1),
      t0_(t0),
      t_end_(t_end),
      steady_state_(steady_state),
      settle_(y1, 0.02 * std::abs(y1 - y0)),
      tail_(t0) {}

void StepAccumulator::Add(double t, double y) {
  if (t < t0_ || t > t_end_) return;
  ++n_;
  sum_sq_ += (y - y1_) * (y - y1_);
  worst_ = std::max(worst_, (y - y1_) * (y1_ > y0_ ? 1.0 : -1.0));
  settle_.Add(t, y);
  if (steady_state_) tail_.Add(t, std::abs(y - y1_));
}

StepMetrics StepAccumulator::Result() const {
  StepMetrics out;
  if (n_ == 0) return out;
  out.error_rms = std::sqrt(sum_sq_ / static_cast<double>(n_));
  const double s = std::abs(y1_ - y0_);
  double settle_abs = t0_;
  if (s > 0.0) {
    out.overshoot_pct = 100.0 * worst_ / s;
    out.settling_time_s = settle_.Since(t0_);
    out.settling_time_interp_s = settle_.SinceInterpolated(t0_);
    out.settling_miss = settle_.Missed();
    if (!out.settling_time_s) return out;
    settle_abs = t0_ + *out.settling_time_s;
  }
  if (!steady_state_) return out;
  out.steady_state_error_abs = tail_.Mean(settle_abs);
  if (out.steady_state_error_abs && y1_ != 0.0) {
    out.steady_state_error_pct = 100.0 * *out.steady_state_error_abs / std::abs(y1_);
  }
  return out;
}

DisturbanceAccumulator::DisturbanceAccumulator(double y1, double t_load, double t_next,
                                               double band_abs)
    : y1_(y1), t_load_(t_load), t_next_(t_next), recover_(y1, band_abs) {}

void DisturbanceAccumulator::Add(double t, double y) {
  if (t < t_load_ || t >= t_next_) return;
  any_ = true;
  peak_ = std::max(peak_, std::abs(y - y1_));
  recover_.Add(t, y);
}

DisturbanceMetrics DisturbanceAccumulator::Result() const {
  DisturbanceMetrics out;
  if (!any_) return out;
  out.peak = peak_;
  out.recovery_s = recover_.Since(t_load_);
  out.recovery_interp_s = recover_.SinceInterpolated(t_load_);
  out.recovery_miss = recover_.Missed();
  return out;
}

VectorStepAccumulator::VectorStepAccumulator(const Vec3& y0, const Vec3& y1, double t0,
                                             double t_settle_end, double t_phase_end,
                                             double t_load, double load_modulus, double t_load_end)
    : y0_(y0),
      y1_(y1),
      t0_(t0),
      t_settle_end_(t_settle_end),
      t_phase_end_(t_phase_end),
      t_load_(t_load),
      err_tail_(t0),
      dist_(0.0, t_load, t_load_end, 0.02 * load_modulus) {
  const double modulus = (y1 - y0).norm();
  for (int c = 0; c < 3 && modulus > 0; ++c) {
    if (std::abs(y1[c] - y0[c]) < 0.05 * modulus) continue;
    stepping_.push_back(c);
    comp_[c] = StepAccumulator(y0[c], y1[c], t0, t_settle_end, /*steady_state=*/false);
  }
}

void VectorStepAccumulator::Add(double t, const Vec3& y, const Vec3& y_p) {
  const double err = (y - y1_).norm();
  for (int c : stepping_) comp_[c].Add(t, y[c]);
  if (t >= t0_ && t <= t_settle_end_) err_tail_.Add(t, err);
  if (t >= t0_ && t <= t_phase_end_) {
    const double e = (y - y_p).norm();
    sum_sq_ += e * e;
    ++n_rms_;
  }
  if (std::isfinite(t_load_)) dist_.Add(t, err);
  any_settle_ = true;
}

VectorStepMetrics VectorStepAccumulator::Result() const {
  VectorStepMetrics out;
  if (!any_settle_) return out;
  std::vector<StepMetrics> components;
  for (int c : stepping_) {
    components.push_back(comp_[c].Result());
    if (components.back().settling_miss) components.back().settling_miss->axis = c;
  }
  CombineComponentSteps(components, &out);
  if (!out.never_settles) {
    const double settle_abs = t0_ + out.settling_time_s.value_or(0.0);
    out.steady_state_error_abs = err_tail_.Mean(settle_abs);
    if (out.steady_state_error_abs && y1_.norm() > 0) {
      out.steady_state_error_pct = 100.0 * *out.steady_state_error_abs / y1_.norm();
    }
  }
  if (n_rms_) out.error_rms = std::sqrt(sum_sq_ / static_cast<double>(n_rms_));
  if (std::isfinite(t_load_)) {
    const DisturbanceMetrics d = dist_.Result();
    out.disturbance_peak = d.peak;
    out.recovery_time_s = d.recovery_s;
    out.recovery_time_interp_s = d.recovery_interp_s;
    out.recovery_miss = d.recovery_miss;
  }
  return out;
}

PositioningAccumulator::PositioningAccumulator(const Vec3& p0, const Vec3& p1, const Vec6& q0,
                                               const Vec6& q1, const Vec6& q_extreme, double t0,
                                               double t_end)
    : p0_(p0), p1_(p1), q0_(q0), q1_(q1), q_extreme_(q_extreme), t0_(t0), t_end_(t_end) {
  const double modulus = (p1 - p0).norm();
  for (int c = 0; c < 3; ++c) {
    axis_steps_[c] = modulus > 0 && std::abs(p1[c] - p0[c]) >= 0.05 * modulus;
    if (axis_steps_[c]) axis_[c] = StepAccumulator(p0[c], p1[c], t0, t_end, false);
  }
  const double q_modulus = (q1 - q0).norm();
  for (int j = 0; j < 6; ++j) {
    joint_steps_[j] = q_modulus > 0 && std::abs(q1[j] - q0[j]) >= 0.05 * q_modulus;
  }
}

void PositioningAccumulator::Add(double t, const Vec3& p, const Vec6& q) {
  ++n_;
  for (int c = 0; c < 3; ++c) {
    if (axis_steps_[c]) axis_[c].Add(t, p[c]);
  }
  if (t < t0_ || t > t_end_) return;
  for (int j = 0; j < 6; ++j) {
    if (!joint_steps_[j]) continue;
    const double dir = q1_[j] - q0_[j] > 0 ? 1.0 : -1.0;
    joint_worst_[j] = std::max(joint_worst_[j], (q[j] - q_extreme_[j]) * dir);
  }
}

PositioningMetrics PositioningAccumulator::Result() const {
  PositioningMetrics out;
  std::vector<std::optional<double>> stepping;
  for (int c = 0; c < 3; ++c) {
    if (!axis_steps_[c]) continue;
    const StepMetrics m = axis_[c].Result();
    if (m.overshoot_pct) {
      out.position_overshoot_pct = std::max(out.position_overshoot_pct.value_or(0.0), *m.overshoot_pct);
    }
    out.settling_xyz_s[c] = m.settling_time_s;
    out.settling_xyz_interp_s[c] = m.settling_time_interp_s;
    if (!m.settling_time_s) out.never_settles = true;
    if (m.settling_miss) out.settling_miss_xyz[c] = m.settling_miss;
    stepping.push_back(m.settling_time_s);
  }
  out.settling_spread_xyz_pct = SettlingSpreadPct(stepping);
  for (int j = 0; j < 6; ++j) {
    if (!joint_steps_[j]) continue;
    out.joint_overshoot_pct = std::max(out.joint_overshoot_pct.value_or(0.0),
                                       100.0 * joint_worst_[j] / std::abs(q1_[j] - q0_[j]));
  }
  return out;
}

}  // namespace ftlab
