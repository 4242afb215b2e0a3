// Strict, schema-by-code reading of YAML maps: unknown keys, duplicate keys, wrong types and
// out-of-range values are errors naming file:line:column, the key path and what was expected.
#pragma once

#include "common/errors.h"
#include "schema/key_spec.h"
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ftlab {

/// A number for a message: up to 12 significant digits, no trailing zeros.
std::string FormatNumber(double x);

/// Bad scenario input. what() = "LOCATION: KEY.PATH: message". Maps to exit code 2.
class ScenarioError : public InputError {
 public:
  using InputError::InputError;
};

/// Closed or open numeric interval with a description for messages.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool integer = false;  ///< value must be a whole number

  bool Contains(double x) const;
  std::string Describe() const;  ///< e.g. "a number > 0"

  static Range Any() { return {}; }
  static Range Positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range NonNegative() { return {0.0, std::numeric_limits<double>::infinity()}; }
  static Range Closed(double lo, double hi) { return {lo, hi}; }
  static Range Count(double lo, double hi) { return {lo, hi, false, false, true}; }
};

/// Shared by every reader of one document: file name and which key paths came from --set.
struct ReadContext {
  std::string file;
  std::map<std::string, std::string> overrides;  ///< key path -> "key.path=value" as given
  /// The document's declared sections (null: any key the reader reads, as in tests of MapReader).
  const DocumentSchema* schema = nullptr;
  std::string Locate(const std::string& path, const YAML::Mark& mark) const;
};

/// Reads one YAML map. Every accessor marks its key as used and copies the value it returns
/// (given or default) into `resolved`, so the resolved scenario states every value explicitly.
/// Call Done() after reading all keys: any key left unused is an error with the nearest valid key.
/// With a schema in the context, each map is a declared section (key_spec.h): reading a key the
/// section does not declare is a program error (std::logic_error), and Done() names all of the
/// section's keys.
class MapReader {
 public:
  /// The reader of a document's top-level map (section "").
  MapReader(std::shared_ptr<const ReadContext> ctx, const YAML::Node& node, std::string path,
            YAML::Node resolved);

  /// Selects the keys of `variant` at this map's path (e.g. a phase's controller); the maps
  /// read from it below inherit the variant.
  void SetVariant(const std::string& variant);
  /// The declared section of this map (null without a schema).
  const SectionSpec* section() const { return section_; }

  bool Has(const std::string& key) const;
  /// True if `key` is present and holds a map (for keys that take a list or a map).
  bool IsMap(const std::string& key) const { return Get(key).IsMap(); }
  double Number(const std::string& key, std::optional<double> def, const Range& range);
  int Integer(const std::string& key, std::optional<int> def, const Range& range);
  bool Bool(const std::string& key, std::optional<bool> def);
  std::string String(const std::string& key, std::optional<std::string> def,
                     const std::vector<std::string>& choices = {});
  /// A list of exactly `size` numbers (any size if size < 0), each in range.
  Eigen::VectorXd Vector(const std::string& key, int size, std::optional<Eigen::VectorXd> def,
                         const Range& range);
  std::vector<std::string> StringList(const std::string& key,
                                      std::optional<std::vector<std::string>> def);
  /// A required (or, with optional_map, possibly absent = empty) nested map.
  MapReader Map(const std::string& key, bool optional_map = false);
  /// A list of maps (absent = empty unless required).
  std::vector<MapReader> MapList(const std::string& key, bool required);
  /// The raw value of `key` (undefined if absent) for data of any shape (a study's `set:` values
  /// and axis values), marked used and copied as given into the resolved map.
  YAML::Node Raw(const std::string& key);
  /// Keys of this map in document order (for maps whose keys are data, e.g. `expect:`).
  std::vector<std::string> Keys() const;

  /// Errors on the first unused key, suggesting the nearest of the used/known keys.
  void Done(const std::vector<std::string>& also_valid = {});
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  /// Fails at the place of `at` (e.g. an element of key's list), naming key's path.
  [[noreturn]] void FailAt(const std::string& key, const YAML::Node& at,
                           const std::string& message) const;

  const std::string& path() const { return path_; }
  std::string KeyPath(const std::string& key) const;
  /// "file:line:col" (or "--set ...") of this map, for messages raised later.
  std::string Here() const { return ctx_->Locate(path_, node_.Mark()); }
  /// "file:line:col" (or "--set ...") of `key`'s value, for messages raised later.
  std::string Where(const std::string& key) const;
  const ReadContext& context() const { return *ctx_; }

 private:
  MapReader(std::shared_ptr<const ReadContext> ctx, const YAML::Node& node, std::string path,
            YAML::Node resolved, std::string section_path, std::string variant);
  void FindSection();
  // Refuses a key the section does not declare but nearly matches one of (a misspelling).
  void RefuseMisspelt() const;
  // Marks `key` used, after checking the section declares it.
  void Use(const std::string& key);
  void CheckDeclared(const std::string& key) const;
  // Records what the reader applied for `key` while a KeyCapture is installed.
  void Capture(const std::string& key, const std::string& default_text,
               const std::string& expected) const;
  YAML::Node Get(const std::string& key) const;  // undefined node if absent
  [[noreturn]] void Missing(const std::string& key, const std::string& expected) const;
  double ToNumber(const std::string& key, const YAML::Node& v, const Range& range) const;

  std::shared_ptr<const ReadContext> ctx_;
  YAML::Node node_;
  std::string path_;
  YAML::Node resolved_;
  std::vector<std::string> used_;
  std::string section_path_;  // "phases[].gains"
  std::string variant_;
  const SectionSpec* section_ = nullptr;
};

/// Sets "a.b.0.c" = value (parsed as YAML, so "[1, 2]" is a list) in `root`, creating missing map
/// keys. Throws ScenarioError for a malformed assignment or an index past a list's end.
void ApplyOverride(YAML::Node root, const std::string& assignment, std::string* path_out);

/// A YAML value as the right-hand side of an override: a scalar as written, anything else in
/// flow style ("{form: cone, normal: [1, 0, 0]}").
std::string YamlFlowText(const YAML::Node& v);

/// The node at key path "a.b.0.c" in `root` (list indices as numbers), or an undefined node.
YAML::Node NodeAt(const YAML::Node& root, const std::string& path);

/// Index of the first byte of `text` that is not well-formed UTF-8 (overlong forms, surrogates
/// and code points beyond U+10FFFF included), or std::string::npos if it all is.
size_t FirstInvalidUtf8(const std::string& text);

/// Levenshtein edit distance (for "did you mean" suggestions).
size_t EditDistance(const std::string& a, const std::string& b);
/// The name `key` most likely misspells ("" if none is near enough): the one nearest by edit
/// distance, or a long name whose start it misspells.
std::string NearestKey(const std::string& key, const std::vector<std::string>& names);

}  // namespace ftlab
