// The streaming accumulators against the batch analyses (the reference: they read whole series)
// on randomised step responses: second-order steps with noise, ringing, late excursions, loads,
// samples outside the windows, and signals that never settle.
#include "metrics/streaming.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ftlab {
namespace {

void ExpectSame(const std::optional<double>& a, const std::optional<double>& b, const char* what) {
  ASSERT_EQ(a.has_value(), b.has_value()) << what;
  if (a) EXPECT_EQ(*a, *b) << what;
}

void ExpectSame(const std::optional<BandMiss>& a, const std::optional<BandMiss>& b,
                const char* what) {
  ASSERT_EQ(a.has_value(), b.has_value()) << what;
  if (!a) return;
  EXPECT_EQ(a->t_left, b->t_left) << what;
  EXPECT_EQ(a->t_end, b->t_end) << what;
  EXPECT_EQ(a->error, b->error) << what;
  EXPECT_EQ(a->band, b->band) << what;
  EXPECT_EQ(a->axis, b->axis) << what;
}

struct Signal {
  std::vector<double> t;
  std::vector<Vec3> y;
};

// A damped response from y0 to y1 starting at t_step, with a load bump at t_load, noise, and
// optionally a late excursion (so it does not settle until the end) or a constant offset.
Signal MakeSignal(std::mt19937_64& rng, const Vec3& y0, const Vec3& y1, double t_step,
                  double t_load, bool late_excursion) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  const double zeta = 0.3 + 0.9 * u(rng), w = 40 + 80 * u(rng), noise = 0.003 * u(rng);
  const double dt = 1e-3, T = 0.6 + 0.4 * u(rng);
  Signal s;
  for (double t = 0; t < T; t += dt) {
    double x = 0;
    if (t >= t_step) {
      const double tau = t - t_step;
      if (zeta < 1) {
        const double wd = w * std::sqrt(1 - zeta * zeta);
        x = 1 - std::exp(-zeta * w * tau) * (std::cos(wd * tau) + zeta * w / wd * std::sin(wd * tau));
      } else {
        x = 1 - (1 + w * tau) * std::exp(-w * tau);
      }
    }
    Vec3 y = y0 + x * (y1 - y0);
    if (t >= t_load) y += 0.3 * (y1 - y0) * std::exp(-30 * (t - t_load)) * (t - t_load) * 30;
    if (late_excursion && t > T - 0.01) y += 0.5 * (y1 - y0);
    for (int c = 0; c < 3; ++c) y[c] += noise * n(rng);
    s.t.push_back(t);
    s.y.push_back(y);
  }
  return s;
}

TEST(Streaming, StepAndDisturbanceEqualTheBatchAnalyses) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Signal s = MakeSignal(rng, Vec3(0, 0, 0), Vec3(1, -2, 0.5), 0.05, 0.3, trial % 7 == 0);
    std::vector<double> y(s.t.size());
    for (size_t k = 0; k < y.size(); ++k) y[k] = s.y[k][trial % 3];
    const double y0 = 0.0, y1 = Vec3(1, -2, 0.5)[trial % 3];
    const double t0 = 0.05, t_end = trial % 2 ? 0.3 : 10.0;  // a load window, or to the end
    StepAccumulator acc(y0, y1, t0, t_end);
    DisturbanceAccumulator dist(y1, 0.3, 0.5, 0.02);
    for (size_t k = 0; k < y.size(); ++k) {
      acc.Add(s.t[k], y[k]);
      dist.Add(s.t[k], y[k]);
    }
    const StepMetrics a = acc.Result(), b = AnalyzeStep(s.t, y, y0, y1, t0, t_end);
    ExpectSame(a.overshoot_pct, b.overshoot_pct, "overshoot");
    ExpectSame(a.settling_time_s, b.settling_time_s, "settling");
    ExpectSame(a.settling_time_interp_s, b.settling_time_interp_s, "settling interp");
    ExpectSame(a.steady_state_error_abs, b.steady_state_error_abs, "sse abs");
    ExpectSame(a.steady_state_error_pct, b.steady_state_error_pct, "sse pct");
    ExpectSame(a.error_rms, b.error_rms, "rms");
    ExpectSame(a.settling_miss, b.settling_miss, "settling miss");
    EXPECT_EQ(a.settling_miss.has_value(), !a.settling_time_s.has_value());
    const DisturbanceMetrics da = dist.Result(), db = AnalyzeDisturbance(s.t, y, y1, 0.3, 0.5, 0.02);
    ExpectSame(da.peak, db.peak, "peak");
    ExpectSame(da.recovery_s, db.recovery_s, "recovery");
    ExpectSame(da.recovery_interp_s, db.recovery_interp_s, "recovery interp");
    ExpectSame(da.recovery_miss, db.recovery_miss, "recovery miss");
    // The crossing lies in the sample period before the reported time.
    if (a.settling_time_s && *a.settling_time_s > 0) {
      EXPECT_GT(*a.settling_time_interp_s, *a.settling_time_s - 1e-3 - 1e-12);
      EXPECT_LE(*a.settling_time_interp_s, *a.settling_time_s + 1e-12);
    }
  }
}

TEST(Streaming, VectorStepEqualsTheBatchAnalysis) {
  std::mt19937_64 rng(12);
  int settled = 0, never = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 y0 = trial % 3 ? Vec3::Zero() : Vec3(0, 0, 2);
    const Vec3 y1(10, 0.2 * (trial % 5), trial % 4 ? -5 : 0);
    const bool late = trial % 9 == 0;
    const Signal s = MakeSignal(rng, y0, y1, 0.02, 0.25, late);
    const double t0 = 0.02, t_load = trial % 2 ? 0.25 : NAN;
    const double t_settle_end = trial % 2 ? 0.25 : s.t.back(), t_phase_end = s.t.back();
    const double t_load_end = trial % 3 ? t_phase_end : 0.4;
    VectorStepAccumulator acc(y0, y1, t0, t_settle_end, t_phase_end, t_load, 3.0, t_load_end);
    for (size_t k = 0; k < s.t.size(); ++k) acc.Add(s.t[k], s.y[k]);
    const VectorStepMetrics a = acc.Result();
    const VectorStepMetrics b =
        AnalyzeVectorStep(s.t, s.y, y0, y1, t0, t_settle_end, t_phase_end, t_load, 3.0, t_load_end);
    EXPECT_EQ(a.never_settles, b.never_settles);
    ExpectSame(a.overshoot_pct, b.overshoot_pct, "overshoot");
    ExpectSame(a.settling_time_s, b.settling_time_s, "settling");
    ExpectSame(a.axis_spread_pct, b.axis_spread_pct, "spread");
    ExpectSame(a.steady_state_error_abs, b.steady_state_error_abs, "sse abs");
    ExpectSame(a.steady_state_error_pct, b.steady_state_error_pct, "sse pct");
    ExpectSame(a.error_rms, b.error_rms, "rms");
    ExpectSame(a.disturbance_peak, b.disturbance_peak, "peak");
    ExpectSame(a.recovery_time_s, b.recovery_time_s, "recovery");
    ExpectSame(a.settling_time_interp_s, b.settling_time_interp_s, "settling interp");
    ExpectSame(a.recovery_time_interp_s, b.recovery_time_interp_s, "recovery interp");
    ExpectSame(a.settling_miss, b.settling_miss, "settling miss");
    ExpectSame(a.recovery_miss, b.recovery_miss, "recovery miss");
    EXPECT_EQ(a.settling_miss.has_value(), a.never_settles);
    (b.never_settles ? never : settled)++;
    // Memory: only the tail of the window is kept.
    EXPECT_LE(acc.kept(), s.t.size() / 10 + 2);
  }
  EXPECT_GT(settled, 50);  // both branches exercised
  EXPECT_GT(never, 5);
}

TEST(Streaming, PositioningEqualsTheBatchAnalysis) {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 100; ++trial) {
    const Vec3 p0(0.4, -0.1, 0.3), p1(0.5, trial % 2 ? -0.1 : 0.1, 0.2);
    const Signal s = MakeSignal(rng, p0, p1, 0.1, 10.0, trial % 11 == 0);
    PositioningSeries ps;
    Vec6 q0, q1, q_ext;
    q0 << 0, 0.5, -1, 0.2, 0, 0.3;
    q1 << 0.4, 0.5, -0.7, 0.1, 0.02, 0.3;
    q_ext = q1;
    q_ext[0] = 0.45;
    const double t0 = 0.1, t_end = 0.5;
    PositioningAccumulator acc(p0, p1, q0, q1, q_ext, t0, t_end);
    for (size_t k = 0; k < s.t.size(); ++k) {
      const double x = (s.y[k][0] - p0[0]) / (p1[0] - p0[0]);  // the joints follow the same shape
      const Vec6 q = q0 + x * (q1 - q0);
      ps.t.push_back(s.t[k]);
      ps.p.push_back(s.y[k]);
      ps.q.push_back(q);
      acc.Add(s.t[k], s.y[k], q);
    }
    const PositioningMetrics a = acc.Result(), b = AnalyzePositioning(ps, p0, p1, q0, q1, q_ext, t0, t_end);
    EXPECT_EQ(a.never_settles, b.never_settles);
    ExpectSame(a.position_overshoot_pct, b.position_overshoot_pct, "overshoot");
    for (int c = 0; c < 3; ++c) ExpectSame(a.settling_xyz_s[c], b.settling_xyz_s[c], "settling");
    for (int c = 0; c < 3; ++c) {
      ExpectSame(a.settling_xyz_interp_s[c], b.settling_xyz_interp_s[c], "settling interp");
    }
    ExpectSame(a.settling_spread_xyz_pct, b.settling_spread_xyz_pct, "spread");
    ExpectSame(a.joint_overshoot_pct, b.joint_overshoot_pct, "joint overshoot");
  }
}

}  // namespace
}  // namespace ftlab

namespace ftlab {
namespace {

// Hand-derived distances to the polyline (0,0,0) -> (1,0,0) -> (1,1,0).
TEST(Polyline, DistanceToSegmentsAndCorners) {
  const std::vector<Vec3> path = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)};
  size_t k = 99;
  EXPECT_DOUBLE_EQ(DistanceToPolyline(path, Vec3(0.5, 0.3, 0.4), 0, 10, &k), 0.5);  // above segment 0
  EXPECT_EQ(k, 0u);
  EXPECT_DOUBLE_EQ(DistanceToPolyline(path, Vec3(1.2, 0.7, 0), 0, 10, &k), 0.2);  // beside segment 1
  EXPECT_EQ(k, 1u);
  EXPECT_DOUBLE_EQ(DistanceToPolyline(path, Vec3(-3, 4, 0), 0, 10), 5.0);  // beyond the start
  EXPECT_DOUBLE_EQ(DistanceToPolyline(path, Vec3(1, 1, 2), 0, 10), 2.0);   // above the end
  // The search window: only segment 1 -> the corner point (1,0,0) is nearest on it.
  EXPECT_DOUBLE_EQ(DistanceToPolyline(path, Vec3(0.5, -0.5, 0), 1, 10), std::sqrt(0.5));
}

}  // namespace
}  // namespace ftlab
