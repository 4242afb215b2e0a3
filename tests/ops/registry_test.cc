// The registry of operations' parts: what derives from its list (slots, columns, metrics, keys)
// against the stored baselines, the CSV's header and the scenario schema.
#include "ops/registry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "metrics/metric_names.h"
#include "scenario/scenario_keys.h"
#include "sim/timeseries_log.h"
#include "test_util.h"

namespace ftlab::ops {
namespace {

TEST(Registry, EveryScalarMetricOfTheStoredBaselinesIsKnown) {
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
  EXPECT_TRUE(
      names.count("lift_off_clearance_m"));  // a part's, in the follow_line_program baseline
  for (const std::string& n : names) {
    if (n.find("_peak_A") != std::string::npos || n.find("_peak_V") != std::string::npos) continue;
    EXPECT_TRUE(IsKnownMetric(n)) << n;
  }
  EXPECT_FALSE(IsKnownMetric("lift_off_height_m"));
  // The core's first, then the parts'; no name twice.
  ASSERT_GT(AllMetrics().size(), KnownMetrics().size());
  EXPECT_EQ(AllMetrics()[0].name, KnownMetrics()[0].name);
  EXPECT_EQ(AllMetrics()[KnownMetrics().size()].name,
            ForceParts().front().part->Metrics().front().name);
  std::set<std::string> unique;
  for (const MetricDoc& m : AllMetrics()) EXPECT_TRUE(unique.insert(m.name).second) << m.name;
}

TEST(Registry, SlotsColumnsAndTheSchemaFollowTheList) {
  int next = 0;
  for (const RegisteredPart& r : ForceParts()) {
    EXPECT_EQ(r.offset, next) << r.part->Key().name;
    next += static_cast<int>(r.part->Columns().size());
  }
  EXPECT_LE(next, kPartSlots);
  // timeseries.csv: the parts' columns close the header, in slot order (the CSV has kept
  // `lift_off` last since it was added).
  const std::vector<Column> columns = LogColumns();
  const std::vector<PartColumn> parts = PartColumns();
  ASSERT_EQ(static_cast<int>(parts.size()), next);
  for (size_t i = 0; i < parts.size(); ++i) {
    EXPECT_EQ(columns[columns.size() - parts.size() + i].name, parts[i].name);
    const double idle = IdleRecord()[i];  // NaN for a value without meaning outside its part
    EXPECT_TRUE(idle == parts[i].idle || (std::isnan(idle) && std::isnan(parts[i].idle))) << i;
  }
  EXPECT_EQ(columns.back().name, "lift_off");
  EXPECT_EQ(columns[columns.size() - 5].name, "screw_angle");  // as before screwing was a part
  // The schema: the phase key in the force_torque variant, the section under phases[].
  const SectionSpec* ft = ScenarioSchema().Find("phases[]", "force_torque");
  ASSERT_NE(ft, nullptr);
  EXPECT_TRUE(ft->Declares("lift_off"));
  EXPECT_FALSE(ScenarioSchema().Find("phases[]", "move")->Declares("lift_off"));
  const SectionSpec* sec = ScenarioSchema().Find("phases[].lift_off", "");
  ASSERT_NE(sec, nullptr);
  EXPECT_EQ(sec->Names(), (std::vector<std::string>{"after", "ramp_time", "speed", "distance"}));
}

}  // namespace
}  // namespace ftlab::ops
