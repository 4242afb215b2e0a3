// Reading a study file: its operations, axes, figures, claims and comparisons, each checked
// against the operations' scenarios before any run.
#include "study/study.h"

#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>

#include "io/input_file.h"
#include "ops/registry.h"
#include "schema/yaml_reader.h"
#include "study/study_detail.h"
#include "study/study_keys.h"

namespace ftlab {

namespace fs = std::filesystem;
using namespace study_detail;  // (study_detail.h)

namespace {

constexpr size_t kMaxVariants = 100000;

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


std::vector<std::string> MetricList(MapReader& r, const std::string& key) {
  const std::vector<std::string> names = r.StringList(key, std::nullopt);
  if (names.empty()) r.Fail(key, "expected at least one metric");
  for (const auto& n : names) {
    if (!ops::IsKnownMetric(n)) r.Fail(key, "unknown metric '" + n + "' (docs/reference/metrics.md lists them)");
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

}  // namespace ftlab
