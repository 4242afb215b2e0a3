#include "tune/tune.h"

#include "metrics/metric_names.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "io/input_file.h"
#include "common/progress.h"
#include "scenario/scenario.h"
#include "sim/batch.h"
#include "common/interrupt.h"

namespace ftlab {
namespace {

// The criteria, read from metrics.json names (docs/metrics.md).
constexpr double kMaxOvershootPct = 0.1;   // "no overshoot": within 0.1% of the step
constexpr double kMaxSpreadPct = 5.0;      // identical dynamics across axes
constexpr double kMaxSsePct = 0.1;
constexpr double kRatioTolerance = 0.1;    // force/torque settling ratio within 1 +- 0.1
constexpr double kFaultCost = 1e4;         // exit 3 (overload, overspeed, NaN) or bad input
constexpr double kNeverSettlesCost = 100;

// A time in the objective, and how to tell "null" apart: a settling time is null when the signal
// never settles (a failure, flagged per phase in `list`.`never_flag`) or does not step (no cost);
// a recovery time is null when it never recovers (a failure: `load_peak` is set) or there is no
// load (no cost).
struct TimedMetric {
  std::string name;
  std::string load_peak;   // recovery times: the load's disturbance peak metric ("" = none)
  std::string list;        // settling times: the per-phase list ...
  std::string never_flag;  // ... and its never-settles flag
  // Ground-truth settling times: the feedback's twin, whose value says that the step exists
  // (then a null ground-truth time is a failure).
  std::string step_twin = "";
};

struct Criteria {
  std::vector<TimedMetric> primary;     // summed (s): settling and recovery times
  std::vector<std::string> overshoot;   // <= kMaxOvershootPct
  std::vector<std::string> spread;      // <= kMaxSpreadPct
  std::vector<std::string> sse;         // <= kMaxSsePct
  bool ratio = false;                   // force_torque_settling_ratio near 1 when it applies
  std::string rms;                      // the loop's error RMS: grades what never settles
};

// A violation's penalty beyond its 1: linear in the excess (in units of the bound) up to 10,
// then logarithmic, so it keeps growing with the size of the violation.
double Graded(double excess) { return excess <= 10 ? excess : 10 + std::log10(excess / 10); }

// The feedback's criteria judged on the ground truth instead (tune --truth): each timed,
// overshoot and steady-state metric by its contact_* twin, the feedback's settling time telling
// that the step exists; the axis spread stays the feedback's; the settling ratio has no twin.
Criteria OnTheTruth(Criteria c) {
  for (TimedMetric& p : c.primary) {
    if (p.load_peak.empty()) p.step_twin = p.name;
    p.name = ContactTwinName(p.name);
    if (!p.load_peak.empty()) p.load_peak = ContactTwinName(p.load_peak);
  }
  for (std::string& m : c.overshoot) m = ContactTwinName(m);
  for (std::string& m : c.sse) m = ContactTwinName(m);
  c.ratio = false;
  return c;
}

Criteria FeedbackCriteria(TuneLoop loop) {
  switch (loop) {
    case TuneLoop::kPosition:
      return {{{"settling_time_xyz_s", "", "moves", "never_settles"}},
              {"position_overshoot_pct", "joint_overshoot_pct"},
              {"settling_spread_xyz_pct"}, {}, false, "joint_error_rms_rad"};
    case TuneLoop::kForce:
      return {{{"force_settling_time_s", "", "force_phases", "force_never_settles"},
               {"force_recovery_time_s", "force_disturbance_peak_N", "", ""}},
              {"force_overshoot_pct"},
              {"force_axis_settling_spread_pct"}, {"force_steady_state_error_pct"}, true,
              "force_error_rms_N"};
    case TuneLoop::kTorque:
      return {{{"torque_settling_time_s", "", "force_phases", "torque_never_settles"},
               {"torque_recovery_time_s", "torque_disturbance_peak_Nm", "", ""}},
              {"torque_overshoot_pct"},
              {"torque_axis_settling_spread_pct"}, {"torque_steady_state_error_pct"}, true,
              "torque_error_rms_Nm"};
  }
  return {};
}

Criteria CriteriaFor(TuneLoop loop, bool truth) {
  return truth ? OnTheTruth(FeedbackCriteria(loop)) : FeedbackCriteria(loop);
}

std::vector<std::string> CriteriaMetrics(TuneLoop loop, bool truth) {
  const Criteria c = CriteriaFor(loop, truth);
  std::vector<std::string> out;
  for (const auto& p : c.primary) out.push_back(p.name);
  for (const auto* v : {&c.overshoot, &c.spread, &c.sse}) out.insert(out.end(), v->begin(), v->end());
  if (c.ratio) out.push_back("force_torque_settling_ratio");
  return out;
}

// The largest number a metric holds (arrays: their largest element); nullopt for null/missing.
std::optional<double> Largest(const nlohmann::json& m, const std::string& name) {
  const auto it = m.find(name);
  if (it == m.end() || it->is_null()) return std::nullopt;
  if (it->is_number()) return it->get<double>();
  std::optional<double> out;
  if (it->is_array()) {
    for (const auto& x : *it) {
      if (!x.is_number()) return std::nullopt;  // an axis that never settles
      out = std::max(out.value_or(-INFINITY), x.get<double>());
    }
  }
  return out;
}

void Score(TuneLoop loop, bool truth, TuneEval* e) {
  e->violations.clear();
  if (e->exit_code >= 2) {
    e->cost = e->cost_sampled = kFaultCost;
    e->violations.push_back(e->message.empty() ? "fault" : e->message);
    return;
  }
  const Criteria c = CriteriaFor(loop, truth);
  // The times at sub-sample resolution (the ranking) and as reported (the controller period's),
  // and the penalties both costs share.
  double fine = 0, sampled = 0, penalty = 0;
  for (const TimedMetric& p : c.primary) {
    if (e->metrics.find(p.name) == e->metrics.end()) continue;
    if (const auto v = Largest(e->metrics, p.name)) {
      // Ranked by the sub-sample twin (reported metrics keep the sample period's resolution).
      fine += Largest(e->ranking, p.name).value_or(*v);
      sampled += *v;
      continue;
    }
    bool fails = !p.load_peak.empty() && !e->metrics.value(p.load_peak, nlohmann::json()).is_null();
    if (!p.step_twin.empty() && Largest(e->metrics, p.step_twin)) fails = true;
    if (!p.list.empty()) {
      for (const auto& ph : e->metrics.value(p.list, nlohmann::json::array())) {
        if (ph.value(p.never_flag, false)) fails = true;
      }
    }
    if (fails) {
      // Graded by the loop's error RMS, so of two that never settle the closer one ranks first.
      const auto rms = Largest(e->metrics, c.rms);
      penalty += kNeverSettlesCost + (rms ? std::log10(1.0 + *rms) : 0.0);
      e->violations.push_back(p.name + " null (never settles)");
    }
  }
  auto limit = [&](const std::vector<std::string>& names, double max) {
    for (const std::string& name : names) {
      const auto v = Largest(e->metrics, name);
      if (v && *v > max) {
        penalty += 1.0 + Graded((*v - max) / max);
        char buf[160];
        std::snprintf(buf, sizeof(buf), "%s %.4g > %g", name.c_str(), *v, max);
        e->violations.push_back(buf);
      }
    }
  };
  limit(c.overshoot, kMaxOvershootPct);
  limit(c.spread, kMaxSpreadPct);
  limit(c.sse, kMaxSsePct);
  if (c.ratio) {
    const auto r = Largest(e->metrics, "force_torque_settling_ratio");
    if (r && std::abs(*r - 1.0) > kRatioTolerance) {
      penalty += 1.0 + Graded(std::abs(*r - 1.0));
      char buf[160];
      std::snprintf(buf, sizeof(buf), "force_torque_settling_ratio %.4g outside 1 +- %g", *r, kRatioTolerance);
      e->violations.push_back(buf);
    }
  }
  e->cost = fine + penalty;
  e->cost_sampled = sampled + penalty;
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

// One candidate over its plants (n >= 1; the scenario's own first): the worst plant's evaluation,
// its violations named by plant ("plant 2: ...").
TuneEval Worst(const TuneEval* runs, size_t n) {
  size_t w = 0;
  for (size_t p = 1; p < n; ++p) {
    if (runs[p].cost > runs[w].cost) w = p;
  }
  TuneEval out = runs[w];
  if (n > 1) {
    out.violations.clear();
    for (size_t p = 0; p < n; ++p) {
      for (const auto& v : runs[p].violations) out.violations.push_back("plant " + std::to_string(p) + ": " + v);
    }
  }
  return out;
}

}  // namespace

TuneLoop ParseTuneLoop(const std::string& s) {
  if (s == "position") return TuneLoop::kPosition;
  if (s == "force") return TuneLoop::kForce;
  if (s == "torque") return TuneLoop::kTorque;
  throw ScenarioError("--loop " + s + ": expected position, force or torque");
}

const char* TuneLoopName(TuneLoop loop) {
  switch (loop) {
    case TuneLoop::kPosition: return "position";
    case TuneLoop::kForce: return "force";
    case TuneLoop::kTorque: return "torque";
  }
  return "?";
}

std::vector<std::string> TuneKeys(const std::string& file, const std::vector<std::string>& sets,
                                  TuneLoop loop, double* initial_value,
                                  const std::vector<std::string>& explicit_keys) {
  const Scenario s = LoadScenario(file, sets);
  if (!explicit_keys.empty()) {
    for (size_t i = 0; i < explicit_keys.size(); ++i) {
      const std::string& key = explicit_keys[i];
      const YAML::Node node = NodeAt(s.resolved, key);
      double v = 0.0;
      const bool number = node && node.IsScalar() && YAML::convert<double>::decode(node, v);
      if (!number || !(v > 0) || !std::isfinite(v)) {
        throw ScenarioError(file + ": tune --key " + key + ": " +
                            (number ? "the scenario's value is " + Num(v)
                                    : std::string("the resolved scenario has no number there")) +
                            "; expected a positive number to start from (give one with --set " +
                            key + "=V)");
      }
      if (i == 0) *initial_value = v;
    }
    return explicit_keys;
  }
  std::vector<std::string> keys;
  std::optional<double> v0;
  for (size_t k = 0; k < s.phases.size(); ++k) {
    const Phase& ph = s.phases[k];
    const std::string base = "phases." + std::to_string(k) + ".gains.";
    if (ph.user_law && ph.law == "compliance" && loop != TuneLoop::kPosition) {
      // The baseline (control/compliance_law.h): its force / torque loop's proportional gain,
      // the one that sets its loop's speed for a given virtual damping.
      const std::string param = loop == TuneLoop::kForce ? "force_kp" : "torque_kp";
      keys.push_back("phases." + std::to_string(k) + ".law.params." + param);
      if (!v0) v0 = ph.law_params.at(param);
      continue;
    }
    if (ph.user_law) continue;  // its own parameters, not ftlab's gains
    // The phases that run ftlab's joint_pid (move, hold) or ft_pid (force_torque) law.
    if (loop == TuneLoop::kPosition) {
      if (ph.law_factory == TaskLaws().Find("joint_pid")) {
        keys.push_back(base + "bandwidth");
        if (!v0) v0 = PositionGainsFrom(ph.law_params).bandwidth;
      }
    } else if (ph.law_factory == TaskLaws().Find("ft_pid")) {
      const FtLawParams law = FtLawParamsFrom(ph.law_params, s.controller_period);
      const PidGains& g = loop == TuneLoop::kForce ? law.gains.force : law.gains.torque;
      keys.push_back(base + (loop == TuneLoop::kForce ? "force.ki" : "torque.ki"));
      if (!v0) v0 = g.ki;
    }
  }
  if (keys.empty()) {
    throw ScenarioError(file + ": no " +
                        std::string(loop == TuneLoop::kPosition ? "move or hold" : "force_torque") +
                        " phase to tune for --loop " + TuneLoopName(loop) +
                        " (a phase under a users' law is tuned through its law.params, e.g. with "
                        "sweep)");
  }
  if (!(*v0 > 0)) {
    // ki = 0 (e.g. a point contact's torque): start the search from the force loop's scale.
    v0 = loop == TuneLoop::kPosition ? 30.0 : keys[0].find(".law.params.") != std::string::npos ? 0.05 : 800.0;
  }
  *initial_value = *v0;
  return keys;
}

namespace {

// The search's pick: the scenario's own value unless a candidate beats it, ranked by the sub-sample
// cost; and the contiguous range of gains around it that score the same at the controller period
// (the reported metrics' resolution), shown so that a user can trade speed for margin.
void PickFromPlateau(TuneResult* r) {
  TuneResult& res = *r;
  if (res.after.cost >= res.before.cost - 1e-12) res.after = res.before;
  std::vector<const TuneEval*> sorted = {&res.before};
  for (const auto& e : res.history) sorted.push_back(&e);
  std::sort(sorted.begin(), sorted.end(), [](auto* a, auto* b) { return a->value < b->value; });
  size_t at = 0;
  while (at < sorted.size() && sorted[at]->value != res.after.value) ++at;
  size_t lo = at, hi = at;
  auto same = [&](size_t i) { return std::abs(sorted[i]->cost_sampled - res.after.cost_sampled) <= 1e-9; };
  while (lo > 0 && same(lo - 1)) --lo;
  while (hi + 1 < sorted.size() && same(hi + 1)) ++hi;
  res.plateau_lo = sorted[lo]->value;
  res.plateau_hi = sorted[hi]->value;
}

}  // namespace

TuneResult Tune(const std::string& file, const TuneOptions& o) {
  const InputSnapshot inputs;  // every candidate runs the files as they were at the start
  if (o.truth && o.loop == TuneLoop::kPosition) {
    throw ScenarioError("tune --truth: judges the contact wrench; expected --loop force or torque");
  }
  TuneResult res;
  double v0 = 0;
  res.keys = TuneKeys(file, o.sets, o.loop, &v0, o.keys);
  res.criteria_metrics = CriteriaMetrics(o.loop, o.truth);
  const double x0 = std::log2(v0), half_span = std::log2(std::max(o.span, 1.0));
  std::map<double, TuneEval> cache;  // by log2 value (exact grid points)
  // The scenario's own plant first, then the listed ones.
  std::vector<std::vector<std::string>> plants{{}};
  plants.insert(plants.end(), o.plants.begin(), o.plants.end());
  Progress progress(std::string("tune ") + TuneLoopName(o.loop),
                    static_cast<long>((2 * half_span + 1 + 2 * o.refinements) * (o.plants.size() + 1) + 1),
                    stderr, o.progress);
  auto evaluate = [&](const std::vector<double>& xs) {
    std::vector<double> todo;
    for (double x : xs) {
      if (x >= x0 - half_span - 1e-9 && x <= x0 + half_span + 1e-9 && !cache.count(x) &&
          std::find(todo.begin(), todo.end(), x) == todo.end()) {
        todo.push_back(x);
      }
    }
    std::vector<TuneEval> out(todo.size());
    // Every candidate on every plant; a candidate's cost is its worst plant's.
    const size_t n_plants = plants.size();
    std::vector<TuneEval> runs(todo.size() * n_plants);
    ParallelFor(runs.size(), o.jobs, [&](size_t i) {
      TuneEval& e = runs[i];
      e.value = std::exp2(todo[i / n_plants]);
      std::vector<std::string> sets = o.sets;
      const auto& plant = plants[i % n_plants];
      sets.insert(sets.end(), plant.begin(), plant.end());
      for (const auto& k : res.keys) sets.push_back(k + "=" + Num(e.value));
      RunResult r;
      e.exit_code = RunVariant(file, sets, &r, &e.message);
      e.metrics = r.metrics;
      e.ranking = r.ranking;
      Score(o.loop, o.truth, &e);
    }, &progress);
    if (InterruptRequested()) throw Interrupted("tune interrupted");
    for (size_t i = 0; i < todo.size(); ++i) {
      out[i] = Worst(&runs[i * n_plants], n_plants);
      cache[todo[i]] = out[i];
      res.history.push_back(out[i]);
    }
  };
  // The scenario's own value, as "before" (its exact value, not rounded to the grid).
  {
    std::vector<TuneEval> runs(plants.size());
    for (size_t p = 0; p < plants.size(); ++p) {
      TuneEval& e = runs[p];
      e.value = v0;
      std::vector<std::string> sets = o.sets;
      sets.insert(sets.end(), plants[p].begin(), plants[p].end());
      RunResult r;
      e.exit_code = RunVariant(file, sets, &r, &e.message);
      if (e.exit_code == 2) throw ScenarioError(e.message);
      e.metrics = r.metrics;
      e.ranking = r.ranking;
      Score(o.loop, o.truth, &e);
    }
    res.before = Worst(runs.data(), runs.size());
    progress.Tick();
  }
  // Stage 1: the grid of factors of 2 over the span.
  std::vector<double> grid;
  for (double k = -std::floor(half_span); k <= std::floor(half_span); ++k) grid.push_back(x0 + k);
  evaluate(grid);
  auto best_x = [&] {
    double bx = x0;
    double bc = INFINITY;
    for (const auto& [x, e] : cache) {
      // Lower cost wins; ties go to the value nearest the scenario's (the least change).
      if (e.cost < bc - 1e-12 || (std::abs(e.cost - bc) <= 1e-12 && std::abs(x - x0) < std::abs(bx - x0))) {
        bc = e.cost;
        bx = x;
      }
    }
    return bx;
  };
  // Stage 2: compass steps, halving.
  double x = best_x();
  for (int r = 1; r <= o.refinements; ++r) {
    const double h = std::ldexp(1.0, -r);
    evaluate({x - h, x + h});
    x = best_x();
  }
  res.after = cache[x];
  PickFromPlateau(&res);
  progress.Done();
  return res;
}

std::string TuneSummary(const TuneResult& r) {
  auto cell = [](const nlohmann::json& m, const std::string& k) {
    const auto it = m.find(k);
    if (it == m.end()) return std::string("n/a");
    if (it->is_number()) return Num(it->get<double>());
    if (it->is_array()) {
      std::string out;
      for (const auto& x : *it) {
        out += (out.empty() ? "" : ",") + (x.is_number() ? Num(x.get<double>()) : x.dump());
      }
      return out;
    }
    return it->dump();
  };
  std::string out;
  char line[256];
  auto row = [&](const std::string& name, const std::string& before, const std::string& after) {
    std::snprintf(line, sizeof(line), "%-36s %16s %16s\n", name.c_str(), before.c_str(), after.c_str());
    out += line;
  };
  row("metric", "before", "after");
  row("gain", Num(r.before.value), Num(r.after.value));
  for (const auto& k : r.criteria_metrics) row(k, cell(r.before.metrics, k), cell(r.after.metrics, k));
  row("cost (s, + penalties)", Num(r.before.cost), Num(r.after.cost));
  for (const auto& v : r.after.violations) out += "after still violates: " + v + "\n";
  out += "equal at the controller period (ranked by sub-sample settling): " + Num(r.plateau_lo) +
         " .. " + Num(r.plateau_hi) + "\n";
  return out;
}

std::string TuneFragment(const std::string& file, const TuneOptions& o, const TuneResult& r) {
  std::ostringstream out;
  out << "# ftlab tune " << file << " --loop " << TuneLoopName(o.loop) << (o.truth ? " --truth" : "");
  for (const auto& s : o.sets) out << " --set " << s;
  for (const auto& k : o.keys) out << " --key " << k;
  out << "\n# Apply: ftlab run " << file << " --set-file THIS_FILE\n";
  out << "# Criteria: overshoot <= " << kMaxOvershootPct << "%, axis spread <= " << kMaxSpreadPct
      << "%, steady-state error <= " << kMaxSsePct << "%, force/torque settling ratio 1 +- "
      << kRatioTolerance << ", no fault; objective: settling + recovery time (s)"
      << (o.truth ? "; judged on the ground-truth contact wrench (contact_* metrics; no ratio)" : "")
      << ".\n";
  out << "# " << r.history.size() + 1 << " simulated runs.\n";
  auto table = [&](const char* label, const TuneEval& e) {
    out << "# " << label << ": gain " << Num(e.value) << ", cost " << Num(e.cost) << " s";
    if (!e.violations.empty()) {
      out << ", violates:";
      for (const auto& v : e.violations) out << " [" << v << "]";
    }
    out << "\n";
    for (const auto& m : r.criteria_metrics) {
      const auto it = e.metrics.find(m);
      out << "#   " << m << ": " << (it == e.metrics.end() ? "n/a" : it->dump()) << "\n";
    }
  };
  table("before", r.before);
  table("after", r.after);
  out << "# Equal at the controller period (same sampled cost; the sub-sample cost ranks them): gains "
      << Num(r.plateau_lo) << " .. " << Num(r.plateau_hi) << "\n";
  out << "# Search (gain: cost s):";
  std::vector<const TuneEval*> sorted;
  for (const auto& e : r.history) sorted.push_back(&e);
  std::sort(sorted.begin(), sorted.end(), [](auto* a, auto* b) { return a->value < b->value; });
  int col = 0;
  for (const auto* e : sorted) {
    out << (col++ % 4 == 0 ? "\n#  " : "  ") << Num(e->value) << ": " << Num(e->cost);
  }
  out << "\n";
  for (const auto& k : r.keys) out << k << ": " << Num(r.after.value) << "\n";
  return out.str();
}

std::vector<TuneResult> TuneGains(const std::string& file, const TuneOptions& o,
                                  const std::vector<std::vector<std::string>>& groups, int rounds) {
  const InputSnapshot inputs;
  if (groups.empty()) throw ScenarioError("tune: no gain to tune");
  // Each gain starts at the scenario's value of its first key.
  std::vector<double> values(groups.size());
  for (size_t g = 0; g < groups.size(); ++g) TuneKeys(file, o.sets, o.loop, &values[g], groups[g]);
  std::vector<TuneResult> results(groups.size());
  for (int round = 0; round < rounds; ++round) {
    bool moved = false;
    for (size_t g = 0; g < groups.size(); ++g) {
      TuneOptions sub = o;
      sub.keys = groups[g];
      for (size_t h = 0; h < groups.size(); ++h) {
        if (h == g) continue;
        for (const auto& k : groups[h]) sub.sets.push_back(k + "=" + Num(values[h]));
      }
      results[g] = Tune(file, sub);
      if (results[g].after.value != values[g]) moved = true;
      values[g] = results[g].after.value;
    }
    if (!moved) break;
  }
  return results;
}

std::string TuneGainsFragment(const std::string& file, const TuneOptions& o,
                              const std::vector<TuneResult>& results) {
  std::ostringstream out;
  out << "# ftlab tune " << file << " --loop " << TuneLoopName(o.loop) << (o.truth ? " --truth" : "");
  for (const auto& s : o.sets) out << " --set " << s;
  for (const auto& r : results) {
    std::string keys;
    for (const auto& k : r.keys) keys += (keys.empty() ? "" : ",") + k;
    out << " --gain " << keys;
  }
  for (const auto& p : o.plants) {
    std::string sets;
    for (const auto& x : p) sets += (sets.empty() ? "" : ";") + x;
    out << " --plant '" << sets << "'";
  }
  out << "\n# Apply: ftlab run " << file << " --set-file THIS_FILE\n";
  out << "# Each gain's last search (coordinate descent; cost = the worst plant's):\n";
  for (const auto& r : results) {
    std::istringstream summary(TuneSummary(r));
    for (std::string line; std::getline(summary, line);) out << "#   " << line << "\n";
  }
  for (const auto& r : results) {
    for (const auto& k : r.keys) out << k << ": " << Num(r.after.value) << "\n";
  }
  return out.str();
}

}  // namespace ftlab
