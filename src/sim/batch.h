// Batches of runs: regression checks of scenarios against their bounds, and parameter sweeps.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "common/progress.h"
#include "sim/runner.h"

namespace ftlab {

/// One scenario's outcome in `ftlab check`.
struct CheckOutcome {
  std::string file;
  int exit_code = 0;           ///< 0 pass, 1 bound failed, 2 bad input, 3 diverged
  std::string message;         ///< bad input, divergence, or failures that are no bound
  std::vector<CheckResult> checks;
  std::string scenario;        ///< its name ("" if it did not load)
  nlohmann::json metrics;      ///< the run's metrics (null if it did not run)
};

/// A run's result as JSON (doubles round-trip exactly) with an exit code and a message, as a
/// run in a child process sends it to its parent; RunResultFromJson fills *r (if the document
/// has a result) and *message and returns the exit code. Throws nlohmann::json's errors.
nlohmann::json RunResultJson(int code, const std::string& message, const RunResult& r);
int RunResultFromJson(const nlohmann::json& j, RunResult* r, std::string* message);

/// Everything a child process writes into pipe end `fd` until it closes it; `on_idle` runs after
/// each 100 ms without data (or an interrupted wait) and stops the reading by returning false.
std::string ReadFromChild(int fd, const std::function<bool()>& on_idle);

/// The law library a phase of `s` loads ("" if none): code ftlab does not own, run in a process
/// of its own by RunVariant and `ftlab run`.
std::string LawLibraryOf(const Scenario& s);

/// Loads, prepares and runs one scenario variant without writing outputs. Returns its exit code;
/// bad input (2) and divergence (3) come with their message.
int RunVariant(const std::string& file, const std::vector<std::string>& sets, RunResult* out,
               std::string* message);

/// Scenario files named by `paths` (files, or folders whose *.yaml are taken, sorted); empty =
/// the folder `default_dir`.
std::vector<std::string> CollectScenarios(const std::vector<std::string>& paths,
                                          const std::string& default_dir);

/// Runs each scenario without writing outputs and checks its expect: bounds, on `jobs` threads
/// (each run owns its model copy and mjData); results are in input order, as with jobs = 1.
std::vector<CheckOutcome> RunChecks(const std::vector<std::string>& files,
                                    const std::vector<std::string>& sets, int jobs = 1,
                                    Progress* progress = nullptr);

/// "key=a,b,c" -> key and values (each a YAML scalar or flow list, split on top-level commas).
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
};
/// An axis from `--vary KEY.PATH=V1,V2,...` (commas inside [] and {} belong to a value).
/// Throws ScenarioError.
SweepAxis ParseSweepAxis(const std::string& spec);
/// An axis from its key and values as given (ftlab.sweep's vary={key: [values]}): no text is
/// split. Throws ScenarioError for an empty key, no values or an empty value.
SweepAxis MakeSweepAxis(const std::string& key, const std::vector<std::string>& values);

/// The overrides ("key=value") one value of an axis sets. An axis whose key is "k1+k2+..." pairs
/// keys: each of its values is a list [v1, v2, ...] with one value per key (e.g. a contact time
/// constant with the approach speed its rule gives). Throws ScenarioError naming the axis for a
/// value that is no list of that length.
std::vector<std::string> AxisAssignments(const std::string& key, const std::string& value);

struct SweepRow {
  size_t index = 0;                 ///< position in the full product (first axis fastest)
  std::vector<std::string> values;  ///< one per axis
  int exit_code = 0;
  std::string message;
  nlohmann::json metrics;
};

/// Shard K of N (1 <= K <= N) of a sweep: the variants with index % N == K - 1. Disjoint, together
/// complete, and balanced in length when an axis is sorted.
struct Shard {
  int k = 1, n = 1;
};
constexpr int kMaxShards = 100000;  ///< the most slices a sweep is cut into
Shard ParseShard(const std::string& spec);  ///< "K/N"; throws ScenarioError
/// "" if 1 <= K <= N <= kMaxShards, else the one line saying what is expected.
std::string ShardProblem(const Shard& shard);
/// How many of `total` variants (indices 0 .. total - 1) shard K of N runs.
long ShardSize(size_t total, const Shard& shard);

/// The number of variants (product of the axes' lengths).
size_t SweepSize(const std::vector<SweepAxis>& axes);

/// Runs the shard's variants of the Cartesian product of the axes' values (each a --set override
/// on top of `sets`), on `jobs` threads; rows in the product's order whatever the thread count.
std::vector<SweepRow> RunSweep(const std::string& file, const std::vector<SweepAxis>& axes,
                               const std::vector<std::string>& sets, int jobs = 1,
                               const Shard& shard = {}, Progress* progress = nullptr);

/// One shard's results as a self-describing JSON document ("part-K-of-N.json"): the sweep's
/// fingerprint (scenario file bytes, axes, --set overrides), the shard, and its rows with their
/// full metrics (doubles round-trip exactly).
std::string SweepPartJson(const std::string& file, const std::vector<SweepAxis>& axes,
                          const std::vector<std::string>& sets, const Shard& shard,
                          const std::vector<SweepRow>& rows);
/// FNV-1a over the scenario file's bytes, the axes and the overrides: parts of one sweep agree.
std::string SweepFingerprint(const std::string& file, const std::vector<SweepAxis>& axes,
                             const std::vector<std::string>& sets);
/// File name of a part: "part-K-of-N.json".
std::string SweepPartName(const Shard& shard);

struct SweepTable {
  std::vector<SweepAxis> axes;
  std::vector<SweepRow> rows;  ///< the whole product, in order
  std::string scenario;
  std::string fingerprint;  ///< SweepFingerprint of the parts
};
/// Joins the part-*-of-*.json files in `dir`. Throws ScenarioError naming the file when parts
/// belong to different sweeps, one of N is missing or doubled, or a variant is missing.
SweepTable MergeSweepParts(const std::string& dir);

/// Runs task(i) for i in [0, n) on `jobs` threads (<= 1: in this thread); ticks `progress` after
/// each task.
void ParallelFor(size_t n, int jobs, const std::function<void(size_t)>& task,
                 Progress* progress = nullptr);

/// The sweep as CSV: axis keys, exit_code, every scalar metric (empty cell for null), then the
/// run's message (why it failed or diverged; empty for a pass).
std::string SweepCsv(const std::vector<SweepAxis>& axes, const std::vector<SweepRow>& rows);

}  // namespace ftlab
