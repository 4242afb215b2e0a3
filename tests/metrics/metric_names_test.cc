// The metric table: each id names its own entry, the names are the ones metrics.json has always
// used (the stored baselines), and the ground-truth twins are found by name.
#include "metrics/metric_names.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "test_util.h"

namespace ftlab {
namespace {

TEST(MetricNames, EachIdNamesItsOwnEntry) {
  // Hand-picked ids across the table, against the names as written in docs/metrics.md.
  EXPECT_STREQ(MetricName(MetricId::kJointErrorMaxRad), "joint_error_max_rad");
  EXPECT_STREQ(MetricName(MetricId::kForceOvershootPct), "force_overshoot_pct");
  EXPECT_STREQ(MetricName(MetricId::kForceTorqueSettlingRatio), "force_torque_settling_ratio");
  EXPECT_STREQ(MetricName(MetricId::kLiftOffClearanceM), "lift_off_clearance_m");
  EXPECT_STREQ(MetricName(MetricId::kContactTorqueSettlingTimeS), "contact_torque_settling_time_s");
  ASSERT_EQ(KnownMetrics().size(), static_cast<size_t>(MetricId::kCount));
  for (size_t i = 0; i < KnownMetrics().size(); ++i) {
    EXPECT_EQ(static_cast<size_t>(KnownMetrics()[i].id), i) << KnownMetrics()[i].name;
    EXPECT_STRNE(MetricScopeText(KnownMetrics()[i].scope), "") << KnownMetrics()[i].name;
    EXPECT_GT(std::string(KnownMetrics()[i].meaning).size(), 10u) << KnownMetrics()[i].name;
  }
}

TEST(MetricNames, EveryScalarMetricOfTheStoredBaselinesIsInTheTable) {
  // The baselines hold what metrics.json wrote when they were made (nested entries flattened:
  // "force_phases.0.t_load_s", "motor_current_peak_A.3").
  std::set<std::string> names;
  const std::regex key("\"([a-z_A-Z0-9.]+)\": \\{\\s*\"abs\"");
  for (const auto& e : std::filesystem::directory_iterator(test::SourcePath("tests/baselines"))) {
    std::ifstream f(e.path());
    std::stringstream text;
    text << f.rdbuf();
    const std::string s = text.str();
    for (std::sregex_iterator it(s.begin(), s.end(), key), end; it != end; ++it) {
      const std::string n = (*it)[1];
      if (n.find('.') == std::string::npos && n != "settling_time_xyz_s") names.insert(n);
    }
  }
  ASSERT_GT(names.size(), 50u);
  for (const std::string& n : names) {
    if (n.find("_peak_A") != std::string::npos || n.find("_peak_V") != std::string::npos) continue;
    EXPECT_TRUE(IsKnownMetric(n)) << n;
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
