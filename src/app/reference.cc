// ftlab_reference: the declarations behind the manual's reference, as JSON on stdout.
//   ftlab_reference keys FILE...   every declared section of scenario and study files, each key
//                                  with what the readers applied while reading FILEs (scenarios
//                                  and studies, told apart by their top-level keys)
//   ftlab_reference metrics        the metric table
// scripts/make_reference.py turns both, and the CLI's own --help, into docs/reference/.
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ops/registry.h"
#include "schema/key_spec.h"
#include "scenario/scenario.h"
#include "scenario/scenario_keys.h"
#include "schema/yaml_reader.h"
#include "study/study.h"
#include "study/study_keys.h"

namespace {

using nlohmann::json;
using namespace ftlab;

json SchemaJson(const DocumentSchema& schema, const KeyCapture& capture) {
  json sections = json::array();
  for (const SectionSpec& s : schema.sections) {
    json keys = json::array();
    for (const KeySpec& k : s.keys) {
      json key = {
          {"name", k.name},       {"type", KeyTypeName(k.type)},    {"unit", k.unit},
          {"meaning", k.meaning}, {"degrees_twin", k.degrees_twin}, {"default_doc", k.default_doc}};
      // A key read before the map's variant was chosen is captured under another variant of
      // the same path (a phase's name and controller, a cone's form).
      auto it = capture.end();
      std::vector<const SectionSpec*> where = {&s};
      for (const SectionSpec& at : schema.sections) {
        if (&at != &s && at.path == s.path && at.Declares(k.name)) where.push_back(&at);
      }
      for (const SectionSpec* at : where) {
        for (const std::string& n : {k.name, k.name + "_deg"}) {
          if (it == capture.end()) it = capture.find(CaptureKey(*at, n));
        }
      }
      if (it != capture.end()) {
        key["default"] = it->second.default_text;
        key["expected"] = it->second.expected;
      }
      keys.push_back(key);
    }
    sections.push_back({{"path", s.path},
                        {"variant", s.variant},
                        {"meaning", s.meaning},
                        {"open", s.open},
                        {"keys", keys}});
  }
  return {{"document", schema.name}, {"sections", sections}};
}

bool IsStudy(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path, "file");
  return root.IsMap() && root["operations"];
}

int Keys(const std::vector<std::string>& files) {
  KeyCapture capture;
  SetKeyCapture(&capture);
  for (const std::string& f : files) {
    try {
      if (IsStudy(f)) {
        LoadStudy(f);
      } else {
        LoadScenario(f);
      }
    } catch (const std::exception& e) {
      std::cerr << "ftlab_reference: " << e.what() << "\n";
      return 2;
    }
  }
  SetKeyCapture(nullptr);
  std::cout << json{SchemaJson(ScenarioSchema(), capture), SchemaJson(StudySchema(), capture)}.dump(
                   1)
            << "\n";
  return 0;
}

int Metrics() {
  json out = json::array();
  for (const ops::MetricDoc& m : ops::AllMetrics()) {
    out.push_back({{"name", m.name}, {"unit", m.unit}, {"applies", m.scope}, {"meaning", m.meaning}});
  }
  std::cout << out.dump(1) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  const char* usage =
      "usage: ftlab_reference keys FILE... | ftlab_reference metrics\n"
      "  keys FILE...  every declared section of scenario and study files (JSON), each key with\n"
      "                the default and range the readers applied while reading FILEs\n"
      "  metrics       the metric table (JSON)\n"
      "scripts/make_reference.py turns both, and the CLI's --help, into docs/reference/.\n";
  if (args.size() == 1 && (args[0] == "--help" || args[0] == "-h")) {
    std::cout << usage;
    return 0;
  }
  if (!args.empty() && args[0] == "keys") return Keys({args.begin() + 1, args.end()});
  if (args.size() == 1 && args[0] == "metrics") return Metrics();
  std::cerr << usage;
  return 2;
}
