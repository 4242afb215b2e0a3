#include "commands/tune_command.h"

#include "common/errors.h"
#include "io/atomic_file.h"
#include "io/output_path.h"
#include "scenario/scenario.h"

namespace ftlab {

bool TuneCommandOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (scenario.empty()) return fail("tune: a scenario file is required");
  if (!gains.empty() && !tune.keys.empty()) return fail("tune: give --key or --gain, not both");
  for (const auto& plant : tune.plants) {
    if (plant.empty()) return fail("tune --plant '': expected KEY=V[;KEY=V...]");
    for (const std::string& x : plant) {
      if (x.find('=') == std::string::npos)
        return fail("tune --plant: '" + x + "' is no KEY=VALUE");
    }
  }
  for (const auto& group : gains) {
    if (group.empty()) return fail("tune --gain '': expected KEY[,KEY2...]");
  }
  if (tune.jobs < 1)
    return fail("tune: jobs " + std::to_string(tune.jobs) + ": expected at least 1");
  if (!(tune.span >= 1.0 && tune.span <= 1e6)) {
    return fail("tune --span " + std::to_string(tune.span) + ": expected a number in [1, 1e6]");
  }
  return true;
}

std::string TuneCommandResult::BriefReport() const {
  std::string s;
  if (several) {
    for (const TuneResult& r : results) s += "gain " + r.keys.front() + ":\n" + TuneSummary(r);
  } else {
    const TuneResult& r = results.front();
    s += TuneSummary(r) + std::to_string(r.history.size() + 1) + " runs; keys: ";
    for (const auto& k : r.keys) s += k + " ";
    s += "\n";
  }
  return s + "results: " + out + " (apply with --set-file " + out + ")\n";
}

TuneCommandResult RunTuneCommand(
    const TuneCommandOptions& o,
    const std::function<void(const TuneCommandResult&)>& before_write) {
  if (std::string why; !o.IsValid(&why)) throw ScenarioError(why);
  for (const auto& plant : o.tune.plants) {
    for (const std::string& x : plant) LoadScenario(o.scenario, {x});  // a bad plant key: now
  }
  const Scenario base = LoadScenario(o.scenario, o.tune.sets);  // fail early
  TuneCommandResult r;
  r.out = o.out.empty() ? "runs/" + base.name + "_tune/" + TuneLoopName(o.tune.loop) + "_gains.yaml"
                        : o.out;
  ClaimOutputFile(r.out, MadeFile::kTuneFragment, "tune --out");  // before any run
  r.several = !o.gains.empty();
  if (r.several) {
    r.results = TuneGains(o.scenario, o.tune, o.gains);
    r.fragment = TuneGainsFragment(o.scenario, o.tune, r.results);
  } else {
    r.results = {Tune(o.scenario, o.tune)};
    r.fragment = TuneFragment(o.scenario, o.tune, r.results.front());
  }
  if (before_write) before_write(r);
  ClaimOutputFile(r.out, MadeFile::kTuneFragment, "tune --out");  // again: it may have appeared
  WriteFileAtomic(r.out, r.fragment);
  return r;
}

}  // namespace ftlab
