#include "io/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "io/timeseries_writer.h"
#include "test_util.h"

namespace ftlab {
namespace {

namespace fs = std::filesystem;

TEST(AtomicFile, AppearsOnlyWhenCommitted) {
  const std::string dir = test::TempDir("atomic");
  const std::string path = dir + "/out.txt";
  {
    AtomicFile f(path);
    f.Write("half");
    EXPECT_FALSE(fs::exists(path));
    EXPECT_TRUE(fs::exists(path + ".partial"));
  }  // destroyed without Commit: nothing left
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".partial"));
  {
    AtomicFile f(path);
    f.Write("whole");
    f.Commit();
  }
  EXPECT_EQ(test::ReadFile(path), "whole");
  EXPECT_FALSE(fs::exists(path + ".partial"));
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

}  // namespace
}  // namespace ftlab
