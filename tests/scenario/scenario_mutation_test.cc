// Mutation tests of the scenario parser: a seeded corpus of corrupted scenarios. Every one loads
// or fails with a ScenarioError/ModelError naming the file; nothing else escapes, nothing crashes.
#include <gtest/gtest.h>

#include <random>

#include "scenario/scenario.h"
#include "test_util.h"

namespace ftlab {
namespace {

std::vector<std::string> Mutants(const std::string& base, std::mt19937_64& rng) {
  std::vector<std::string> out;
  std::uniform_int_distribution<size_t> pos(0, base.size() - 1);
  for (int k = 0; k < 40; ++k) out.push_back(base.substr(0, pos(rng)));  // truncated
  for (int k = 0; k < 40; ++k) {                                          // bytes flipped
    std::string m = base;
    for (int j = 0; j < 3; ++j) m[pos(rng)] = static_cast<char>(rng() & 0xff);
    out.push_back(m);
  }
  const char* values[] = {".nan", ".inf", "-.inf", "1e400", "-1e400", "NaN", "{a: 1}", "[1, [2]]",
                          "''", "!!binary aGVsbG8=", "~", "0x1p-1074", "99999999999999999999"};
  for (const char* v : values) {  // every number in turn replaced by a hostile value
    for (size_t at = base.find(": "); at != std::string::npos; at = base.find(": ", at + 1)) {
      const size_t end = base.find('\n', at);
      std::string m = base;
      m.replace(at + 2, end - at - 2, v);
      out.push_back(m);
      if (out.size() % 7 == 0) at = base.find(": ", at + 40);  // thin the cross product
    }
  }
  out.push_back(base + base);                                        // every key duplicated
  out.push_back(std::string(100000, '[') + std::string(100000, ']'));  // deep flow nesting
  std::string deep;
  for (int i = 0; i < 2000; ++i) deep += std::string(i, ' ') + "k" + std::to_string(i) + ":\n";
  out.push_back(deep);                                               // deep block nesting
  std::string garbage(4096, '\0');
  for (char& c : garbage) c = static_cast<char>(rng() & 0xff);
  out.push_back(garbage);                                            // binary garbage
  out.push_back("");                                                 // empty
  out.push_back("- just\n- a list\n");                               // wrong top-level type
  return out;
}

TEST(ScenarioMutation, EveryCorruptedScenarioIsACleanError) {
  std::mt19937_64 rng(20261213);
  int loaded = 0, rejected = 0;
  for (const char* name : {"hold.yaml", "fig4_force.yaml", "fig5_torque.yaml"}) {
    const std::string base = test::ReadFile(test::SourcePath(std::string("scenarios/") + name));
    // Keep the model path valid from the temp folder.
    std::string rebased = base;
    const size_t at = rebased.find("../mjcf/arm6.xml");
    rebased.replace(at, 16, test::SourcePath("mjcf/arm6.xml"));
    const std::string dir = test::TempDir("mutants");
    int k = 0;
    for (const std::string& text : Mutants(rebased, rng)) {
      const std::string path = test::WriteFile(dir + "/m" + std::to_string(k++) + ".yaml", text);
      try {
        Scenario s = LoadScenario(path);
        (void)s;  // (not prepared: IK and planning are tested elsewhere; this is the parser)
        ++loaded;
      } catch (const ScenarioError& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
        ++rejected;
      } catch (const std::exception& e) {
        ADD_FAILURE() << path << ": unexpected exception type: " << e.what();
      }
    }
  }
  EXPECT_GT(rejected, 200);
  RecordProperty("loaded", loaded);
}

}  // namespace
}  // namespace ftlab
