// The phases of a scenario: every phase's keys and its law (a users' law from a library, too);
// each kind reads its own keys (ops/<kind>/).
#include "scenario/readers.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <vector>

#include "scenario/law_library.h"

namespace ftlab::read {
namespace {

namespace fs = std::filesystem;

}  // namespace

// law: {name, library, params: {...}}: a users' law from a library, for the phase's task, with
// every declared parameter read as a number in its range.
namespace {

thread_local bool t_for_replay = false;  // LoadScenarioForReplay: laws are not loaded

}  // namespace

void SetReadingForReplay(bool on) { t_for_replay = on; }

void ReadUserLaw(MapReader& l, const std::string& scenario_dir, Phase* ph) {
  ph->law = l.String("name", std::nullopt);
  if (t_for_replay) {
    // A replay needs no law: its library may be gone (the run's states are in the CSV).
    for (const char* k : {"library", "params", "update_timeout_s"}) {
      if (l.Has(k)) l.Raw(k);
    }
    l.Done();
    return;
  }
  std::string error;
  UserLaw law;
  if (!l.Has("library")) {
    // A law registered by the program embedding ftlab (a Python law).
    law = FindHostLaw(ph->law, &error);
    if (!law.factory) l.Fail("name", error);
  } else {
    const std::string library = l.String("library", std::nullopt);
    // A path in the file resolves against the file's folder; one from --set against the
    // working directory, as every command-line path.
    const bool from_command_line = l.context().overrides.count(l.KeyPath("library")) > 0 ||
                                   l.context().overrides.count(l.path()) > 0;
    const std::string path = FindLawLibrary(library, from_command_line ? "." : scenario_dir);
    if (path.empty()) {
      l.Fail("library", "law library '" + library + "' not found (a path, absolute or relative "
                        "to the scenario's folder, or a name looked up as lib<name>.so in "
                        "$FTLAB_LAW_PATH and in laws/ beside the ftlab executable)");
    }
    law = LoadUserLaw(path, ph->law, &error);
    if (!law.factory) {
      l.Fail(error.find("has no law") != std::string::npos ? "name" : "library", error);
    }
    // One call of the law (make, reset, update) may take this long before the watchdog stops
    // the run; generous: the controller period is a millisecond.
    ph->law_timeout_s = l.Number("update_timeout_s", 5.0, Range{0.0, 3600.0, true});
  }
  const auto& tasks = law.factory->tasks;
  if (std::find(tasks.begin(), tasks.end(), ph->controller) == tasks.end()) {
    std::string served;
    for (const std::string& t : tasks) served += (served.empty() ? "" : ", ") + t;
    l.Fail("name", "law '" + ph->law + "' serves " + served + ", not a '" + ph->controller +
                       "' phase");
  }
  MapReader p = l.Map("params", true);
  ops::ReadLawParams(p, *law.factory, &ph->law_params);
  p.Done();
  l.Done();
  ph->user_law = std::make_shared<const UserLaw>(std::move(law));
}

// Entry k of `phases:` (`last`: the final one), starting at *t_phase (advanced by its
// duration); `resolved` is the whole resolved scenario.
Phase ReadPhase(MapReader& r, size_t k, bool last, const std::string& path, const Scenario& s,
                double* t_phase, YAML::Node& resolved) {
  Phase ph;
  ph.name = r.String("name", "phase" + std::to_string(k));
  ph.controller = r.String("controller", std::nullopt, ops::PhaseKindNames());
  ph.kind = ops::FindPhaseKind(ph.controller);
  r.SetVariant(ph.controller);  // the kind's keys
  // The control law of the task: its built-in law (control/laws.h), or a users' law from a
  // library with typed parameters (control/law_registry.h).
  const std::string law = ph.kind->Law();
  if (r.IsMap("law")) {
    MapReader l = r.Map("law");
    ReadUserLaw(l, fs::path(path).parent_path().string(), &ph);
    // The resolved copy names the library that was loaded, absolutely (as the model).
    if (ph.user_law && !ph.user_law->library.empty()) {  // (null in a replay)
      resolved["phases"][k]["law"]["library"] =
          fs::absolute(ph.user_law->library).lexically_normal().string();
    }
  } else {
    // A name: the task's built-in law, or one of ftlab's factory laws with its defaults.
    std::vector<std::string> names = {law};
    for (const std::string& n : BuiltInFactoryLaws(ph.controller)) names.push_back(n);
    ph.law = r.String("law", law, names);
    if (ph.law != law) {
      std::string error;
      auto u = std::make_shared<UserLaw>(FindHostLaw(ph.law, &error));
      YAML::Node params(YAML::NodeType::Map);
      for (const LawParam& lp : u->factory->params) {
        ph.law_params[lp.name] = lp.def;
        params[lp.name] = lp.def;
      }
      ph.user_law = std::move(u);
      // The resolved copy states the parameters, as for `law: {name, params}`.
      resolved["phases"][k]["law"] = YAML::Node(YAML::NodeType::Map);
      resolved["phases"][k]["law"]["name"] = ph.law;
      resolved["phases"][k]["law"]["params"] = params;
    }
  }
  ph.start = *t_phase;
  if (r.Has("duration") || !last) {
    ph.duration = r.Number("duration", std::nullopt, Range::Positive());
    *t_phase += *ph.duration;
    if (*t_phase > s.duration + 1e-12) {
      r.Fail("duration", "phases end at " + std::to_string(*t_phase) +
                             " s, after the scenario's duration " + std::to_string(s.duration) +
                             " s");
    }
  }
  ph.spec = ph.kind->Read(r);
  if (ph.user_law) {
    ph.law_factory = ph.user_law->factory;
  } else if (ph.law == law) {  // the task's law with the phase's gains
    ph.law_factory = TaskLaws().Find(law);
    ph.law_params = ph.spec->Gains();
  }
  r.Done();
  return ph;
}

}  // namespace ftlab::read
