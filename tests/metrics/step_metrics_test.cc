#include "metrics/step_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ftlab {
namespace {

TEST(StepMetrics, HandComputedOvershootSettlingAndError) {
  // Step 0 -> 10 at t0 = 0; samples every 0.1 s.
  const std::vector<double> t = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  const std::vector<double> y = {0.0, 5.0, 11.0, 10.5, 9.9, 10.1, 10.0, 10.0, 10.0, 10.1, 10.1};
  const StepMetrics m = AnalyzeStep(t, y, 0.0, 10.0, 0.0, 1.0);
  ASSERT_TRUE(m.overshoot_pct && m.settling_time_s && m.steady_state_error_pct && m.error_rms);
  EXPECT_NEAR(*m.overshoot_pct, 10.0, 1e-12);  // (11 - 10) / 10
  // Band 0.2: last sample outside is 10.5 at t = 0.3, so settled from t = 0.4.
  EXPECT_NEAR(*m.settling_time_s, 0.4, 1e-12);
  // Settled window [0.4, 1.0]: last 10% = [0.94, 1.0] holds one sample, so docs/metrics.md's "at
  // least the last 3 samples" takes 0.8, 0.9, 1.0: |e| = 0, 0.1, 0.1 -> mean 0.2 / 3.
  EXPECT_NEAR(*m.steady_state_error_abs, 0.2 / 3, 1e-12);
  EXPECT_NEAR(*m.steady_state_error_pct, 100 * (0.2 / 3) / 10, 1e-12);
  double sq = 0;
  for (double v : y) sq += (v - 10) * (v - 10);
  EXPECT_NEAR(*m.error_rms, std::sqrt(sq / 11), 1e-12);
}

TEST(StepMetrics, DownwardStepAndNeverSettling) {
  const std::vector<double> t = {0, 1, 2, 3};
  // 10 -> 0 going below 0 by 0.5 = 5% overshoot, then leaving the band at the end.
  const std::vector<double> y = {10, -0.5, 0.0, 1.0};
  const StepMetrics m = AnalyzeStep(t, y, 10.0, 0.0, 0.0, 3.0);
  EXPECT_NEAR(*m.overshoot_pct, 5.0, 1e-12);
  EXPECT_FALSE(m.settling_time_s.has_value());
  EXPECT_FALSE(m.steady_state_error_pct.has_value());
  // Why: outside the 2% band (0.2) from t = 3 (|1.0 - 0| = 1.0) to the window's end.
  ASSERT_TRUE(m.settling_miss.has_value());
  EXPECT_EQ(m.settling_miss->t_left, 3.0);
  EXPECT_EQ(m.settling_miss->t_end, 3.0);
  EXPECT_NEAR(m.settling_miss->error, 1.0, 1e-12);
  EXPECT_NEAR(m.settling_miss->band, 0.2, 1e-12);
  // Two samples outside at the end: the stretch starts at the first of them.
  const StepMetrics m2 = AnalyzeStep({0, 1, 2, 3, 4}, {10, 0.1, -0.5, 1.0, 0.7}, 10.0, 0.0, 0.0, 4.0);
  ASSERT_TRUE(m2.settling_miss.has_value());
  EXPECT_EQ(m2.settling_miss->t_left, 2.0);
  EXPECT_EQ(m2.settling_miss->t_end, 4.0);
  EXPECT_NEAR(m2.settling_miss->error, 0.7, 1e-12);
  // One that settles has no miss.
  EXPECT_FALSE(AnalyzeStep({0, 1, 2}, {10, 0.1, 0.0}, 10.0, 0.0, 0.0, 2.0).settling_miss);
}

TEST(StepMetrics, NoOvershootIsZeroAndWindowRespected) {
  const std::vector<double> t = {0, 1, 2, 3, 4};
  const std::vector<double> y = {100, 0, 5, 8, 10};  // sample at t=0 is before t0 = 0.5
  const StepMetrics m = AnalyzeStep(t, y, 0.0, 10.0, 0.5, 4.0);
  EXPECT_DOUBLE_EQ(*m.overshoot_pct, 0.0);
  EXPECT_NEAR(*m.settling_time_s, 4.0 - 0.5, 1e-12);
}

TEST(Disturbance, PeakAndRecoveryByHand) {
  const std::vector<double> t = {0, 1, 2, 3, 4, 5, 6};
  const std::vector<double> y = {20, 20, 23, 21, 20.3, 20.1, 25};  // t = 6 is the next event
  const DisturbanceMetrics d = AnalyzeDisturbance(t, y, 20.0, 1.0, 6.0, 0.4);
  EXPECT_NEAR(*d.peak, 3.0, 1e-12);
  EXPECT_NEAR(*d.recovery_s, 4.0 - 1.0, 1e-12);  // last outside 0.4 band: t = 3
  EXPECT_FALSE(d.recovery_miss);
  // Still 0.5 N off when the window ends: it never recovers, outside since t = 4.
  const DisturbanceMetrics n = AnalyzeDisturbance(t, {20, 20, 23, 21, 20.5, 20.5, 25}, 20.0, 1.0,
                                                  6.0, 0.4);
  EXPECT_FALSE(n.recovery_s);
  ASSERT_TRUE(n.recovery_miss);
  EXPECT_EQ(n.recovery_miss->t_left, 2.0);
  EXPECT_EQ(n.recovery_miss->t_end, 5.0);
  EXPECT_NEAR(n.recovery_miss->error, 0.5, 1e-12);
}

TEST(StepMetrics, SubSampleSettlingAtTheInterpolatedBandCrossing) {
  const std::vector<double> t = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5};
  // From below: 9.5 (e -0.5) at 0.2 outside the 0.2 band, 9.9 (e -0.1) at 0.3 inside; the line
  // reaches e = -0.2 three quarters of the way: 0.275 s (the sample rule: 0.3 s).
  {
    const StepMetrics m = AnalyzeStep(t, {0, 5, 9.5, 9.9, 10, 10}, 0.0, 10.0, 0.0, 0.5);
    EXPECT_NEAR(*m.settling_time_s, 0.3, 1e-12);
    EXPECT_NEAR(*m.settling_time_interp_s, 0.275, 1e-12);
  }
  // From above, through the band: 10.5 (e 0.5) at 0.1, 9.9 (e -0.1) at 0.2 -> e = 0.2 at 0.15.
  {
    const StepMetrics m = AnalyzeStep(t, {0, 10.5, 9.9, 10, 10, 10}, 0.0, 10.0, 0.0, 0.5);
    EXPECT_NEAR(*m.settling_time_s, 0.2, 1e-12);
    EXPECT_NEAR(*m.settling_time_interp_s, 0.15, 1e-12);
  }
  // Inside from the first sample: 0; never settling: neither.
  EXPECT_NEAR(*AnalyzeStep(t, {10, 10, 10, 10, 10, 10}, 0.0, 10.0, 0.0, 0.5).settling_time_interp_s,
              0.0, 0.0);
  EXPECT_FALSE(AnalyzeStep(t, {0, 5, 10, 10, 10, 5}, 0.0, 10.0, 0.0, 0.5).settling_time_interp_s);
  // Recovery: last outside the 0.4 band at t = 3 (e 1), inside at 4 (e 0.3): e = 0.4 at 3 + 6/7.
  const DisturbanceMetrics d =
      AnalyzeDisturbance({0, 1, 2, 3, 4, 5, 6}, {20, 20, 23, 21, 20.3, 20.1, 25}, 20.0, 1.0, 6.0, 0.4);
  EXPECT_NEAR(*d.recovery_interp_s, 2.0 + 6.0 / 7.0, 1e-12);
}

TEST(SettlingSpread, Definition) {
  EXPECT_NEAR(*SettlingSpreadPct({0.02, 0.025, 0.02}), 20.0, 1e-12);
  EXPECT_FALSE(SettlingSpreadPct({0.02, std::nullopt}).has_value());
}

}  // namespace
}  // namespace ftlab
