// The run's metric observer on synthetic sample streams whose metrics are derived by hand.
#include "metrics/run_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

namespace ftlab {
namespace {

constexpr double kTs = 1e-3;

// One force phase from free space: 10 N along x; a 5 N load 30 ms after the touch for 50 ms.
RunMetricsSetup ForceSetup() {
  RunMetricsSetup s;
  s.ts = kTs;
  s.n_samples = 200;
  s.duration = 0.2;
  RunMetricsSetup::PhaseInfo ph;
  ph.name = "press";
  ph.kind = TaskKind::kForceTorque;
  ph.moves = true;
  ph.from_free_space = true;
  ph.F_magnitude = 10.0;
  ph.touch_threshold = 1.0;
  s.phases.push_back(ph);
  s.loads.push_back({0.03, 0.05, /*after_touch=*/true, 5.0, 0.0});
  return s;
}

// Touch at k = 50; a first-order response with time constant 5 samples; the load (from k 80)
// pushes the regulated force down by 2 N and the contact force by 3 N until the regulator
// recovers at k = 90.
Sample ForceSample(long k, bool touch) {
  Sample x;
  x.k = k;
  x.t = k * kTs;
  x.phase = 0;
  x.kind = TaskKind::kForceTorque;
  x.dir_F = Vec3::UnitX();
  x.q_err.setConstant(NAN);
  if (!touch || k < 50) {
    x.feedback.f = Vec3(0.01 * k, 0, 0);  // 0.49 N at most: below the threshold
    return x;
  }
  x.touched = true;
  x.touched_now = k == 50;
  x.F_p = Vec3(10, 0, 0);
  const double y = 10.0 * (1.0 - std::exp(-(k - 50) / 5.0));
  const bool load = k >= 80 && k < 90;
  x.feedback.f = Vec3(y - (load ? 2.0 : 0.0), 0, 0);
  x.sensor.f = x.computed.f = x.feedback.f;
  x.truth.f = Vec3(y - (load ? 3.0 : 0.0), 0, 0);
  return x;
}

TEST(RunMetrics, ForceStepFromFreeSpaceByHand) {
  RunMetrics m(ForceSetup());
  for (long k = 0; k < 200; ++k) m.OnSample(ForceSample(k, true));
  const nlohmann::json r = m.Result(std::nullopt, std::nullopt);
  EXPECT_TRUE(m.Failures().empty());
  // Settling (2% of 10 N): exp(-n/5) <= 0.02 from n = 20 on, so 20 samples = 20 ms.
  EXPECT_NEAR(r["force_settling_time_s"].get<double>(), 0.020, 1e-12);
  EXPECT_NEAR(r["force_overshoot_pct"].get<double>(), 0.0, 1e-12);
  // The load at sample 50 + 30 = 80: the settled window is [70, 79]; its last 10% holds one
  // sample, so the steady state is the mean over the last 3 before the load (77, 78, 79).
  double sse = 0;
  for (long k = 77; k < 80; ++k) sse += 10.0 * std::exp(-(k - 50) / 5.0);
  EXPECT_NEAR(r["force_steady_state_error_abs_N"].get<double>(), sse / 3, 1e-12);
  EXPECT_NEAR(r["force_steady_state_error_pct"].get<double>(), 100 * (sse / 3) / 10, 1e-10);
  // Load window [80, 130): peaks 2 N (regulated) and 3 N (workpiece), plus the response's own
  // remainder at k = 80; back within 2% of |Force_L| = 0.1 N at k = 90 (the remainder is
  // 10 exp(-40/5) = 0.003 N there), so 10 samples.
  EXPECT_NEAR(r["force_disturbance_peak_N"].get<double>(), 2.0 + 10 * std::exp(-30 / 5.0), 1e-12);
  EXPECT_NEAR(r["contact_force_disturbance_peak_N"].get<double>(), 3.0 + 10 * std::exp(-30 / 5.0),
              1e-12);
  EXPECT_NEAR(r["force_recovery_time_s"].get<double>(), 0.010, 1e-12);
  EXPECT_NEAR(r["contact_force_recovery_time_s"].get<double>(), 0.010, 1e-12);
  // RMS against the program over the touched samples 50..199.
  double sq = 0;
  for (long k = 50; k < 200; ++k) sq += std::pow(ForceSample(k, true).feedback.f.x() - 10, 2);
  EXPECT_NEAR(r["force_error_rms_N"].get<double>(), std::sqrt(sq / 150), 1e-12);
  // The program is at its final value from the touch on: settle_after = settling.
  EXPECT_NEAR(r["force_settle_after_setpoint_s"].get<double>(), 0.020, 1e-12);
  // What does not apply is null: joints (no joint reference), drift (an approach is a planned
  // motion), the tool-weight check (in contact at the end), the torque (no step).
  for (const char* k : {"joint_error_max_rad", "joint_error_final_rad", "tcp_drift_max_m",
                        "tool_weight_error_N", "torque_settling_time_s", "ikine_ft_error_Nm"}) {
    EXPECT_TRUE(r[k].is_null()) << k;
  }
  EXPECT_NEAR(r["force_phases"][0]["t_contact_s"].get<double>(), 0.050, 1e-12);
  EXPECT_NEAR(r["force_phases"][0]["t_load_s"].get<double>(), 0.080, 1e-12);

  // The tuner's sub-sample twins: the 0.2 N band's crossing on the straight line between samples
  // 19 (outside) and 20 (inside) after the touch, and the 0.1 N recovery band's between 89 and 90.
  const nlohmann::json fine = m.Ranking();
  const double e19 = 10 * std::exp(-19 / 5.0), e20 = 10 * std::exp(-20 / 5.0);
  EXPECT_NEAR(fine["force_settling_time_s"].get<double>(), (19 + (e19 - 0.2) / (e19 - e20)) * kTs,
              1e-12);
  const double r89 = 2 + 10 * std::exp(-39 / 5.0), r90 = 10 * std::exp(-40 / 5.0);
  EXPECT_NEAR(fine["force_recovery_time_s"].get<double>(), (9 + (r89 - 0.1) / (r89 - r90)) * kTs,
              1e-12);
  // The ground truth's: the same step (truth = the response before the load), and a recovery
  // from 3 N off the 0.1 N band between samples 89 and 90.
  EXPECT_NEAR(fine["contact_force_settling_time_s"].get<double>(),
              (19 + (e19 - 0.2) / (e19 - e20)) * kTs, 1e-12);
  const double c89 = 3 + 10 * std::exp(-39 / 5.0);
  EXPECT_NEAR(fine["contact_force_recovery_time_s"].get<double>(), (9 + (c89 - 0.1) / (c89 - r90)) * kTs,
              1e-12);
  // Between the sample before and the one reported.
  EXPECT_GT(fine["force_settling_time_s"].get<double>(), 0.019);
  EXPECT_LT(fine["force_settling_time_s"].get<double>(), 0.020);
  EXPECT_TRUE(fine["torque_settling_time_s"].is_null());
  // Never in metrics.json's object.
  for (const auto& [name, v] : r.items()) EXPECT_EQ(name.find("interp"), std::string::npos) << name;
}

TEST(RunMetrics, AForcePhaseThatNeverTouchesFailsNamingTheClosestApproach) {
  RunMetrics m(ForceSetup());
  for (long k = 0; k < 200; ++k) m.OnSample(ForceSample(k, false));
  const auto f = m.Failures();
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NE(f[0].find("phase 'press' never touched"), std::string::npos) << f[0];
  EXPECT_NE(f[0].find("1.99 N at t = 0.1990 s"), std::string::npos) << f[0];  // 0.01 * 199
  EXPECT_TRUE(m.Result(std::nullopt, std::nullopt)["force_settling_time_s"].is_null());
}

// Four samples of 1 ms: a hold (samples 0, 1), then a force phase (2, 3).
RunMetricsSetup HoldThenForceSetup() {
  RunMetricsSetup s;
  s.ts = kTs;
  s.n_samples = 4;
  s.duration = 0.004;
  RunMetricsSetup::PhaseInfo hold;
  hold.kind = TaskKind::kHold;
  RunMetricsSetup::PhaseInfo ft;
  ft.kind = TaskKind::kForceTorque;
  ft.k_start = 2;
  s.phases = {hold, ft};
  return s;
}

TEST(RunMetrics, JointErrorsOnlyWhereThereIsAJointReference) {
  const RunMetricsSetup s = HoldThenForceSetup();
  RunMetrics m(s);
  for (long k = 0; k < 4; ++k) {
    Sample x;
    x.k = k;
    x.phase = k < 2 ? 0 : 1;
    x.kind = k < 2 ? TaskKind::kHold : TaskKind::kForceTorque;
    x.q_err = k < 2 ? Vec6::Constant(0.1 * (k + 1)) : Vec6::Constant(NAN);
    m.OnSample(x);
  }
  const nlohmann::json r = m.Result(std::nullopt, std::nullopt);
  EXPECT_NEAR(r["joint_error_max_rad"].get<double>(), 0.2, 1e-15);
  EXPECT_NEAR(r["joint_error_rms_rad"].get<double>(), std::sqrt((0.01 + 0.04) / 2), 1e-15);
  EXPECT_TRUE(r["joint_error_final_rad"].is_null());  // the run ends in a force phase
  EXPECT_NEAR(r["tcp_drift_max_m"].get<double>(), 0.0, 0.0);  // nothing planned to move
}

// A part's accumulator (AddPart) is fed the force phase's samples only, each with its own record
// slots from its offset; its metrics and failures follow the core's, and its event ends the step.
TEST(RunMetrics, APartSeesItsForceSamplesAndItsSlots) {
  struct Recorder : PartAccumulator {
    std::vector<long> ks;
    std::vector<double> values;
    void Add(const Sample& s, const double* record, double) override {
      ks.push_back(s.k);
      values.push_back(record[0]);
    }
    void Put(nlohmann::json* out) const override { (*out)["recorder_samples"] = ks.size(); }
    std::vector<std::string> Failures() const override { return {"recorder failed"}; }
  };
  const RunMetricsSetup s = HoldThenForceSetup();
  RunMetrics m(s);
  auto rec = std::make_unique<Recorder>();
  const Recorder* r = rec.get();
  m.AddPart(std::move(rec), 3);
  for (long k = 0; k < 4; ++k) {
    Sample x;
    x.k = k;
    x.phase = k < 2 ? 0 : 1;
    x.kind = k < 2 ? TaskKind::kHold : TaskKind::kForceTorque;
    x.parts[3] = 10.0 + k;
    m.OnSample(x);
  }
  EXPECT_EQ(r->ks, (std::vector<long>{2, 3}));
  EXPECT_EQ(r->values, (std::vector<double>{12.0, 13.0}));
  EXPECT_EQ(m.Result(std::nullopt, std::nullopt)["recorder_samples"].get<size_t>(), 2u);
  ASSERT_FALSE(m.Failures().empty());
  EXPECT_EQ(m.Failures().back(), "recorder failed");
}

}  // namespace
}  // namespace ftlab
