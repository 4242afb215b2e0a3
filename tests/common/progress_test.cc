#include "common/progress.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace ftlab {
namespace {

TEST(Progress, LineShowsCountRateAndEta) {
  // 5 of 20 in 2 s: 2.5 per second, 15 left -> 6 s.
  EXPECT_EQ(Progress::Line("sweep", 5, 20, 2.0), "sweep 5/20 (25%) 2.5/s ETA 6.0 s");
  EXPECT_EQ(Progress::Line("check", 8, 8, 4.0), "check 8/8 (100%) 2/s in 4.0 s");
  EXPECT_EQ(Progress::Line("video", 0, 90, 0.0), "video 0/90 (0%) 0/s");
}

std::string Drawn(bool enabled, int ticks) {
  std::FILE* f = std::tmpfile();
  {
    Progress p("job", ticks, f, enabled);
    std::vector<std::thread> pool;
    for (int t = 0; t < 2; ++t) pool.emplace_back([&] {
      for (int i = 0; i < ticks / 2; ++i) p.Tick();
    });
    for (auto& t : pool) t.join();
  }
  std::rewind(f);
  std::string text;
  for (int c; (c = std::fgetc(f)) != EOF;) text += static_cast<char>(c);
  std::fclose(f);
  return text;
}

TEST(Progress, DrawsInPlaceAndEndsWithTheTotal) {
  const std::string text = Drawn(true, 40);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text[0], '\r');
  EXPECT_EQ(text.back(), '\n');
  EXPECT_NE(text.find("job 40/40 (100%)"), std::string::npos) << text;  // counted across threads
}

TEST(Progress, DisabledDrawsNothing) { EXPECT_EQ(Drawn(false, 10), ""); }

}  // namespace
}  // namespace ftlab
