// Regression against stored baselines: every metric of a run compared with the value a
// baseline file holds, within per-metric tolerances written in that file (pure JSON; no MuJoCo).
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace ftlab {

/// Default tolerance of a new baseline entry: |now - base| <= abs + rel * |base|.
constexpr double kBaselineRel = 1e-3;
constexpr double kBaselineAbs = 1e-9;

/// The metrics as flat "name" / "name.0.field" keys -> number or null (arrays and objects
/// flattened; strings and booleans left out).
nlohmann::json FlattenMetrics(const nlohmann::json& metrics);

/// One metric that moved beyond its tolerance, appeared or went missing.
struct BaselineDiff {
  std::string metric;
  std::string baseline, now;  ///< as printed ("null", "missing", a number)
  std::string change;         ///< "+12.3%", "null -> 0.1", "new", "missing"
};

/// Compares `metrics` (a run's metrics) with `baseline` (a baseline document:
/// {"scenario", "metrics": {key: {"value", "rel", "abs"}}}). Metrics the baseline does not know
/// are differences too ("new"): the baseline is updated with --update-baseline.
std::vector<BaselineDiff> CompareWithBaseline(const nlohmann::json& baseline,
                                              const nlohmann::json& metrics);

/// A baseline document for `metrics`, keeping the tolerances of `previous` (may be null) for the
/// metrics it has, the defaults for the others.
/// "" if `doc` is a well-formed baseline of `scenario` (format, scenario, every metric's value,
/// rel and abs), else what is wrong (one line, without the file's name).
std::string CheckBaseline(const nlohmann::json& doc, const std::string& scenario);

nlohmann::json MakeBaseline(const std::string& scenario, const std::string& file,
                            const nlohmann::json& metrics, const nlohmann::json& previous);

}  // namespace ftlab
