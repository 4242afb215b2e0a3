#include "io/atomic_file.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <vector>
#include <limits>
#include <sstream>

#include "io/timeseries_writer.h"
#include "test_util.h"

namespace ftlab {
namespace {

namespace fs = std::filesystem;

// Files in `dir` whose name ends in ".partial" (each writer's temporary, named for it).
std::vector<std::string> Partials(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.size() > 8 && n.compare(n.size() - 8, 8, ".partial") == 0) out.push_back(n);
  }
  return out;
}

TEST(AtomicFile, AppearsOnlyWhenCommitted) {
  const std::string dir = test::TempDir("atomic");
  const std::string path = dir + "/out.txt";
  {
    AtomicFile f(path);
    f.Write("half");
    EXPECT_FALSE(fs::exists(path));
    EXPECT_EQ(Partials(dir).size(), 1u);
  }  // destroyed without Commit: nothing left
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(Partials(dir).empty());
  {
    AtomicFile f(path);
    f.Write("whole");
    f.Commit();
  }
  EXPECT_EQ(test::ReadFile(path), "whole");
  EXPECT_TRUE(Partials(dir).empty());
}

TEST(AtomicFile, TwoWritersOfOnePathEachWriteTheirOwnFileAndTheLastRenameWins) {
  const std::string dir = test::TempDir("atomic_two");
  const std::string path = dir + "/out.txt";
  AtomicFile a(path), b(path);
  EXPECT_NE(a.path(), "");
  EXPECT_EQ(Partials(dir).size(), 2u);  // before: both wrote "<path>.partial"
  a.Write(std::string(1000, 'a'));
  b.Write(std::string(10, 'b'));
  a.Commit();
  EXPECT_EQ(test::ReadFile(path), std::string(1000, 'a'));
  b.Commit();
  EXPECT_EQ(test::ReadFile(path), std::string(10, 'b'));
  EXPECT_TRUE(Partials(dir).empty());
}

TEST(AtomicFile, UnwritableFolderThrows) {
  EXPECT_THROW(AtomicFile("/nonexistent-dir/x.csv"), IoError);
}

TEST(TimeseriesWriter, HeaderWithUnitsAndRoundTripNumbers) {
  const std::string path = test::TempDir("ts") + "/ts.csv";
  TimeseriesWriter w(path, {{"t", "s"}, {"phase", ""}, {"x", "m"}});
  const double row[] = {0.1, 2, 1.0 / 3.0};
  w.WriteRow(row);
  w.Commit();
  const std::string text = test::ReadFile(path);
  EXPECT_EQ(text.substr(0, text.find('\n')), "t[s],phase,x[m]");
  const std::string line = text.substr(text.find('\n') + 1);
  EXPECT_EQ(std::stod(line.substr(line.rfind(',') + 1)), 1.0 / 3.0);  // shortest exact form
}

// Rows cross many small blocks through the formatter thread with the producer throttled
// (2 blocks in flight): every row arrives once, in order, and parses back to the same double.
TEST(TimeseriesWriter, ManyBlocksArriveInOrderAndRoundTrip) {
  const std::string path = test::TempDir("ts_blocks") + "/ts.csv";
  const double extremes[] = {std::numeric_limits<double>::max(), -std::numeric_limits<double>::denorm_min(),
                             -1.2345678901234567e-300, 0.1 + 0.2};
  {
    TimeseriesWriter w(path, {{"k", ""}, {"x", "m"}}, /*block_rows=*/7, /*max_blocks=*/2);
    for (int k = 0; k < 1000; ++k) {
      const double row[] = {static_cast<double>(k), extremes[k % 4] * (k + 1)};
      w.WriteRow(row);
    }
    w.Commit();
  }
  std::istringstream in(test::ReadFile(path));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "k,x[m]");
  int k = 0;
  while (std::getline(in, line)) {
    const size_t comma = line.find(',');
    ASSERT_NE(comma, std::string::npos);
    EXPECT_EQ(std::stod(line.substr(0, comma)), k);
    EXPECT_EQ(std::strtod(line.c_str() + comma + 1, nullptr), extremes[k % 4] * (k + 1)) << line;
    ++k;
  }
  EXPECT_EQ(k, 1000);
}

TEST(TimeseriesWriter, WithoutCommitNoFileRemains) {
  const std::string dir = test::TempDir("ts_drop");
  {
    TimeseriesWriter w(dir + "/ts.csv", {{"x", ""}}, 3, 1);
    for (int k = 0; k < 100; ++k) {
      const double row[] = {1.0 * k};
      w.WriteRow(row);
    }
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/ts.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/ts.csv.partial"));
}

}  // namespace
}  // namespace ftlab
