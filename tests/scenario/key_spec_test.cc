// Declared keys: every map of every shipped scenario and study is a declared section, and a
// misspelt key in any of them is refused with all of the section's keys and the nearest one.
#include "schema/key_spec.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "scenario/scenario.h"
#include "scenario/scenario_keys.h"
#include "schema/yaml_reader.h"
#include "study/study.h"
#include "study/study_keys.h"
#include "test_util.h"

namespace ftlab {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Files(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(test::SourcePath(dir))) {
    if (e.path().extension() == ".yaml") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The variant a map selects by its own keys, as the readers do (a phase's controller, a
// direction's form: cone, a figure's kind).
std::string VariantOf(const std::string& section, const YAML::Node& map) {
  if (section == "phases[]" && map["controller"]) return map["controller"].Scalar();
  if (section.size() >= 9 && section.substr(section.size() - 9) == "direction" && map["form"] &&
      map["form"].Scalar() == "cone") {
    return "cone";
  }
  if (section == "operations[].figures[]" && map["kind"]) return map["kind"].Scalar();
  return "";
}

struct MapAt {
  std::string path;     // "phases.0.gains"
  std::string section;  // "phases[].gains"
  std::string variant;
};

// Every map of a document with its section path (list entries `[]`, an open section's keys
// `*`), found by walking the YAML (not by the readers). The values of an open section's data
// keys are not walked unless `section.*` is declared (`expect.METRIC: {min, max}`).
void Walk(const DocumentSchema& d, const YAML::Node& n, const std::string& path,
          const std::string& section, const std::string& variant, std::vector<MapAt>* out) {
  if (n.IsMap()) {
    const std::string v = VariantOf(section, n).empty() ? variant : VariantOf(section, n);
    out->push_back({path, section, v});
    const SectionSpec* s = d.Find(section, v);
    const bool open = s && s->open;
    if (open && !d.Find(section + ".*", v)) return;
    for (const auto& kv : n) {
      const std::string k = open ? "*" : kv.first.Scalar();
      Walk(d, kv.second, path.empty() ? kv.first.Scalar() : path + "." + kv.first.Scalar(),
           section.empty() ? k : section + "." + k, v, out);
    }
  } else if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i) {
      Walk(d, n[i], path + "." + std::to_string(i), section + "[]", variant, out);
    }
  }
}

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// A misspelling of `key` whose nearest declared key is `key` (dropping a letter, or doubling
// one for short keys); empty if none in the section is unambiguous.
std::string Typo(const std::string& key, const std::vector<std::string>& names) {
  std::vector<std::string> tries = {
      key.size() > 4 ? key.substr(0, key.size() - 1) : key + key.back(), key.substr(0, 1) + key};
  for (const std::string& t : tries) {
    size_t best = 99, count = 0;
    for (const auto& n : names) {
      const size_t d = EditDistance(t, n);
      if (d < best)
        best = d, count = 1;
      else if (d == best)
        ++count;
    }
    if (count == 1 && EditDistance(t, key) == best && t != key &&
        std::find(names.begin(), names.end(), t) == names.end()) {
      return t;
    }
  }
  return "";
}

// The suggestion for an unknown key, by hand: a typo of a whole key; a misspelt start of a long
// key; nothing for a key that is no key's misspelling.
TEST(KeySpec, TheNearestKeyIsAWholeKeysTypoOrALongKeysMisspeltStart) {
  const std::vector<std::string> plant = {"mass_error_pct", "inertia_error_pct", "com_offset"};
  EXPECT_EQ(NearestKey("mass_errr", plant), "mass_error_pct");   // 5 edits whole, 1 of its start
  EXPECT_EQ(NearestKey("inertia_err", plant), "inertia_error_pct");
  EXPECT_EQ(NearestKey("com_ofset", plant), "com_offset");       // 1 edit
  EXPECT_EQ(NearestKey("x", plant), "");
  EXPECT_EQ(NearestKey("velocity", plant), "");
  const std::vector<std::string> approach = {"speed", "touch_threshold", "tare", "regulate_after"};
  EXPECT_EQ(NearestKey("regulate_aftr", approach), "regulate_after");
  EXPECT_EQ(NearestKey("touch", approach), "touch_threshold");
  EXPECT_EQ(NearestKey("tar", approach), "tare");
  EXPECT_EQ(NearestKey("durration", {"name", "duration", "controller"}), "duration");
}

TEST(KeySpec, EveryMapOfEveryShippedScenarioIsADeclaredSectionAndAMisspeltKeyNamesItsKeys) {
  std::vector<std::string> files = Files("scenarios");
  for (const auto& f : Files("examples/scenarios")) files.push_back(f);
  for (const auto& f : Files("tests/reference")) {
    if (f.find("scenario") != std::string::npos) files.push_back(f);
  }
  std::set<std::string> tried;
  int checked = 0;
  for (const std::string& file : files) {
    std::vector<MapAt> maps;
    Walk(ScenarioSchema(), YAML::LoadFile(file), "", "", "", &maps);
    for (const MapAt& m : maps) {
      const SectionSpec* s = ScenarioSchema().Find(m.section, m.variant);
      ASSERT_NE(s, nullptr) << file << ": " << m.path << " (" << m.section << ")";
      if (s->open || s->keys.empty() || !tried.insert(m.section + "|" + m.variant).second) {
        continue;
      }
      const std::vector<std::string> names = s->Names();
      const std::string typo = Typo(s->keys.back().name, names);
      if (typo.empty()) continue;
      const std::string set = (m.path.empty() ? "" : m.path + ".") + typo + "=1";
      try {
        LoadScenario(file, {set});
        ADD_FAILURE() << file << ": --set " << set << " loaded";
      } catch (const ScenarioError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(": unknown key; did you mean '" + s->keys.back().name + "'?"),
                  std::string::npos)
            << msg;
        EXPECT_NE(msg.find("(valid keys: " + Join(names) + ")"), std::string::npos) << msg;
        ++checked;
      }
    }
  }
  // The top level, model, physics, initial, the phases of four controllers, their gains and
  // targets, setpoints, directions, motion, loads, ... (more than any issue lists).
  EXPECT_GE(checked, 30);
}

// A required key misspelt: the reader misses it, and names the misspelling, the key and every key
// of the section. Each required key of each section the shipped scenarios reach, once.
TEST(KeySpec, AMisspeltRequiredKeyIsNamedWithEveryKeyOfItsSection) {
  std::vector<std::string> files = Files("scenarios");
  for (const auto& f : Files("examples/scenarios")) files.push_back(f);
  const std::string dir = test::TempDir("key_spec_required");
  std::set<std::string> tried;
  int checked = 0;
  for (const std::string& file : files) {
    KeyCapture capture;
    SetKeyCapture(&capture);
    LoadScenario(file);
    SetKeyCapture(nullptr);
    const YAML::Node doc = YAML::LoadFile(file);
    std::vector<MapAt> maps;
    Walk(ScenarioSchema(), doc, "", "", "", &maps);
    for (const MapAt& m : maps) {
      const SectionSpec* s = ScenarioSchema().Find(m.section, m.variant);
      if (!s || s->open) continue;
      const std::vector<std::string> names = s->Names();
      for (const KeySpec& k : s->keys) {
        const auto it = capture.find(CaptureKey(*s, k.name));
        if (it == capture.end() || it->second.default_text != "required") continue;
        if (!tried.insert(m.section + "|" + m.variant + "|" + k.name).second) continue;
        const std::string typo = Typo(k.name, names);
        // The map as it is in the file, with the key renamed (a copy of the document).
        YAML::Node copy = YAML::Clone(doc);
        YAML::Node map = copy;
        std::stringstream parts(m.path);
        for (std::string p; std::getline(parts, p, '.');) {
          map.reset(map.IsSequence() ? map[std::stoul(p)] : map[p]);
        }
        if (typo.empty() || !map[k.name]) continue;
        map[typo] = YAML::Clone(map[k.name]);
        map.remove(k.name);
        const std::string f = dir + "/" + std::to_string(checked) + ".yaml";
        std::ofstream(f) << copy;
        try {
          // (The model's path, relative to the shipped file's folder, given absolute.)
          const bool model = m.path.empty() && k.name == "model";
          LoadScenario(f, model ? std::vector<std::string>{}
                                : std::vector<std::string>{"model.mjcf=" +
                                                           test::SourcePath("mjcf/arm6.xml")});
          ADD_FAILURE() << file << ": " << m.path << "." << typo << " loaded";
        } catch (const ScenarioError& e) {
          const std::string msg = e.what();
          EXPECT_NE(msg.find(typo + ": unknown key; did you mean '" + k.name + "'?"),
                    std::string::npos)
              << msg;
          // Without the key that selects the variant, the keys of every variant of the map.
          const bool selects = k.name == "controller" || k.name == "form" || k.name == "kind";
          const std::vector<std::string> listed =
              selects ? ScenarioSchema().Find(m.section, "")->Names() : names;
          EXPECT_NE(msg.find("(valid keys: " + Join(listed) + ")"), std::string::npos) << msg;
          ++checked;
        }
      }
    }
  }
  // model's names, duration, initial, phases, controller, a pose's orientation, a load's start, ...
  EXPECT_GE(checked, 10);
}

TEST(KeySpec, EveryMapOfEveryShippedStudyIsADeclaredSection) {
  for (const std::string& file : Files("studies")) {
    std::vector<MapAt> maps;
    Walk(StudySchema(), YAML::LoadFile(file), "", "", "", &maps);
    for (const MapAt& m : maps) {
      EXPECT_NE(StudySchema().Find(m.section, m.variant), nullptr) << file << ": " << m.path;
    }
    EXPECT_NO_THROW(LoadStudy(file)) << file;
  }
}

TEST(KeySpec, TheIssuesThreeMessagesNameEveryKeyAndTheNearest) {
  const std::string f = test::SourcePath("scenarios/fig4_force.yaml");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"environment.imp_ratio=1",
       "environment.imp_ratio: unknown key; did you mean 'impratio'? (valid keys: "
       "friction_model, contact_time_constant, contact_solimp, friction, impratio, condim, noslip_iterations)"},
      {"phases.0.durration=1",
       "phases.0.durration: unknown key; did you mean 'duration'? (valid keys: name, controller, "
       "law, duration, force, torque, feedback, gains, approach, motion, screw, lift_off)"},
      {"phases.0.approach.regulate_aftr=0.1",
       "phases.0.approach.regulate_aftr: unknown key; did you mean 'regulate_after'? (valid keys: "
       "speed, touch_threshold, tare, regulate_after)"},
  };
  for (const auto& [set, expect] : cases) {
    try {
      LoadScenario(f, {set});
      ADD_FAILURE() << set;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  }
}

TEST(KeySpec, AJointTargetOnAHoldOrForcePhaseIsRefusedNotIgnored) {
  // Before the sections were declared, a hold or force_torque phase accepted target_q and
  // target_pose and ignored them.
  for (const std::string& set : {std::string("phases.0.target_q=[0, 0, 0, 0, 0, 0]"),
                                 std::string("phases.0.target_q_deg=[0, 0, 0, 0, 0, 0]")}) {
    try {
      LoadScenario(test::SourcePath("scenarios/fig4_force.yaml"), {set});
      ADD_FAILURE() << set;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(": unknown key"), std::string::npos) << e.what();
    }
  }
  // joint_pd takes either name of the twin.
  EXPECT_NO_THROW(LoadScenario(test::SourcePath("scenarios/hold.yaml"),
                               {"phases.0.target_q_deg=[0, -90, 90, -90, -90, 0]"}));
  EXPECT_NO_THROW(LoadScenario(test::SourcePath("scenarios/hold.yaml"),
                               {"phases.0.target_q=[0, -1.5, 1.5, -1.5, -1.5, 0]"}));
}

DocumentSchema TinySchema() {
  DocumentSchema d;
  d.name = "tiny";
  d.sections = {{"",
                 "",
                 "top",
                 {{"a", KeyType::kNumber, "s", "an a", false, ""},
                  {"sub", KeyType::kMap, "", "a map", false, ""}}}};
  return d;
}

MapReader TinyReader(const DocumentSchema& d, const std::string& text) {
  auto ctx = std::make_shared<ReadContext>();
  ctx->file = "tiny.yaml";
  ctx->schema = &d;
  return MapReader(ctx, YAML::Load(text), "", YAML::Node(YAML::NodeType::Map));
}

TEST(KeySpec, ReadingAKeyOrAMapNoSectionDeclaresIsAProgramError) {
  const DocumentSchema d = TinySchema();
  MapReader r = TinyReader(d, "a: 1\nsub: {x: 1}\n");
  EXPECT_EQ(r.Number("a", std::nullopt, Range::Any()), 1.0);
  EXPECT_THROW(r.Number("b", 0.0, Range::Any()), std::logic_error);
  EXPECT_THROW(r.Has("b"), std::logic_error);
  // `sub` is a declared key, but no section declares the map's own keys.
  EXPECT_THROW(r.Map("sub"), std::logic_error);
}

TEST(KeySpec, CaptureRecordsTheDefaultAndRangeTheReaderApplies) {
  const DocumentSchema d = TinySchema();
  KeyCapture capture;
  SetKeyCapture(&capture);
  MapReader r = TinyReader(d, "{}");
  r.Number("a", 0.25, Range::Closed(0, 1));
  SetKeyCapture(nullptr);
  ASSERT_EQ(capture.count("||a"), 1u);
  EXPECT_EQ(capture["||a"].default_text, "0.25");
  EXPECT_EQ(capture["||a"].expected, "a finite number in [0, 1]");
  // Not while no capture is installed.
  MapReader q = TinyReader(d, "{}");
  q.Number("a", 0.5, Range::Any());
  EXPECT_EQ(capture["||a"].default_text, "0.25");
}

}  // namespace
}  // namespace ftlab
