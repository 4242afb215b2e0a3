#include "study/study.h"
#include "study/study_keys.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <sstream>
#include <utility>

#include "io/input_file.h"
#include "metrics/metric_names.h"
#include "scenario/yaml_reader.h"

namespace ftlab {

namespace fs = std::filesystem;

namespace {

constexpr size_t kMaxVariants = 100000;

bool ParseNumber(const std::string& s, double* x) {
  if (s.empty()) return false;
  char* end = nullptr;
  *x = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(*x);
}

// Two axis values are the same if their texts are, or both are the same number ("5" and "5.0").
bool SameValue(const std::string& a, const std::string& b) {
  double x = 0, y = 0;
  return a == b || (ParseNumber(a, &x) && ParseNumber(b, &y) && x == y);
}

int AxisIndex(const StudyOperation& op, const std::string& key) {
  for (size_t i = 0; i < op.axes.size(); ++i) {
    if (op.axes[i].key == key) return static_cast<int>(i);
  }
  return -1;
}

const StudyOperation* FindOperation(const Study& st, const std::string& name, size_t* index) {
  for (size_t i = 0; i < st.operations.size(); ++i) {
    if (st.operations[i].name == name) {
      if (index) *index = i;
      return &st.operations[i];
    }
  }
  return nullptr;
}

std::string AxisNames(const StudyOperation& op) {
  std::string out;
  for (const auto& a : op.axes) out += (out.empty() ? "" : ", ") + a.key;
  return out.empty() ? "(none)" : out;
}

// An operation name from an operation's `operation:` key, checked against the study's.
const StudyOperation& OperationOf(const Study& st, MapReader& r, size_t* index) {
  const std::string name = r.String("operation", std::nullopt);
  const StudyOperation* op = FindOperation(st, name, index);
  if (!op) {
    std::string names;
    for (const auto& o : st.operations) names += (names.empty() ? "" : ", ") + o.name;
    r.Fail("operation", "unknown operation '" + name + "'; expected one of: " + names);
  }
  return *op;
}

// An axis key of `op` under `key` of r.
std::string AxisKey(MapReader& r, const std::string& key, const StudyOperation& op, bool optional) {
  if (optional && !r.Has(key)) {
    r.String(key, std::string());
    return "";
  }
  const std::string k = r.String(key, std::nullopt);
  if (AxisIndex(op, k) < 0) {
    r.Fail(key, "'" + k + "' is no axis of operation '" + op.name + "'; its axes: " + AxisNames(op));
  }
  return k;
}

// where: {axis key: value or [values]}: each value one of the axis's.
AxisFilter ReadFilter(MapReader& parent, const StudyOperation& op) {
  AxisFilter out;
  MapReader w = parent.Map("where", true);
  for (const std::string& key : w.Keys()) {
    const int a = AxisIndex(op, key);
    if (a < 0) w.Fail(key, "is no axis of operation '" + op.name + "'; its axes: " + AxisNames(op));
    const YAML::Node v = w.Raw(key);
    std::vector<YAML::Node> items;
    if (v.IsSequence()) {
      for (size_t i = 0; i < v.size(); ++i) items.push_back(v[i]);
    } else {
      items.push_back(v);
    }
    if (items.empty()) w.Fail(key, "expected a value of the axis or a non-empty list of them");
    std::vector<std::string> values;
    for (const auto& item : items) {
      const std::string text = YamlFlowText(item);
      const auto& have = op.axes[a].values;
      if (std::none_of(have.begin(), have.end(), [&](const std::string& h) { return SameValue(h, text); })) {
        std::string list;
        for (const auto& h : have) list += (list.empty() ? "" : ", ") + h;
        w.FailAt(key, item, "'" + text + "' is not among the axis's values (" + list + ")");
      }
      values.push_back(text);
    }
    out.push_back({key, values});
  }
  w.Done();
  return out;
}

bool Selected(const StudyOperation& op, const AxisFilter& filter, const SweepRow& row) {
  for (const auto& [key, values] : filter) {
    const int a = AxisIndex(op, key);
    if (std::none_of(values.begin(), values.end(),
                     [&](const std::string& v) { return SameValue(v, row.values[a]); })) {
      return false;
    }
  }
  return true;
}

std::vector<std::string> MetricList(MapReader& r, const std::string& key) {
  const std::vector<std::string> names = r.StringList(key, std::nullopt);
  if (names.empty()) r.Fail(key, "expected at least one metric");
  for (const auto& n : names) {
    if (!IsKnownMetric(n)) r.Fail(key, "unknown metric '" + n + "' (docs/reference/metrics.md lists them)");
  }
  return names;
}

// values: [v, ...] or {from, to, step}.
std::vector<std::string> ReadValues(MapReader& a) {
  std::vector<std::string> out;
  if (a.IsMap("values")) {
    MapReader g = a.Map("values");
    const double from = g.Number("from", std::nullopt, Range::Any());
    const double to = g.Number("to", std::nullopt, Range::Any());
    const double step = g.Number("step", std::nullopt, Range::Positive());
    g.Done();
    if (to < from) g.Fail("to", "is below 'from'");
    const double n = std::floor((to - from) / step + 1e-9);
    if (n + 1 > 1000) g.Fail("step", "gives more than 1000 values");
    for (int i = 0; i <= static_cast<int>(n); ++i) out.push_back(FormatNumber(from + i * step));
    return out;
  }
  const YAML::Node v = a.Raw("values");
  if (!v.IsDefined() || v.IsNull()) a.Fail("values", "missing; expected a list of values or {from, to, step}");
  if (!v.IsSequence() || v.size() == 0) {
    a.FailAt("values", v, "expected a non-empty list of values or {from, to, step}");
  }
  for (size_t i = 0; i < v.size(); ++i) {
    const std::string text = YamlFlowText(v[i]);
    for (const auto& seen : out) {
      if (SameValue(seen, text)) a.FailAt("values", v[i], "'" + text + "' is given twice");
    }
    out.push_back(text);
  }
  return out;
}

// Loads the operation's scenario with `sets`; a bad input is this study's error at `where`.
void CheckLoads(const StudyOperation& op, const std::vector<std::string>& sets,
                const std::function<void(const std::string&)>& fail) {
  try {
    LoadScenario(op.scenario, sets);
  } catch (const ScenarioError& e) {
    fail(e.what());
  }
}

StudyOperation ReadOperation(MapReader& r, const std::string& study_file,
                             const std::vector<StudyOperation>& before) {
  StudyOperation op;
  op.name = r.String("name", std::nullopt);
  if (op.name.empty() || op.name.find_first_not_of(
                             "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") !=
                             std::string::npos) {
    r.Fail("name", "expected a name of letters, digits, '_' and '-' (it names files)");
  }
  for (const auto& o : before) {
    if (o.name == op.name) r.Fail("name", "operation '" + op.name + "' is named twice");
  }
  const std::string scen = r.String("scenario", std::nullopt);
  fs::path p(scen);
  if (p.is_relative()) p = fs::path(study_file).parent_path() / p;
  op.scenario = p.lexically_normal().string();
  if (!fs::is_regular_file(op.scenario)) {
    r.Fail("scenario", "scenario file '" + op.scenario + "' does not exist (a relative path "
                       "resolves against the study's folder)");
  }
  {
    MapReader s = r.Map("set", true);
    for (const std::string& key : s.Keys()) op.sets.push_back(key + "=" + YamlFlowText(s.Raw(key)));
    s.Done();
    CheckLoads(op, op.sets, [&](const std::string& msg) {
      r.Fail(op.sets.empty() ? "scenario" : "set", "the scenario does not load: " + msg);
    });
  }
  auto axes = r.MapList("axes", true);
  if (axes.empty()) r.Fail("axes", "expected at least one axis {key, values}");
  size_t variants = 1;
  for (auto& a : axes) {
    SweepAxis axis;
    // key: one scenario key; keys: [k1, k2, ...] paired (each value a list, one per key).
    std::vector<std::string> keys;
    const std::string which = a.Has("keys") ? "keys" : "key";
    if (a.Has("keys")) {
      if (a.Has("key")) a.Fail("key", "give either key or keys, not both");
      keys = a.StringList("keys", std::nullopt);
      if (keys.size() < 2) a.Fail("keys", "expected at least two keys to pair (else key:)");
    } else {
      keys.push_back(a.String("key", std::nullopt));
    }
    for (size_t i = 0; i < keys.size(); ++i) {
      const std::string& k = keys[i];
      if (std::find(keys.begin(), keys.begin() + i, k) != keys.begin() + i) {
        a.Fail(which, "'" + k + "' is an axis twice (put all values on one)");
      }
      if (k.empty() || k.find('+') != std::string::npos) {
        a.Fail(which, "expected scenario key paths (e.g. phases.0.feedback), got '" + k + "'");
      }
      for (const auto& b : op.axes) {
        for (size_t x = 0, y; x <= b.key.size(); x = y + 1) {
          y = std::min(b.key.find('+', x), b.key.size());
          if (b.key.compare(x, y - x, k) == 0 && y - x == k.size()) {
            a.Fail(which, "'" + k + "' is an axis twice (put all values on one)");
          }
        }
      }
      for (const auto& s : op.sets) {
        if (s.compare(0, k.size() + 1, k + "=") == 0) {
          a.Fail(which, "'" + k + "' is also in set: (an axis overrides it in every variant)");
        }
      }
      axis.key += (axis.key.empty() ? "" : "+") + k;
    }
    op.labels.push_back(a.String("label", axis.key));
    axis.values = ReadValues(a);
    a.Done({"key", "keys"});
    // Each value on its own, so a bad key or value is one line before any run.
    for (const auto& v : axis.values) {
      std::vector<std::string> sets = op.sets;
      try {
        for (auto& x : AxisAssignments(axis.key, v)) sets.push_back(x);
      } catch (const ScenarioError& e) {
        a.Fail("values", e.what());
      }
      CheckLoads(op, sets, [&](const std::string& msg) {
        a.Fail("values", "value '" + v + "' does not load: " + msg);
      });
    }
    variants *= axis.values.size();
    if (variants > kMaxVariants) a.Fail("values", "the operation has more than 100000 variants");
    op.axes.push_back(axis);
  }
  return op;
}

// A figure coordinate: the value itself, or for a paired axis its first element ("[0.01, 4]").
bool Coordinate(const std::string& v, double* x) {
  if (ParseNumber(v, x)) return true;
  if (v.empty() || v.front() != '[') return false;
  try {
    const YAML::Node list = YAML::Load(v);  // the flow text a paired axis value is kept as
    return list.IsSequence() && list.size() > 0 && list[0].IsScalar() &&
           ParseNumber(list[0].Scalar(), x);
  } catch (const YAML::Exception&) {
    return false;
  }
}

StudyFigure ReadFigure(MapReader& f, const StudyOperation& op) {
  StudyFigure fig;
  fig.kind = f.String("kind", std::nullopt, {"polar", "map", "lines"});
  f.SetVariant(fig.kind);  // the kind's axes
  const bool polar = fig.kind == "polar", lines = fig.kind == "lines";
  const char* x_key = polar ? "radius" : "x";
  const char* y_key = polar ? "angle" : "y";
  fig.x = AxisKey(f, x_key, op, false);
  if (!lines) {
    fig.y = AxisKey(f, y_key, op, false);
    if (fig.x == fig.y) f.Fail(y_key, "expected another axis than '" + fig.x + "'");
  }
  fig.by = AxisKey(f, "by", op, true);
  if (fig.by == fig.x || (!lines && fig.by == fig.y)) {
    f.Fail("by", "expected an axis other than the figure's own");
  }
  fig.metrics = MetricList(f, "metrics");
  fig.where = ReadFilter(f, op);
  fig.title = f.String("title", std::string());
  f.Done();
  for (const std::string& key : {fig.x, fig.y}) {
    if (key.empty()) continue;
    for (const auto& v : op.axes[AxisIndex(op, key)].values) {
      double x = 0;
      if (!Coordinate(v, &x)) {
        f.Fail(key == fig.x ? x_key : y_key,
               "axis '" + key + "' has the value '" + v + "'; expected numbers only (or lists "
               "whose first element is one)");
      }
    }
  }
  // Every other axis must be fixed to one value, or the figure would mix variants.
  for (const auto& a : op.axes) {
    if (a.key == fig.x || a.key == fig.y || a.key == fig.by || a.values.size() == 1) continue;
    auto it = std::find_if(fig.where.begin(), fig.where.end(),
                           [&](const auto& w) { return w.first == a.key; });
    if (it == fig.where.end() || it->second.size() != 1) {
      f.Fail("where", "axis '" + a.key + "' has " + std::to_string(a.values.size()) +
                          " values: fix one with where: {" + a.key + ": VALUE} (or make it 'by')");
    }
  }
  return fig;
}

std::string RowLabel(const StudyOperation& op, const SweepRow& row) {
  std::string out;
  for (size_t i = 0; i < op.axes.size(); ++i) {
    if (op.axes[i].values.size() == 1) continue;
    out += (out.empty() ? "" : ", ") + op.labels[i] + " = " + row.values[i];
  }
  return out.empty() ? "(the one variant)" : out;
}

bool FailedRun(const SweepRow& r) {
  return r.exit_code >= 2 || (r.exit_code != 0 && !r.message.empty()) || !r.metrics.is_object();
}

std::optional<double> MetricOf(const SweepRow& r, const std::string& name) {
  if (!r.metrics.is_object()) return std::nullopt;
  const auto it = r.metrics.find(name);
  if (it == r.metrics.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", x);
  return buf;
}

std::string BoundText(const Bound& b) {
  if (b.min && b.max) return Num(*b.min) + " .. " + Num(*b.max);
  return b.max ? "≤ " + Num(*b.max) : "≥ " + Num(*b.min);
}

}  // namespace

Study LoadStudy(const std::string& path) {
  auto ctx = std::make_shared<ReadContext>();
  ctx->file = path;
  ctx->schema = &StudySchema();
  YAML::Node root = LoadYamlFile(path, "study");
  if (!root.IsMap()) throw ScenarioError(path + ": expected a YAML map of study keys");
  YAML::Node resolved(YAML::NodeType::Map);
  MapReader top(ctx, root, "", resolved);
  Study st;
  st.file = path;
  st.name = top.String("name", fs::path(path).stem().string());
  if (st.name.empty() || st.name.find_first_of("/\\") != std::string::npos || st.name == "." ||
      st.name == "..") {
    top.Fail("name", "expected a non-empty name without '/' (it names the output folder)");
  }
  st.description = top.String("description", std::string());
  auto ops = top.MapList("operations", true);
  if (ops.empty()) top.Fail("operations", "expected at least one operation {name, scenario, axes}");
  for (size_t k = 0; k < ops.size(); ++k) {
    st.operations.push_back(ReadOperation(ops[k], path, st.operations));
  }
  // Figures are read after every operation: their axis keys are checked against its axes.
  for (size_t k = 0; k < ops.size(); ++k) {
    for (auto& f : ops[k].MapList("figures", false)) {
      st.operations[k].figures.push_back(ReadFigure(f, st.operations[k]));
    }
    ops[k].Done();
  }
  for (auto& c : top.MapList("claims", false)) {
    StudyClaim claim;
    claim.statement = c.String("statement", std::nullopt);
    if (claim.statement.empty()) c.Fail("statement", "expected the claim in words");
    size_t index = 0;
    const StudyOperation& op = OperationOf(st, c, &index);
    claim.operation = op.name;
    claim.where = ReadFilter(c, op);
    claim.goals = ReadBounds(c, "goals");
    if (claim.goals.empty()) c.Fail("goals", "expected at least one goal {metric: {min, max}}");
    claim.why = c.String("why", std::string());
    c.Done();
    st.claims.push_back(claim);
  }
  for (auto& c : top.MapList("comparisons", false)) {
    StudyComparison cmp;
    size_t index = 0;
    const StudyOperation& op = OperationOf(st, c, &index);
    cmp.operation = op.name;
    cmp.by = AxisKey(c, "by", op, false);
    cmp.metrics = MetricList(c, "metrics");
    c.Done();
    st.comparisons.push_back(cmp);
  }
  top.Done();
  return st;
}

size_t StudySize(const Study& study) {
  size_t n = 0;
  for (const auto& op : study.operations) n += SweepSize(op.axes);
  return n;
}

StudyRows RunStudy(const Study& study, int jobs, const Shard& shard, Progress* progress) {
  const InputSnapshot inputs;  // the operations' files as they were when the study began
  StudyRows rows;
  for (const auto& op : study.operations) {
    rows.push_back(RunSweep(op.scenario, op.axes, op.sets, jobs, shard, progress));
  }
  return rows;
}

std::string StudyCsv(const Study& study, const StudyRows& rows) {
  // One table: the operation as the first column, then the union of the axis keys.
  std::vector<SweepAxis> columns{{"operation", {}}};
  for (const auto& op : study.operations) {
    for (const auto& a : op.axes) {
      if (std::none_of(columns.begin(), columns.end(), [&](const SweepAxis& c) { return c.key == a.key; })) {
        columns.push_back({a.key, {}});
      }
    }
  }
  std::vector<SweepRow> all;
  for (size_t o = 0; o < study.operations.size(); ++o) {
    const StudyOperation& op = study.operations[o];
    for (const SweepRow& r : rows[o]) {
      SweepRow x = r;
      x.values.assign(columns.size(), "");
      x.values[0] = op.name;
      for (size_t c = 1; c < columns.size(); ++c) {
        const int a = AxisIndex(op, columns[c].key);
        if (a >= 0) x.values[c] = r.values[a];
      }
      all.push_back(std::move(x));
    }
  }
  return SweepCsv(columns, all);
}

ClaimOutcome JudgeClaim(const Study& study, const StudyClaim& claim, const StudyRows& rows) {
  size_t index = 0;
  const StudyOperation& op = *FindOperation(study, claim.operation, &index);
  ClaimOutcome out;
  for (const Bound& g : claim.goals) {
    GoalOutcome goal;
    goal.goal = g;
    out.goals.push_back(std::move(goal));
  }
  for (const SweepRow& r : rows[index]) {
    if (!Selected(op, claim.where, r)) continue;
    ++out.variants;
    const std::string label = RowLabel(op, r);
    bool ok = true;
    if (FailedRun(r)) {
      out.failed_runs.push_back(label + ": exit " + std::to_string(r.exit_code) + ": " + r.message);
      ok = false;
    }
    for (GoalOutcome& g : out.goals) {
      const std::optional<double> v = MetricOf(r, g.goal.metric);
      if (!v) {
        g.missing.push_back(label);
        ok = false;
        continue;
      }
      const bool within = (!g.goal.min || *v >= *g.goal.min) && (!g.goal.max || *v <= *g.goal.max);
      if (within) ++g.within;
      ok = ok && within;
      // The worst: the largest for an upper bound, the smallest for a lower one (first wins ties).
      const bool worse = !g.has_worst || (g.goal.max ? *v > g.worst : *v < g.worst);
      if (worse) g.has_worst = true, g.worst = *v, g.worst_at = label;
    }
    if (ok) ++out.passing;
  }
  return out;
}

std::vector<std::string> StudyFigureFiles(const Study& study) {
  std::vector<std::string> out;
  for (const auto& op : study.operations) {
    for (size_t k = 0; k < op.figures.size(); ++k) {
      out.push_back("figures/" + op.name + "_" + std::to_string(k + 1) + ".png");
    }
  }
  return out;
}

nlohmann::json StudySpecJson(const Study& study) {
  nlohmann::json ops = nlohmann::json::array();
  const std::vector<std::string> files = StudyFigureFiles(study);
  size_t file = 0;
  for (const auto& op : study.operations) {
    nlohmann::json axes = nlohmann::json::array();
    for (size_t i = 0; i < op.axes.size(); ++i) {
      axes.push_back({{"key", op.axes[i].key}, {"label", op.labels[i]}, {"values", op.axes[i].values}});
    }
    nlohmann::json figs = nlohmann::json::array();
    for (const auto& f : op.figures) {
      nlohmann::json where = nlohmann::json::object();
      for (const auto& [k, v] : f.where) where[k] = v;
      figs.push_back({{"kind", f.kind}, {"x", f.x}, {"y", f.y}, {"by", f.by}, {"metrics", f.metrics},
                      {"where", where}, {"title", f.title}, {"file", files[file++]}});
    }
    ops.push_back({{"name", op.name}, {"scenario", op.scenario}, {"axes", axes}, {"figures", figs}});
  }
  return {{"format", "ftlab-study/1"}, {"name", study.name}, {"file", study.file}, {"operations", ops}};
}

namespace {

// report.md's sections, in order.
void ReportOperations(const Study& study, std::ostream& md) {
  md << "## Operations\n\n| operation | scenario | set | axes |\n|---|---|---|---|\n";
  for (const auto& op : study.operations) {
    std::string sets, axes;
    for (const auto& s : op.sets) sets += (sets.empty() ? "" : "<br>") + ("`" + s + "`");
    for (size_t i = 0; i < op.axes.size(); ++i) {
      std::string vals;
      for (const auto& v : op.axes[i].values) vals += (vals.empty() ? "" : ", ") + v;
      axes += (axes.empty() ? "" : "<br>") + ("`" + op.axes[i].key + "`: " + vals);
    }
    md << "| " << op.name << " | `" << op.scenario << "` | " << (sets.empty() ? "—" : sets)
       << " | " << axes << " |\n";
  }

}

void ReportClaim(const Study& study, const StudyRows& rows, size_t c, std::ostream& md) {
  const StudyClaim& claim = study.claims[c];
  const ClaimOutcome out = JudgeClaim(study, claim, rows);
  md << "\n### " << c + 1 << ". " << claim.statement << "\n\n";
  std::string where;
  for (const auto& [k, v] : claim.where) {
    std::string vals;
    for (const auto& x : v) vals += (vals.empty() ? "" : " or ") + x;
    where += (where.empty() ? "" : ", ") + ("`" + k + "` = " + vals);
  }
  md << "**" << (out.holds() ? "Holds" : "Does not hold") << "**: " << out.passing << " of "
     << out.variants << " variants of `" << claim.operation << "`"
     << (where.empty() ? "" : " where " + where) << " meet every goal.\n\n";
  if (!claim.why.empty()) md << "Why (the study file's explanation): " << claim.why << "\n\n";
  md << "| goal | bound | worst | at | margin to the bound | variants within |\n"
     << "|---|---|---|---|---|---|\n";
  for (const GoalOutcome& g : out.goals) {
    std::string worst = "—", margin = "—";
    if (g.has_worst) {
      worst = Num(g.worst);
      const double bound = g.goal.max ? *g.goal.max : *g.goal.min;
      const double m = g.goal.max ? bound - g.worst : g.worst - bound;
      margin = Num(m) + (bound != 0 ? " (" + Num(100 * m / std::fabs(bound)) + "% of it)" : "");
      if (m < 0) margin = "**" + margin + ": beyond**";
    }
    md << "| `" << g.goal.metric << "` | " << BoundText(g.goal) << " | " << worst << " | "
       << (g.has_worst ? g.worst_at : "—") << " | " << margin << " | " << g.within << " / "
       << out.variants << (g.missing.empty() ? "" : " (" + std::to_string(g.missing.size()) + " null)")
       << " |\n";
  }
  const size_t shown = std::min<size_t>(out.failed_runs.size(), 10);
  if (shown > 0) {
    md << "\nRuns that failed (" << out.failed_runs.size() << "):\n\n";
    for (size_t i = 0; i < shown; ++i) md << "- " << out.failed_runs[i] << "\n";
    if (out.failed_runs.size() > shown) md << "- … (study.csv lists every one)\n";
  }
  for (const GoalOutcome& g : out.goals) {
    if (g.missing.empty() || !out.failed_runs.empty()) continue;
    md << "\n`" << g.goal.metric << "` is null (does not apply, or never settled) in "
       << g.missing.size() << " variants, e.g. " << g.missing.front() << ".\n";
  }
}

void ReportComparison(const Study& study, const StudyRows& rows, const StudyComparison& cmp,
                      std::ostream& md) {
  size_t index = 0;
  const StudyOperation& op = *FindOperation(study, cmp.operation, &index);
  const int a = AxisIndex(op, cmp.by);
  md << "\n### `" << cmp.operation << "` by " << op.labels[a] << "\n\n"
     << "Over the variants of each value (failed runs left out): min / median / max, and "
     << "where the max is (the value alone where one variant has it).\n\n| metric |";
  for (const auto& v : op.axes[a].values) md << " " << v << " |";
  md << "\n|---|";
  for (size_t i = 0; i < op.axes[a].values.size(); ++i) md << "---|";
  md << "\n";
  for (const std::string& m : cmp.metrics) {
    md << "| `" << m << "` |";
    for (const auto& v : op.axes[a].values) {
      std::vector<std::pair<double, std::string>> xs;
      for (const SweepRow& r : rows[index]) {
        if (!SameValue(r.values[a], v) || FailedRun(r)) continue;
        if (const auto x = MetricOf(r, m)) xs.push_back({*x, RowLabel(op, r)});
      }
      if (xs.empty()) {
        md << " — |";
        continue;
      }
      std::vector<double> sorted;
      for (const auto& x : xs) sorted.push_back(x.first);
      std::sort(sorted.begin(), sorted.end());
      const size_t n = sorted.size();
      const double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
      const auto max = std::max_element(xs.begin(), xs.end(), [](const auto& p, const auto& q) {
        return p.first < q.first;
      });
      if (n == 1) {  // one variant of this value: its number alone
        md << " " << Num(sorted.front()) << " |";
        continue;
      }
      md << " " << Num(sorted.front()) << " / " << Num(median) << " / " << Num(sorted.back())
         << " (" << max->second << ") |";
    }
    md << "\n";
  }
}

void ReportFigures(const Study& study, std::ostream& md) {
  if (!StudyFigureFiles(study).empty()) {
    md << "\n## Figures\n\n";
    const auto files = StudyFigureFiles(study);
    size_t file = 0;
    for (const auto& op : study.operations) {
      for (const auto& f : op.figures) {
        std::string metrics;
        for (const auto& m : f.metrics) metrics += (metrics.empty() ? "" : ", ") + m;
        md << "![" << (f.title.empty() ? op.name + ": " + metrics : f.title) << "]("
           << files[file++] << ")\n\n";
      }
    }
  }
}

}  // namespace

std::string StudyReport(const Study& study, const StudyRows& rows, bool with_figures) {
  std::ostringstream md;
  md << "# Study " << study.name << "\n\n";
  if (!study.description.empty()) md << study.description << "\n\n";
  md << "Reproduce: `build/ftlab study " << study.file << "` (add `--jobs N`; `--shard K/N` and "
     << "`--merge DIR` give the same tables).\n\n";
  size_t total = 0, failed = 0;
  for (size_t o = 0; o < rows.size(); ++o) {
    for (const auto& r : rows[o]) total += 1, failed += FailedRun(r) ? 1 : 0;
  }
  md << total << " variants in " << study.operations.size() << " operations; " << failed
     << " of them failed to run (listed under their claim). Every value is a metric of "
     << "metrics.json (docs/reference/metrics.md); `contact_*` metrics judge the ground-truth contact "
     << "wrench from the physics, the others the regulated feedback. The full table is "
     << "study.csv.\n\n";

  ReportOperations(study, md);
  if (!study.claims.empty()) md << "\n## Claims\n";
  for (size_t c = 0; c < study.claims.size(); ++c) ReportClaim(study, rows, c, md);
  if (!study.comparisons.empty()) md << "\n## Comparisons\n";
  for (const StudyComparison& cmp : study.comparisons) ReportComparison(study, rows, cmp, md);
  if (with_figures) ReportFigures(study, md);
  return md.str();
}

std::string StudyPartsDir(const std::string& dir, const std::string& operation) {
  return dir + "/parts/" + operation;
}

StudyRows MergeStudyParts(const Study& study, const std::string& dir) {
  StudyRows rows;
  for (const auto& op : study.operations) {
    const std::string parts = StudyPartsDir(dir, op.name);
    const SweepTable t = MergeSweepParts(parts);
    if (t.fingerprint != SweepFingerprint(op.scenario, op.axes, op.sets)) {
      throw ScenarioError(parts + ": the parts belong to another study than " + study.file +
                          " (operation '" + op.name + "': its scenario, set: or axes differ)");
    }
    rows.push_back(t.rows);
  }
  return rows;
}

}  // namespace ftlab
