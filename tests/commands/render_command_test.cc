// ftlab render's options, checked once for the CLI and Python, before the run folder is read.
#include "commands/render_command.h"

#include <gtest/gtest.h>

#include <string>

#include "common/errors.h"
#include "test_util.h"

namespace ftlab {
namespace {

TEST(RenderCommand, IsValidNamesTheOptionBeforeTheFolderIsRead) {
  RenderCommandOptions o;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "render: a run folder is required");
  o.run_dir = test::SourcePath("tests/no_such_run");
  EXPECT_TRUE(o.IsValid(&why)) << why;  // 0 everywhere: the scenario's values
  o.overrides.fps = 1000;
  o.overrides.width = 16384;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.overrides.fps = 1000.5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "render fps 1000.500000: expected a number in (0, 1000.000000] (or 0: the "
                 "scenario's)");
  o.overrides.fps = 0;
  o.overrides.slow_motion = -2;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("render slow motion -2"), std::string::npos) << why;
  o.overrides.slow_motion = 0;
  o.overrides.height = 16385;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("render height 16385"), std::string::npos) << why;
  // Refused before the (missing) folder is looked at: the option's message, not the folder's.
  try {
    RunRenderCommand(o);
    ADD_FAILURE() << "a height beyond 16384 renders";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("render height 16385"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ftlab
