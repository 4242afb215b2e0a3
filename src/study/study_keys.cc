// The declared keys of a study file: a grid of variants of base scenarios, and the claims,
// comparisons and figures over their metrics.
#include "study/study_keys.h"

namespace ftlab {
namespace {

using T = KeyType;

KeySpec K(std::string name, T type, std::string meaning) {
  return DeclareKey(std::move(name), type, "", std::move(meaning));
}

SectionSpec Bounds(const std::string& at) {
  return {
      at,
      "",
      "a metric's bounds",
      {K("min", T::kNumber, "the metric is at least this").Default("none (give min, max or both)"),
       K("max", T::kNumber, "the metric is at most this").Default("none (give min, max or both)")}};
}

KeySpec Kind() {
  return K("kind", T::kString, "`polar` (radius, angle), `map` (x, y) or `lines` (x)");
}

// A figure of `kind` with its axes' keys.
SectionSpec Figure(const std::string& kind, const std::string& meaning,
                   const std::vector<KeySpec>& axes) {
  SectionSpec f{"operations[].figures[]", kind, meaning, {Kind()}};
  f.keys.insert(f.keys.end(), axes.begin(), axes.end());
  for (KeySpec k : {K("by", T::kString, "an axis: one column of panels, or one line, per value")
                        .Default("none: one panel"),
                    K("metrics", T::kStrings, "the metrics, one row each"),
                    K("where", T::kMap, "fixes every other axis with more than one value"),
                    K("title", T::kString, "the figure's title")}) {
    f.keys.push_back(std::move(k));
  }
  return f;
}

}  // namespace

const DocumentSchema& StudySchema() {
  static const DocumentSchema kSchema = [] {
    DocumentSchema d;
    d.name = "study";
    d.sections = {
        {"",
         "",
         "a study file",
         {K("name", T::kString, "the output folder `runs/<name>_study/`")
              .Default("the file's stem"),
          K("description", T::kString, "the report's first paragraph"),
          K("operations", T::kMaps, "the base scenarios and their grids of variants"),
          K("claims", T::kMaps, "conclusions checked over the variants"),
          K("comparisons", T::kMaps, "min / median / max of metrics per value of an axis")}},
        {"operations[]",
         "",
         "an operation: a base scenario and the grid of its variants",
         {K("name", T::kString,
            "letters, digits, `_`, `-`: names the figures and the parts' folder"),
          K("scenario", T::kString, "the base scenario (relative to the study's folder)"),
          K("set", T::kMap, "`{key.path: value}`: overrides of every variant, as `--set`"),
          K("axes", T::kMaps, "the grid is their Cartesian product (first axis fastest)"),
          K("figures", T::kMaps, "figures of the operation's metrics")}},
        {"operations[].set", "", "scenario key paths and their values", {}, true},
        {"operations[].axes[]",
         "",
         "one axis of the grid",
         {K("key", T::kString, "a scenario key path (e.g. `phases.0.feedback`)"),
          K("keys", T::kStrings, "instead of `key`: two or more keys set together"),
          K("values", T::kAny,
            "a list of YAML values (with `keys`, lists of one value per key), or `{from, to, "
            "step}`")
              .Default("required"),
          K("label", T::kString, "the axis's label in figures").Default("the key")}},
        {"operations[].axes[].values",
         "",
         "evenly spaced numbers",
         {K("from", T::kNumber, "the first value"), K("to", T::kNumber, "the last value (at most)"),
          K("step", T::kNumber, "the spacing (at most 1000 values)")}},
        {"operations[].figures[]", "", "a figure", {Kind()}},
        Figure("polar", "a polar figure: a metric over two axes",
               {K("radius", T::kString, "the radial axis"),
                K("angle", T::kString, "the angular axis (degrees)")}),
        Figure("map", "a colour map: a metric over two numeric axes",
               {K("x", T::kString, "the x axis"), K("y", T::kString, "the y axis")}),
        Figure("lines", "lines: each metric over x, one line per value of `by`",
               {K("x", T::kString, "the x axis (logarithmic when it spans 20× or more)")}),
        {"operations[].figures[].where", "", "`{axis key: value or [values]}`", {}, true},
        {"claims[]",
         "",
         "a claim: every selected variant meets every goal",
         {K("statement", T::kString, "the claim in words"),
          K("operation", T::kString, "the operation it is about"),
          K("where", T::kMap, "`{axis key: value or [values]}`: the variants it is about"),
          K("goals", T::kMap, "`{metric: {min, max}}`, as a scenario's `expect:`"),
          K("why", T::kString, "the measured explanation of the verdict")}},
        {"claims[].where", "", "`{axis key: value or [values]}`", {}, true},
        {"claims[].goals", "", "`{metric: {min, max}}`", {}, true},
        Bounds("claims[].goals.*"),
        {"comparisons[]",
         "",
         "a comparison",
         {K("operation", T::kString, "the operation"),
          K("by", T::kString, "the axis whose values are compared"),
          K("metrics", T::kStrings, "the metrics compared")}},
    };
    return d;
  }();
  return kSchema;
}

}  // namespace ftlab
