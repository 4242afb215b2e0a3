#include "sim/batch.h"
#include "sim/isolation.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include "schema/yaml_reader.h"

#include "io/input_file.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <thread>

#include "common/allocator.h"
#include "common/interrupt.h"
#include "sim/law_watchdog.h"

namespace ftlab {

namespace fs = std::filesystem;

int RunVariant(const std::string& file, const std::vector<std::string>& sets, RunResult* out,
               std::string* message) {
  try {
    Scenario s = LoadScenario(file, sets);
    const RunPlan plan = PlanScenario(s);
    // A law from a library is code ftlab does not own: its run gets a process of its own.
    if (UsesLawLibrary(s)) return RunIsolated(s, plan, out, message);
    RunOptions o;
    o.write_outputs = false;
    *out = RunScenario(s, plan, o);
    *message = out->diagnostic;  // why it diverged, or failures that are no bound
    return out->ExitCode();
  } catch (const InputError& e) {
    *message = e.what();
  } catch (const Interrupted& e) {
    // On a worker thread: ends this variant (the batch stops at the next one), never the
    // process through std::terminate.
    *message = e.what();
    return 128 + (InterruptSignal() ? InterruptSignal() : 2);
  } catch (const std::bad_alloc&) {
    *message = "out of memory (the variant asks for more than this machine has)";
    return 2;
  } catch (const std::exception& e) {
    *message = std::string("internal error: ") + e.what();
    return 3;
  } catch (...) {
    *message = "the run threw an exception that is no std::exception";
    return 3;
  }
  return 2;
}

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

void ParallelFor(size_t n, int jobs, const std::function<void(size_t)>& task,
                 Progress* progress) {
  if (jobs <= 1 || n <= 1) {
    for (size_t i = 0; i < n && !InterruptRequested(); ++i) {
      task(i);
      if (progress) progress->Tick();
    }
    return;
  }
  KeepLargeAllocationsInHeap();  // page faults would serialise the runs (common/allocator.h)
  std::atomic<size_t> next{0};
  std::vector<std::thread> pool;
  for (int j = 0; j < std::min<int>(jobs, static_cast<int>(n)); ++j) {
    pool.emplace_back([&] {
      for (size_t i; !InterruptRequested() && (i = next.fetch_add(1)) < n;) {
        task(i);
        if (progress) progress->Tick();
      }
    });
  }
  for (auto& t : pool) t.join();
}

std::vector<CheckOutcome> RunChecks(const std::vector<std::string>& files,
                                    const std::vector<std::string>& sets, int jobs,
                                    Progress* progress) {
  const InputSnapshot inputs;  // every scenario read once, as it was when the check began
  std::vector<CheckOutcome> out(files.size());
  ParallelFor(files.size(), jobs, [&](size_t i) {
    CheckOutcome& c = out[i];
    c.file = files[i];
    RunResult r;
    c.exit_code = RunVariant(files[i], sets, &r, &c.message);
    c.checks = r.checks;
    c.metrics = r.metrics;
    if (!r.metrics_document.empty()) {
      c.scenario = nlohmann::json::parse(r.metrics_document).value("scenario", "");
    }
    if (c.exit_code == 0 && c.checks.empty()) {
      c.exit_code = 1;
      c.message = "no expect: bounds (a shipped scenario must be regression-checked)";
    }
  }, progress);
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

SweepAxis MakeSweepAxis(const std::string& key, const std::vector<std::string>& values) {
  if (key.empty()) throw ScenarioError("sweep: an axis with an empty key");
  if (values.empty()) throw ScenarioError("sweep: axis " + key + ": no values");
  for (const auto& v : values) {
    if (v.empty()) throw ScenarioError("sweep: axis " + key + ": empty value");
  }
  return {key, values};
}

std::vector<std::string> AxisAssignments(const std::string& key, const std::string& value) {
  if (key.find('+') == std::string::npos) return {key + "=" + value};
  std::vector<std::string> keys;
  for (size_t a = 0, b; a <= key.size(); a = b + 1) {
    b = std::min(key.find('+', a), key.size());
    keys.push_back(key.substr(a, b - a));
    if (keys.back().empty()) throw ScenarioError("axis " + key + ": an empty key in the pair");
  }
  YAML::Node v;
  try {
    v = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw ScenarioError("axis " + key + ": value '" + value + "' is no YAML value: " + e.msg);
  }
  if (!v.IsSequence() || v.size() != keys.size()) {
    throw ScenarioError("axis " + key + ": value '" + value + "': expected a list of " +
                        std::to_string(keys.size()) + " values, one per key");
  }
  std::vector<std::string> out;
  for (size_t i = 0; i < keys.size(); ++i) out.push_back(keys[i] + "=" + YamlFlowText(v[i]));
  return out;
}

Shard ParseShard(const std::string& spec) {
  // Whole numbers only, within bounds (no wrap-around: 1/4294967297 is no 1/1).
  const std::string expected = "--shard " + spec + ": expected K/N with 1 <= K <= N <= " +
                               std::to_string(kMaxShards) + " (e.g. 2/8)";
  const size_t slash = spec.find('/');
  auto whole = [&](const std::string& t) {
    if (t.empty() || t.size() > 9 || t.find_first_not_of("0123456789") != std::string::npos) {
      throw ScenarioError(expected);
    }
    return std::stoi(t);
  };
  if (slash == std::string::npos) throw ScenarioError(expected);
  Shard sh;
  sh.k = whole(spec.substr(0, slash));
  sh.n = whole(spec.substr(slash + 1));
  if (sh.n < 1 || sh.n > kMaxShards || sh.k < 1 || sh.k > sh.n) throw ScenarioError(expected);
  return sh;
}

std::string ShardProblem(const Shard& sh) {
  if (sh.n >= 1 && sh.n <= kMaxShards && sh.k >= 1 && sh.k <= sh.n) return "";
  return "--shard " + std::to_string(sh.k) + "/" + std::to_string(sh.n) +
         ": expected K/N with 1 <= K <= N <= " + std::to_string(kMaxShards) + " (e.g. 2/8)";
}

long ShardSize(size_t total, const Shard& sh) {
  const size_t first = static_cast<size_t>(sh.k - 1);  // the indices first, first + N, ...
  return total > first ? static_cast<long>((total - first + sh.n - 1) / sh.n) : 0;
}

size_t SweepSize(const std::vector<SweepAxis>& axes) {
  size_t n = 1;
  for (const auto& a : axes) n *= a.values.size();
  return n;
}

std::vector<SweepRow> RunSweep(const std::string& file, const std::vector<SweepAxis>& axes,
                               const std::vector<std::string>& sets, int jobs, const Shard& shard,
                               Progress* progress) {
  const InputSnapshot inputs;  // every variant runs the files as they were at the start
  // Distinct keys, also inside paired axes ("a+b"): a key set twice would run one value only.
  std::vector<std::pair<std::string, std::string>> keys;  // key, its axis
  for (const SweepAxis& a : axes) {
    std::stringstream ss(a.key);
    for (std::string k; std::getline(ss, k, '+');) {
      for (const auto& [seen, axis] : keys) {
        if (seen == k) {
          throw ScenarioError("--vary " + a.key + ": key '" + k + "' is given twice" +
                              (axis == a.key ? std::string(" in this axis") : " (also in --vary " + axis + ")") +
                              "; the axes of a sweep must be distinct keys (put all values on one --vary)");
        }
      }
      keys.emplace_back(k, a.key);
    }
  }
  // The shard's variants first (first axis fastest), then the runs.
  std::vector<SweepRow> rows;
  const size_t total = SweepSize(axes);
  for (size_t i = static_cast<size_t>(shard.k - 1); i < total; i += static_cast<size_t>(shard.n)) {
    SweepRow row;
    row.index = i;
    size_t rest = i;
    for (const SweepAxis& a : axes) {
      row.values.push_back(a.values[rest % a.values.size()]);
      rest /= a.values.size();
    }
    rows.push_back(std::move(row));
  }
  // Every variant's overrides and scenario are checked before any runs: a bad value is one
  // line naming it, with no table (never a table whose bad rows ran beside the good ones).
  std::vector<std::vector<std::string>> variant_sets(rows.size(), sets);
  for (size_t i = 0; i < rows.size(); ++i) {
    std::string label;
    for (size_t k = 0; k < axes.size(); ++k) label += (k ? " " : "") + axes[k].key + "=" + rows[i].values[k];
    try {
      for (size_t k = 0; k < axes.size(); ++k) {
        for (auto& a : AxisAssignments(axes[k].key, rows[i].values[k])) variant_sets[i].push_back(a);
      }
      LoadScenario(file, variant_sets[i]);
    } catch (const InputError& e) {
      throw ScenarioError("variant " + std::to_string(rows[i].index) + " (" + label + "): " + e.what());
    }
  }
  ParallelFor(rows.size(), jobs, [&](size_t i) {
    RunResult r;
    rows[i].exit_code = RunVariant(file, variant_sets[i], &r, &rows[i].message);
    rows[i].metrics = r.metrics;
  }, progress);
  return rows;
}

namespace {
constexpr const char* kPartFormat = "ftlab-sweep-part/1";
}  // namespace

std::string SweepFingerprint(const std::string& file, const std::vector<SweepAxis>& axes,
                             const std::vector<std::string>& sets) {
  // What the variants run: the scenario's bytes, its model's and its law libraries' (read
  // through the batch's InputSnapshot: the bytes that ran, not the file as it is at the end).
  std::string text = ReadInputFile(file, kMiB, "scenario");
  try {
    const Scenario s = LoadScenario(file, sets);
    text += '\3' + ReadInputFile(s.model.mjcf, 64 * kMiB, "MJCF model");
    for (const Phase& ph : s.phases) {
      if (ph.user_law && !ph.user_law->library.empty()) {
        text += '\4' + ReadInputFile(ph.user_law->library, 1024 * kMiB, "law library");
      }
    }
  } catch (const InputError&) {
    // a scenario that does not load: its variants failed as bad input; its bytes fingerprint it
  }
  for (const auto& a : axes) {
    text += '\0' + a.key;
    for (const auto& v : a.values) text += '\1' + v;
  }
  for (const auto& x : sets) text += '\2' + x;
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string SweepPartName(const Shard& shard) {
  return "part-" + std::to_string(shard.k) + "-of-" + std::to_string(shard.n) + ".json";
}

std::string SweepPartJson(const std::string& file, const std::vector<SweepAxis>& axes,
                          const std::vector<std::string>& sets, const Shard& shard,
                          const std::vector<SweepRow>& rows) {
  nlohmann::json doc;
  doc["format"] = kPartFormat;
  doc["scenario"] = file;
  doc["fingerprint"] = SweepFingerprint(file, axes, sets);
  doc["shard"] = {shard.k, shard.n};
  doc["total"] = SweepSize(axes);
  nlohmann::json ax = nlohmann::json::array();
  for (const auto& a : axes) ax.push_back({{"key", a.key}, {"values", a.values}});
  doc["axes"] = ax;
  doc["sets"] = sets;
  nlohmann::json rs = nlohmann::json::array();
  for (const auto& r : rows) {
    rs.push_back({{"index", r.index},
                  {"values", r.values},
                  {"exit_code", r.exit_code},
                  {"message", r.message},
                  {"metrics", r.metrics}});
  }
  doc["rows"] = rs;
  return doc.dump(1) + "\n";
}

namespace {

// A part's row `r` of variant i (shard k of n), checked against the sweep's axes: it is of its
// shard, its values are the product's at its index (first axis fastest), its exit code is one,
// and its metrics are numbers, nulls or lists (never text). Throws std::runtime_error.
SweepRow ReadPartRow(const nlohmann::json& r, const std::vector<SweepAxis>& axes, size_t i, int k,
                     int n) {
  const std::string variant = "variant " + std::to_string(i);
  if (i % static_cast<size_t>(n) != static_cast<size_t>(k - 1)) {
    throw std::runtime_error(variant + " is not of shard " + std::to_string(k));
  }
  SweepRow row;
  row.index = i;
  row.values = r.at("values").get<std::vector<std::string>>();
  size_t rest = i;
  for (size_t a = 0; a < axes.size(); ++a) {
    const auto& vs = axes[a].values;
    if (row.values.size() != axes.size() || row.values[a] != vs[rest % vs.size()]) {
      throw std::runtime_error(variant + ": its values are not the axes' at its index");
    }
    rest /= vs.size();
  }
  row.exit_code = r.at("exit_code").get<int>();
  if (row.exit_code < 0 || row.exit_code > 255) {
    throw std::runtime_error(variant + ": exit code " + std::to_string(row.exit_code));
  }
  row.message = r.at("message").get<std::string>();
  row.metrics = r.at("metrics");
  if (!row.metrics.is_object() && !row.metrics.is_null()) {
    throw std::runtime_error(variant + ": metrics is no object");
  }
  for (const auto& [name, v] : row.metrics.items()) {
    if (!v.is_number() && !v.is_null() && !v.is_array()) {
      throw std::runtime_error(variant + ": metric '" + name + "' is no number (" +
                               std::string(v.type_name()) + ")");
    }
  }
  return row;
}

}  // namespace

SweepTable MergeSweepParts(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("part-", 0) == 0 && e.path().extension() == ".json") files.push_back(e.path().string());
  }
  if (ec) throw ScenarioError(dir + ": cannot read folder: " + ec.message());
  if (files.empty()) throw ScenarioError(dir + ": no part-K-of-N.json files to merge");
  std::sort(files.begin(), files.end());
  SweepTable t;
  std::string fingerprint;
  int n = 0;
  size_t total = 0;
  std::vector<std::string> shard_file;
  std::vector<bool> have;
  for (const std::string& f : files) {
    nlohmann::json doc;
    try {
      doc = nlohmann::json::parse(ReadInputFile(f, 1024 * kMiB, "sweep part"));
      if (doc.value("format", "") != kPartFormat) throw std::runtime_error("not a sweep part");
      const int k = doc.at("shard").at(0).get<int>(), nn = doc.at("shard").at(1).get<int>();
      if (nn < 1 || nn > kMaxShards) {
        throw std::runtime_error("shard count " + std::to_string(nn) + " out of 1.." + std::to_string(kMaxShards));
      }
      if (fingerprint.empty()) {
        fingerprint = doc.at("fingerprint").get<std::string>();
        t.fingerprint = fingerprint;
        n = nn;
        total = doc.at("total").get<size_t>();
        t.scenario = doc.at("scenario").get<std::string>();
        for (const auto& a : doc.at("axes")) {
          t.axes.push_back({a.at("key").get<std::string>(), a.at("values").get<std::vector<std::string>>()});
        }
        if (t.axes.empty() || total != SweepSize(t.axes)) {
          throw std::runtime_error("its total " + std::to_string(total) + " is not the product of its axes' lengths");
        }
        for (const auto& a : t.axes) {
          if (a.values.empty()) throw std::runtime_error("axis '" + a.key + "' has no values");
        }
        shard_file.assign(n + 1, "");
        have.assign(total, false);
        t.rows.resize(total);
      } else if (doc.at("fingerprint").get<std::string>() != fingerprint || nn != n) {
        throw std::runtime_error("belongs to a different sweep than " + files.front() +
                                 " (scenario, model, law library, axes, --set or N differ)");
      }
      // Every part says the same as the first of what the sweep was (a part edited by hand
      // or made by another ftlab is refused, not merged).
      std::vector<SweepAxis> axes;
      for (const auto& a : doc.at("axes")) {
        axes.push_back({a.at("key").get<std::string>(), a.at("values").get<std::vector<std::string>>()});
      }
      const bool same_axes = axes.size() == t.axes.size() &&
                             std::equal(axes.begin(), axes.end(), t.axes.begin(),
                                        [](const SweepAxis& x, const SweepAxis& y) {
                                          return x.key == y.key && x.values == y.values;
                                        });
      if (!same_axes || doc.at("total").get<size_t>() != total ||
          doc.at("scenario").get<std::string>() != t.scenario) {
        throw std::runtime_error("its axes, total or scenario differ from " + files.front() +
                                 "'s, though its fingerprint is the same (edited by hand?)");
      }
      if (k < 1 || k > n) throw std::runtime_error("shard " + std::to_string(k) + " out of 1.." + std::to_string(n));
      if (!shard_file[k].empty()) throw std::runtime_error("shard " + std::to_string(k) + " also in " + shard_file[k]);
      shard_file[k] = f;
      for (const auto& r : doc.at("rows")) {
        const size_t i = r.at("index").get<size_t>();
        if (i >= total || have[i]) throw std::runtime_error("variant " + std::to_string(i) + " out of range or doubled");
        have[i] = true;
        t.rows[i] = ReadPartRow(r, t.axes, i, k, n);
      }
    } catch (const std::exception& e) {
      throw ScenarioError(f + ": " + e.what());
    }
  }
  for (int k = 1; k <= n; ++k) {
    if (shard_file[k].empty()) {
      throw ScenarioError(dir + ": shard " + std::to_string(k) + " of " + std::to_string(n) +
                          " is missing (" + SweepPartName({k, n}) + ")");
    }
  }
  for (size_t i = 0; i < total; ++i) {
    if (!have[i]) throw ScenarioError(dir + ": variant " + std::to_string(i) + " is in no part");
  }
  return t;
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
  out << ",message\n";
  for (const SweepRow& r : rows) {
    for (const auto& v : r.values) out << quote(v) << ",";
    out << r.exit_code;
    for (const auto& n : names) {
      out << ",";
      const auto it = r.metrics.find(n);
      if (it != r.metrics.end() && it->is_number()) out << it->get<double>();
    }
    out << "," << quote(r.message) << "\n";
  }
  return out.str();
}

}  // namespace ftlab
