// The registry of operations' parts: what derives from its list (slots, columns, metrics, keys)
// against the stored baselines, the CSV's header and the scenario schema.
#include "ops/registry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "control/builtin_laws.h"
#include "metrics/metric_names.h"
#include "ops/force_torque/force_torque.h"
#include "ops/move/move.h"
#include "ops/phase_kind.h"
#include "scenario/scenario.h"
#include "scenario/scenario_keys.h"
#include "sim/timeseries_log.h"
#include "test_util.h"

namespace ftlab::ops {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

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

// The phase kinds: the `controller:` choices in registration order, each kind's keys in its
// variant of phases[] after every phase's, its law a task law serving it, and a section two kinds
// share declared once.
TEST(Registry, PhaseKindsGiveTheControllersTheirKeysAndLaws) {
  EXPECT_EQ(PhaseKindNames(),
            (std::vector<std::string>{"joint_pd", "move", "hold", "force_torque"}));
  EXPECT_EQ(FindPhaseKind("polish"), nullptr);
  const std::vector<std::string> common = {"name", "controller", "law", "duration"};
  for (const PhaseKind* kind : PhaseKinds()) {
    EXPECT_EQ(FindPhaseKind(kind->Name()), kind);
    const SectionSpec* sec = ScenarioSchema().Find("phases[]", kind->Name());
    ASSERT_NE(sec, nullptr) << kind->Name();
    EXPECT_EQ(sec->variant, kind->Name());
    ASSERT_GE(sec->keys.size(), common.size() + kind->Keys().size());
    for (size_t i = 0; i < common.size(); ++i) EXPECT_EQ(sec->keys[i].name, common[i]);
    for (const KeySpec& k : kind->Keys()) EXPECT_TRUE(sec->Declares(k.name)) << k.name;
    // Each shipped kind runs the task law the seed's controllers name, written here by hand,
    // and that law lists the kind among its tasks.
    const std::map<std::string, std::string> laws = {{"joint_pd", "joint_pd"},
                                                     {"move", "joint_pid"},
                                                     {"hold", "joint_pid"},
                                                     {"force_torque", "ft_pid"}};
    EXPECT_EQ(kind->Law(), laws.at(kind->Name()));
    const LawFactory* law = TaskLaws().Find(kind->Law());
    ASSERT_NE(law, nullptr) << kind->Name();
    EXPECT_EQ(&KindLaw(*kind), law);
    EXPECT_NE(std::find(law->tasks.begin(), law->tasks.end(), kind->Name()), law->tasks.end());
  }
  EXPECT_TRUE(ScenarioSchema().Find("phases[]", "hold")->Declares("gains"));
  EXPECT_FALSE(ScenarioSchema().Find("phases[]", "hold")->Declares("target_pose"));
  int poses = 0;
  for (const SectionSpec& s : ScenarioSchema().sections) poses += s.path == "phases[].target_pose";
  EXPECT_EQ(poses, 1);  // joint_pd's and move's, once
}

// A scenario's phases as their kinds read them: each spec is its kind's type, and what the run
// asks of it follows the kind (a force phase ends off its plan and touches; a hold does not).
TEST(Registry, EachPhaseIsReadByItsKind) {
  const Scenario s =
      LoadScenario(test::SourcePath("examples/scenarios/follow_line_then_move.yaml"));
  ASSERT_GE(s.phases.size(), 2u);
  bool force = false, move = false;
  for (const Phase& ph : s.phases) {
    ASSERT_NE(ph.kind, nullptr);
    EXPECT_EQ(ph.kind->Name(), ph.controller);
    if (ph.controller == "force_torque") {
      force = true;
      EXPECT_NE(dynamic_cast<const ForceTorqueSpec*>(ph.spec.get()), nullptr);
      EXPECT_TRUE(ph.spec->EndsOffPlan() && ph.spec->Touches());
    } else if (ph.controller == "move") {
      move = true;
      EXPECT_NE(dynamic_cast<const MoveSpec*>(ph.spec.get()), nullptr);
      EXPECT_FALSE(ph.spec->EndsOffPlan() || ph.spec->Touches() || ph.spec->ComputedFeedback());
      EXPECT_TRUE(ph.spec->Parts().empty());
    }
  }
  EXPECT_TRUE(force && move);
  EXPECT_NE(ErrorOf([] {
              LoadScenario(test::SourcePath("scenarios/hold.yaml"), {"phases.0.controller=polish"});
            }).find("expected one of 'joint_pd' 'move' 'hold' 'force_torque'"),
            std::string::npos);
}

}  // namespace
}  // namespace ftlab::ops
