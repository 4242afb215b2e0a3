#include "plan/profile.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/errors.h"

namespace ftlab {
namespace {
constexpr double kQuinticPeakV = 1.875;
const double kQuinticPeakA = 10.0 / std::sqrt(3.0);
}  // namespace

Profile Profile::Quintic(double duration) {
  Profile p;
  p.kind_ = Kind::kQuintic;
  p.T_ = std::max(0.0, duration);
  return p;
}

Profile Profile::Trapezoidal(double duration, double r) {
  if (!(r > 0 && r <= 0.5)) throw InputError("accel_fraction must be in (0, 0.5]");
  Profile p;
  p.kind_ = Kind::kTrapezoidal;
  p.T_ = std::max(0.0, duration);
  p.r_ = r;
  return p;
}

Profile::Kind Profile::ParseKind(const std::string& name) {
  if (name == "quintic") return Kind::kQuintic;
  if (name == "trapezoidal") return Kind::kTrapezoidal;
  throw InputError("unknown profile '" + name + "'; expected quintic or trapezoidal");
}

Profile Profile::ForLimits(Kind kind, const std::vector<double>& D, const std::vector<double>& v,
                           const std::vector<double>& a) {
  if (D.size() != v.size() || D.size() != a.size()) {
    throw InputError("profile limits: sizes differ");
  }
  for (size_t i = 0; i < D.size(); ++i) {
    if (!(v[i] > 0) || !(a[i] > 0) || !(D[i] >= 0) || !std::isfinite(D[i])) {
      throw InputError("profile limits must be > 0 and distances finite and >= 0");
    }
  }
  if (kind == Kind::kQuintic) {
    double T = 0.0;
    for (size_t i = 0; i < D.size(); ++i) {
      T = std::max({T, kQuinticPeakV * D[i] / v[i], std::sqrt(kQuinticPeakA * D[i] / a[i])});
    }
    return Quintic(T);
  }
  // Trapezoidal: the binding dimension's minimum-time shape (fraction r), then the duration
  // every dimension needs with that shape: ds_peak = 1/(T(1-r)), dds = 1/(T^2 r (1-r)).
  double T_bind = 0.0, r = 0.5;
  for (size_t i = 0; i < D.size(); ++i) {
    if (D[i] <= 0) continue;
    const bool triangular = D[i] < v[i] * v[i] / a[i];
    const double ta = triangular ? std::sqrt(D[i] / a[i]) : v[i] / a[i];
    const double Ti = triangular ? 2 * ta : D[i] / v[i] + ta;
    if (Ti > T_bind) T_bind = Ti, r = ta / Ti;
  }
  double T = T_bind;
  for (size_t i = 0; i < D.size(); ++i) {
    T = std::max({T, D[i] / (v[i] * (1 - r)), std::sqrt(D[i] / (a[i] * r * (1 - r)))});
  }
  return Trapezoidal(T, r);
}

ProfileSample Profile::At(double t) const {
  ProfileSample out;
  if (T_ <= 0.0 || t >= T_) {
    out.s = 1.0;
    return out;
  }
  if (t <= 0.0) return out;
  if (kind_ == Kind::kQuintic) {
    const double u = t / T_;
    out.s = u * u * u * (10 + u * (-15 + 6 * u));
    out.ds = 30 * u * u * (1 - u) * (1 - u) / T_;
    out.dds = 60 * u * (1 - u) * (1 - 2 * u) / (T_ * T_);
    return out;
  }
  const double ta = r_ * T_, vp = 1.0 / (T_ * (1 - r_)), ap = vp / ta;
  if (t < ta) {
    out = {0.5 * ap * t * t, ap * t, ap};
  } else if (t <= T_ - ta) {
    out = {0.5 * ap * ta * ta + vp * (t - ta), vp, 0.0};
  } else {
    const double tr = T_ - t;
    out = {1.0 - 0.5 * ap * tr * tr, ap * tr, -ap};
  }
  return out;
}

double Profile::peak_velocity() const {
  if (T_ <= 0) return 0.0;
  return kind_ == Kind::kQuintic ? kQuinticPeakV / T_ : 1.0 / (T_ * (1 - r_));
}

double Profile::peak_acceleration() const {
  if (T_ <= 0) return 0.0;
  return kind_ == Kind::kQuintic ? kQuinticPeakA / (T_ * T_) : 1.0 / (T_ * T_ * r_ * (1 - r_));
}

double QuinticRamp(double m0, double m1, long n, long N) {
  if (N <= 0 || n >= N) return m1;
  const double u = std::max(0.0, static_cast<double>(n) / static_cast<double>(N));
  return m0 + (m1 - m0) * u * u * u * (10 + u * (-15 + 6 * u));
}

}  // namespace ftlab
