#include "study/study.h"
#include "study/study_detail.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <sstream>
#include <utility>

#include "io/input_file.h"
#include "metrics/metric_names.h"
#include "schema/yaml_reader.h"

namespace ftlab {

namespace fs = std::filesystem;
using namespace study_detail;  // (study_detail.h)

namespace {

constexpr size_t kMaxVariants = 100000;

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
