// The core's metric table: each id names its own entry, and the ground-truth twins are found by
// name (tests/ops/registry_test.cc checks the stored baselines' names against it and the parts').
#include "metrics/metric_names.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace ftlab {
namespace {

TEST(MetricNames, EachIdNamesItsOwnEntry) {
  // Hand-picked ids across the table, against the names as written in docs/metrics.md.
  EXPECT_STREQ(MetricName(MetricId::kJointErrorMaxRad), "joint_error_max_rad");
  EXPECT_STREQ(MetricName(MetricId::kForceOvershootPct), "force_overshoot_pct");
  EXPECT_STREQ(MetricName(MetricId::kForceTorqueSettlingRatio), "force_torque_settling_ratio");
  EXPECT_STREQ(MetricName(MetricId::kForceRecoveryTimeS), "force_recovery_time_s");
  EXPECT_STREQ(MetricName(MetricId::kContactTorqueSettlingTimeS), "contact_torque_settling_time_s");
  ASSERT_EQ(KnownMetrics().size(), static_cast<size_t>(MetricId::kCount));
  for (size_t i = 0; i < KnownMetrics().size(); ++i) {
    EXPECT_EQ(static_cast<size_t>(KnownMetrics()[i].id), i) << KnownMetrics()[i].name;
    EXPECT_STRNE(MetricScopeText(KnownMetrics()[i].scope), "") << KnownMetrics()[i].name;
    EXPECT_GT(std::string(KnownMetrics()[i].meaning).size(), 10u) << KnownMetrics()[i].name;
  }
}

TEST(MetricNames, TheGroundTruthTwinIsTheContactMetric) {
  EXPECT_EQ(ContactTwinName("force_overshoot_pct"), "contact_force_overshoot_pct");
  EXPECT_EQ(ContactTwinName("torque_recovery_time_s"), "contact_torque_recovery_time_s");
  EXPECT_THROW(ContactTwinName("force_torque_settling_ratio"), std::logic_error);
  EXPECT_THROW(ContactTwinName("no_such_metric"), std::logic_error);
}

}  // namespace
}  // namespace ftlab
