#include "metrics/baseline.h"

#include <cmath>
#include <cstdio>

namespace ftlab {
namespace {

void Flatten(const std::string& prefix, const nlohmann::json& j, nlohmann::json* out) {
  if (j.is_number() || j.is_null()) {
    (*out)[prefix] = j;
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i) Flatten(prefix + "." + std::to_string(i), j[i], out);
  } else if (j.is_object()) {
    for (const auto& [k, v] : j.items()) Flatten(prefix.empty() ? k : prefix + "." + k, v, out);
  }
}

std::string Text(const nlohmann::json& v) {
  if (v.is_null()) return "null";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v.get<double>());
  return buf;
}

}  // namespace

nlohmann::json FlattenMetrics(const nlohmann::json& metrics) {
  nlohmann::json out = nlohmann::json::object();
  Flatten("", metrics, &out);
  return out;
}

std::vector<BaselineDiff> CompareWithBaseline(const nlohmann::json& baseline,
                                              const nlohmann::json& metrics) {
  std::vector<BaselineDiff> diffs;
  const nlohmann::json now = FlattenMetrics(metrics);
  const nlohmann::json& base = baseline.at("metrics");
  for (const auto& [key, entry] : base.items()) {
    const nlohmann::json& b = entry.at("value");
    const auto it = now.find(key);
    if (it == now.end()) {
      diffs.push_back({key, Text(b), "missing", "missing"});
      continue;
    }
    const nlohmann::json& n = *it;
    if (b.is_null() || n.is_null()) {
      if (b.is_null() != n.is_null()) diffs.push_back({key, Text(b), Text(n), Text(b) + " -> " + Text(n)});
      continue;
    }
    const double bv = b.get<double>(), nv = n.get<double>();
    const double rel = entry.value("rel", kBaselineRel), abs = entry.value("abs", kBaselineAbs);
    if (!(std::abs(nv - bv) <= abs + rel * std::abs(bv))) {
      char change[48];
      if (bv != 0.0) {
        std::snprintf(change, sizeof(change), "%+.3g%%", 100.0 * (nv - bv) / std::abs(bv));
      } else {
        std::snprintf(change, sizeof(change), "%+.3g", nv - bv);
      }
      diffs.push_back({key, Text(b), Text(n), change});
    }
  }
  for (const auto& [key, n] : now.items()) {
    if (!base.contains(key)) diffs.push_back({key, "missing", Text(n), "new"});
  }
  return diffs;
}

std::string CheckBaseline(const nlohmann::json& doc, const std::string& scenario) {
  if (!doc.is_object() || doc.value("format", std::string()) != "ftlab-baseline/1") {
    return "not an ftlab baseline (expected \"format\": \"ftlab-baseline/1\")";
  }
  if (!doc.contains("scenario") || !doc["scenario"].is_string() || doc["scenario"] != scenario) {
    return "is the baseline of scenario " + (doc.contains("scenario") ? doc["scenario"].dump() : std::string("(none)")) +
           ", not of '" + scenario + "'";
  }
  if (!doc.contains("metrics") || !doc["metrics"].is_object()) return "has no metrics object";
  for (const auto& [key, e] : doc["metrics"].items()) {
    if (!e.is_object() || !e.contains("value") || !(e["value"].is_number() || e["value"].is_null())) {
      return "metrics." + key + ": expected {value: number or null, rel, abs}";
    }
    for (const char* t : {"rel", "abs"}) {
      if (e.contains(t) && !(e[t].is_number() && std::isfinite(e[t].get<double>()) && e[t].get<double>() >= 0)) {
        return "metrics." + key + "." + t + ": expected a finite number >= 0";
      }
    }
  }
  return "";
}

nlohmann::json MakeBaseline(const std::string& scenario, const std::string& file,
                            const nlohmann::json& metrics, const nlohmann::json& previous) {
  nlohmann::json doc;
  doc["format"] = "ftlab-baseline/1";
  doc["scenario"] = scenario;
  doc["file"] = file;
  doc["tolerance"] = "each metric passes while |now - value| <= abs + rel * |value|; edit "
                     "rel/abs per metric, keep them with ftlab check --update-baseline";
  nlohmann::json m = nlohmann::json::object();
  const nlohmann::json flat = FlattenMetrics(metrics);  // (items() of a temporary would dangle)
  for (const auto& [key, v] : flat.items()) {
    double rel = kBaselineRel, abs = kBaselineAbs;
    if (previous.is_object() && previous.contains("metrics") && previous["metrics"].contains(key)) {
      rel = previous["metrics"][key].value("rel", rel);
      abs = previous["metrics"][key].value("abs", abs);
    }
    m[key] = {{"value", v}, {"rel", rel}, {"abs", abs}};
  }
  doc["metrics"] = m;
  return doc;
}

}  // namespace ftlab
