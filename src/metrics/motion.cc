#include "metrics/motion.h"

#include <algorithm>
#include <cmath>

#include "metrics/run_metrics.h"
#include "orientation/rotation.h"

namespace ftlab {
namespace {

// Distance from x to the segment [a, b].
double SegmentDistance(const Vec3& x, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double L2 = ab.squaredNorm();
  const double u = L2 > 0 ? std::clamp((x - a).dot(ab) / L2, 0.0, 1.0) : 0.0;
  return (a + u * ab - x).norm();
}

}  // namespace

void MotionAccumulator::Add(const Sample& s, double ts, long samples_left) {
  ts_ = ts;
  const double F = s.F_p.norm();
  if (!(F > 0)) return;
  const Vec3 axis = s.F_p / F;
  const bool moving = s.path_speed > 0;
  const bool out_of_contact = s.contact.normal_force < kContactForceThreshold;
  if (moving) {
    moved_ = true;
    if (out_of_contact) {
      ++lost_;
    } else {
      normal_seen_ = true;
      normal_max_ = std::max(normal_max_, std::acos(std::clamp(-axis.dot(s.contact.normal_B), -1.0, 1.0)));
    }
    if (tcp_.empty()) {  // once: no allocation while the run goes on
      tcp_.reserve(std::max(1L, samples_left));
      ref_.reserve(tcp_.capacity());
      axis_.reserve(tcp_.capacity());
    }
    tcp_.push_back(s.p_BT);
    ref_.push_back(s.p_ref);
    axis_.push_back(axis);
    if (s.R_ref.allFinite()) orient_max_ = std::max(orient_max_, RotationDistance(s.R_BT, s.R_ref));
  }
  if (s.path_cruise) {
    ++cruise_;
    const double e = ErrorAlong(s.feedback.f, s.F_p, F);
    f_err_sq_ += e * e / (F * F);
    f_err_max_ = std::max(f_err_max_, std::abs(e) / F);
    ft_sum_ += s.contact.tangential_force;
    fn_sum_ += s.contact.normal_force;
  }
}

MotionMetrics MotionAccumulator::Result() const {
  MotionMetrics m;
  if (cruise_ > 0) {
    m.force_error_rms_pct = 100 * std::sqrt(f_err_sq_ / cruise_);
    m.force_error_max_pct = 100 * f_err_max_;
    m.friction_force_mean_N = ft_sum_ / cruise_;
    if (fn_sum_ > 0) m.friction_ratio = ft_sum_ / fn_sum_;
  }
  if (!moved_) return m;
  // The path: the polyline of the planned positions; each TCP sample's distance to it in the
  // surface (the plane normal to that sample's force axis), searched within +-1000 samples (1 s at
  // 1 kHz) of its own planned point (the lag is far smaller).
  const long n = static_cast<long>(tcp_.size()), W = 1000;
  double max = 0, sq = 0;
  for (long i = 0; i < n; ++i) {
    const Mat3 P = Mat3::Identity() - axis_[i] * axis_[i].transpose();
    const Vec3 x = P * tcp_[i];
    const long j0 = std::max(0L, i - W), j1 = std::min(n, i + W + 1);
    Vec3 a = P * ref_[j0];
    double d = (x - P * ref_[i]).norm();
    for (long j = j0; j + 1 < j1; ++j) {
      const Vec3 b = P * ref_[j + 1];
      d = std::min(d, SegmentDistance(x, a, b));
      a = b;
    }
    max = std::max(max, d);
    sq += d * d;
  }
  m.path_error_max_m = max;
  m.path_error_rms_m = std::sqrt(sq / n);
  m.orientation_error_max_rad = orient_max_;
  m.contact_lost_s = lost_ * ts_;
  if (normal_seen_) m.normal_angle_max_rad = normal_max_;
  return m;
}

}  // namespace ftlab
