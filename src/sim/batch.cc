#include "sim/batch.h"

#include <algorithm>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <atomic>
#include <thread>
#include <filesystem>
#include <functional>
#include <set>
#include <sstream>

namespace ftlab {
namespace {

namespace fs = std::filesystem;

// Runs one scenario; bad input and divergence become exit codes with their message.
int RunOne(const std::string& file, const std::vector<std::string>& sets, RunResult* out,
           std::string* message) {
  try {
    Scenario s = LoadScenario(file, sets);
    const ArmModel arm = PrepareScenario(&s);
    RunOptions o;
    o.write_outputs = false;
    *out = RunScenario(s, arm, o);
    if (out->status == RunResult::Status::kDiverged) *message = out->diagnostic;
    return out->ExitCode();
  } catch (const ScenarioError& e) {
    *message = e.what();
  } catch (const ModelError& e) {
    *message = e.what();
  }
  return 2;
}

}  // namespace

std::vector<std::string> CollectScenarios(const std::vector<std::string>& paths,
                                          const std::string& default_dir) {
  std::vector<std::string> in = paths.empty() ? std::vector<std::string>{default_dir} : paths;
  std::vector<std::string> files;
  for (const std::string& p : in) {
    if (fs::is_directory(p)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(p)) {
        if (e.path().extension() == ".yaml") found.push_back(e.path().string());
      }
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.push_back(p);
    }
  }
  return files;
}

void ParallelFor(size_t n, int jobs, const std::function<void(size_t)>& task) {
  if (jobs <= 1 || n <= 1) {
    for (size_t i = 0; i < n; ++i) task(i);
    return;
  }
#ifdef __GLIBC__
  // Every run allocates megabyte blocks (mjData, model copy, plans). glibc serves those with fresh
  // mmap'd pages and returns them on free; the page faults of parallel runs then serialise on the
  // process's memory-map lock (measured: 1.5-1.7x on 2 cores for short runs, 1.9x with this).
  // Keeping them in the heap lets later runs reuse already-mapped pages.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
  std::atomic<size_t> next{0};
  std::vector<std::thread> pool;
  for (int j = 0; j < std::min<int>(jobs, static_cast<int>(n)); ++j) {
    pool.emplace_back([&] {
      for (size_t i; (i = next.fetch_add(1)) < n;) task(i);
    });
  }
  for (auto& t : pool) t.join();
}

std::vector<CheckOutcome> RunChecks(const std::vector<std::string>& files,
                                    const std::vector<std::string>& sets, int jobs) {
  std::vector<CheckOutcome> out(files.size());
  ParallelFor(files.size(), jobs, [&](size_t i) {
    CheckOutcome& c = out[i];
    c.file = files[i];
    RunResult r;
    c.exit_code = RunOne(files[i], sets, &r, &c.message);
    c.checks = r.checks;
    if (c.exit_code == 0 && c.checks.empty()) {
      c.exit_code = 1;
      c.message = "no expect: bounds (a shipped scenario must be regression-checked)";
    }
  });
  return out;
}

SweepAxis ParseSweepAxis(const std::string& spec) {
  const size_t eq = spec.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size()) {
    throw ScenarioError("--vary " + spec + ": expected KEY.PATH=V1,V2,...");
  }
  SweepAxis a;
  a.key = spec.substr(0, eq);
  std::string cur;
  int depth = 0;
  for (char c : spec.substr(eq + 1)) {
    if (c == '[' || c == '{') ++depth;
    if (c == ']' || c == '}') --depth;
    if (c == ',' && depth == 0) {
      a.values.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  a.values.push_back(cur);
  for (const auto& v : a.values) {
    if (v.empty()) throw ScenarioError("--vary " + spec + ": empty value");
  }
  return a;
}

std::vector<SweepRow> RunSweep(const std::string& file, const std::vector<SweepAxis>& axes,
                               const std::vector<std::string>& sets, int jobs) {
  // The variants first (first axis fastest), then the runs.
  std::vector<SweepRow> rows;
  std::vector<size_t> idx(axes.size(), 0);
  while (true) {
    SweepRow row;
    for (size_t k = 0; k < axes.size(); ++k) row.values.push_back(axes[k].values[idx[k]]);
    rows.push_back(std::move(row));
    size_t k = 0;
    for (; k < axes.size(); ++k) {
      if (++idx[k] < axes[k].values.size()) break;
      idx[k] = 0;
    }
    if (k == axes.size()) break;
  }
  ParallelFor(rows.size(), jobs, [&](size_t i) {
    std::vector<std::string> all = sets;
    for (size_t k = 0; k < axes.size(); ++k) all.push_back(axes[k].key + "=" + rows[i].values[k]);
    RunResult r;
    rows[i].exit_code = RunOne(file, all, &r, &rows[i].message);
    rows[i].metrics = r.metrics;
  });
  return rows;
}

std::string SweepCsv(const std::vector<SweepAxis>& axes, const std::vector<SweepRow>& rows) {
  std::vector<std::string> names;  // scalar metrics, in a stable order
  for (const SweepRow& r : rows) {
    for (const auto& [k, v] : r.metrics.items()) {
      if ((v.is_number() || v.is_null()) && std::find(names.begin(), names.end(), k) == names.end()) {
        names.push_back(k);
      }
    }
  }
  std::sort(names.begin(), names.end());
  auto quote = [](const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  std::ostringstream out;
  out.precision(10);
  for (const auto& a : axes) out << quote(a.key) << ",";
  out << "exit_code";
  for (const auto& n : names) out << "," << n;
  out << "\n";
  for (const SweepRow& r : rows) {
    for (const auto& v : r.values) out << quote(v) << ",";
    out << r.exit_code;
    for (const auto& n : names) {
      out << ",";
      const auto it = r.metrics.find(n);
      if (it != r.metrics.end() && it->is_number()) out << it->get<double>();
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace ftlab
