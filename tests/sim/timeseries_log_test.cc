// The time-series observer: one column table, every value from the sample it names.
#include "sim/timeseries_log.h"

#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "test_util.h"

namespace ftlab {
namespace {

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(cell);
  return out;
}

TEST(TimeseriesLog, ColumnNamesAreUniqueAndCarryUnits) {
  std::set<std::string> names;
  for (const Column& c : LogColumns()) EXPECT_TRUE(names.insert(c.name).second) << c.name;
  EXPECT_EQ(LogColumns().front().name, "t");
  EXPECT_EQ(LogColumns()[2].name, "q1");
}

TEST(TimeseriesLog, RowsHoldTheSampleAndDerivedColumns) {
  const std::string path = test::TempDir("log") + "/timeseries.csv";
  {
    TimeseriesLog log(path, 2);
    Sample s;
    s.kind = TaskKind::kForceTorque;
    s.q = (Vec6() << 1, 2, 3, 4, 5, 6).finished();
    s.F_p = Vec3(0, 0, -20);
    s.feedback.f = Vec3(0, 0, -19.5);
    s.touched = true;
    for (long k = 0; k < 5; ++k) {
      s.k = k;
      s.t = k * 1e-3;
      log.OnSample(s);  // every 2nd sample: k = 0, 2, 4
    }
    s.kind = TaskKind::kHold;  // outside force phases the wrench program is NaN
    s.k = 6;
    log.OnSample(s);
    log.Commit();
  }
  std::stringstream in(test::ReadFile(path));
  std::string header, line;
  std::getline(in, header);
  const auto h = Split(header);
  auto col = [&](const std::string& name) {
    for (size_t i = 0; i < h.size(); ++i) {
      if (h[i] == name) return i;
    }
    ADD_FAILURE() << name;
    return size_t{0};
  };
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) rows.push_back(Split(line));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1][col("t[s]")], "0.002");
  EXPECT_EQ(rows[1][col("q3[rad]")], "3");
  EXPECT_EQ(rows[1][col("F_pz[N]")], "-20");
  EXPECT_EQ(rows[1][col("dFz[N]")], "-0.5");  // F_p - F_r
  EXPECT_EQ(rows[1][col("dF_mod[N]")], "0.5");
  EXPECT_EQ(rows[1][col("in_contact")], "1");
  EXPECT_EQ(rows[3][col("F_pz[N]")], "nan");
}

}  // namespace
}  // namespace ftlab
