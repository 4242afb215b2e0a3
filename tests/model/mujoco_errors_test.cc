// MuJoCo errors inside a guarded call come back as text; the process goes on.
#include "model/mujoco_errors.h"

#include <gtest/gtest.h>

#include <thread>

namespace ftlab {
namespace {

void RaiseError(const mjModel*, mjData*) { mju_error("first line\n  second\tline "); }
void DoNothing(const mjModel*, mjData*) {}

TEST(MujocoErrors, AGuardedErrorIsReturnedFoldedIntoOneLine) {
  EXPECT_EQ(GuardedMjCall(RaiseError, nullptr, nullptr), "first line second line");
  EXPECT_EQ(GuardedMjCall(DoNothing, nullptr, nullptr), "");
  // Again, and from another thread: each thread has its own guard.
  std::string other;
  std::thread t([&] { other = GuardedMjCall(RaiseError, nullptr, nullptr); });
  t.join();
  EXPECT_EQ(other, "first line second line");
}

TEST(MujocoErrors, FoldLines) {
  EXPECT_EQ(FoldLines("  a\n\nb \r\n c  "), "a b c");
  EXPECT_EQ(FoldLines(""), "");
}

}  // namespace
}  // namespace ftlab
