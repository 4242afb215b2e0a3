// A shipped scenario run in memory: its timeseries.csv table, read by column name.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sim/runner.h"
#include "test_util.h"

namespace ftlab::test {

struct Table {
  TimeseriesTable t;
  int Col(const std::string& name) const {
    for (size_t i = 0; i < t.columns.size(); ++i) {
      if (t.columns[i].name == name) return static_cast<int>(i);
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double At(size_t row, const std::string& name) const {
    return t.values[row * t.columns.size() + Col(name)];
  }
  Vec3 At3(size_t row, const std::string& a, const std::string& b, const std::string& c) const {
    return Vec3(At(row, a), At(row, b), At(row, c));
  }
};

/// Runs scenario `rel` (source-relative) with `sets` applied; no files written.
inline Table RunTable(const std::string& rel, const std::vector<std::string>& sets = {}) {
  Scenario s = LoadScenario(SourcePath(rel), sets);
  const RunPlan plan = PlanScenario(s);
  Table tab;
  RunOptions o;
  o.write_outputs = false;
  o.table = &tab.t;
  const RunResult r = RunScenario(s, plan, o);
  EXPECT_LE(r.ExitCode(), 1) << r.diagnostic;
  return tab;
}

/// The one-line error of loading scenario `file` (a full path) with `set` applied; "" if it loads.
inline std::string LoadError(const std::string& file, const std::string& set) {
  try {
    LoadScenario(file, {set});
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

}  // namespace ftlab::test
