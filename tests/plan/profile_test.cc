#include "plan/profile.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ftlab {
namespace {

// Numerically measured peaks and endpoint values of a profile scaled by `distance`.
void ExpectRespectsLimits(const Profile& p, double distance, double v_max, double a_max) {
  double v_peak = 0, a_peak = 0, prev_s = 0, prev_v = 0;
  const int n = 20000;
  const double h = p.duration() / n;
  for (int k = 1; k <= n; ++k) {
    const ProfileSample s = p.At(k * h);
    // Velocity and acceleration from finite differences (independent of the formulas).
    const double v = (s.s - prev_s) / h * distance, a = (v - prev_v) / h;
    v_peak = std::max(v_peak, std::abs(v));
    if (k > 1) a_peak = std::max(a_peak, std::abs(a));
    prev_s = s.s, prev_v = v;
  }
  EXPECT_LE(v_peak, v_max * (1 + 1e-3));
  EXPECT_LE(a_peak, a_max * (1 + 2e-2));
  EXPECT_EQ(p.At(p.duration()).s, 1.0);  // hits the endpoint exactly
  EXPECT_EQ(p.At(0).s, 0.0);
  EXPECT_EQ(p.At(p.duration()).ds, 0.0);
}

TEST(Profile, QuinticByHand) {
  const Profile p = Profile::Quintic(2.0);
  EXPECT_NEAR(p.At(1.0).s, 0.5, 1e-15);                 // symmetric
  EXPECT_NEAR(p.At(1.0).ds, 30 * 0.0625 / 2.0, 1e-15);  // 30 u^2 (1-u)^2 / T at u = 1/2
  EXPECT_NEAR(p.At(1.0).dds, 0.0, 1e-15);
  EXPECT_NEAR(p.At(0.5).s, 10 / 64.0 - 15 / 256.0 + 6 / 1024.0, 1e-15);
}

TEST(Profile, DurationsForLimitsRespectThemAndOneBinds) {
  for (auto kind : {Profile::Kind::kQuintic, Profile::Kind::kTrapezoidal}) {
    // Three dimensions; each limit must hold, and the slowest must be at its limit.
    const std::vector<double> D = {1.0, 0.2, 2.0}, v = {1.0, 0.5, 3.0}, a = {2.0, 4.0, 1.5};
    const Profile p = Profile::ForLimits(kind, D, v, a);
    double worst = 0;
    for (size_t i = 0; i < D.size(); ++i) {
      ExpectRespectsLimits(p, D[i], v[i], a[i]);
      worst = std::max({worst, D[i] * p.peak_velocity() / v[i], D[i] * p.peak_acceleration() / a[i]});
    }
    EXPECT_NEAR(worst, 1.0, 1e-9);  // time-optimal for this shape
  }
}

TEST(Profile, TrapezoidalByHand) {
  // D = 1, v = 1, a = 2: ta = 0.5 s, cruise 0.5 s, T = 1.5 s.
  const Profile p = Profile::ForLimits(Profile::Kind::kTrapezoidal, {1.0}, {1.0}, {2.0});
  EXPECT_NEAR(p.duration(), 1.5, 1e-12);
  EXPECT_NEAR(p.At(0.5).s, 0.25, 1e-12);
  EXPECT_NEAR(p.At(0.75).ds, 1.0, 1e-12);
  // Short move: triangular, D = 0.1, v = 1, a = 2: ta = sqrt(0.05).
  const Profile t = Profile::ForLimits(Profile::Kind::kTrapezoidal, {0.1}, {1.0}, {2.0});
  EXPECT_NEAR(t.duration(), 2 * std::sqrt(0.05), 1e-12);
  EXPECT_THROW(Profile::ForLimits(Profile::Kind::kQuintic, {1.0}, {0.0}, {1.0}),
               InputError);
}

}  // namespace
}  // namespace ftlab
