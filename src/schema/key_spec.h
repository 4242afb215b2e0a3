// Declared keys of ftlab's input files: every section of a scenario or a study names its keys
// once, with type, unit and meaning. The readers (MapReader) look a map's section up by its path,
// refuse to read a key it does not declare, and name all of its keys in an "unknown key" message;
// the reference in docs/ is generated from the same declarations.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace ftlab {

/// What a key holds, as the reader takes it.
enum class KeyType {
  kNumber,   ///< a finite number in a range
  kInteger,  ///< a whole number in a range
  kBool,     ///< true or false
  kString,   ///< a string, possibly one of a set of choices
  kNumbers,  ///< a list of numbers (or, where said, one number for all)
  kStrings,  ///< a list of names
  kMap,      ///< a map: its own section below
  kMaps,     ///< a list of maps: its own section below (path `key[]`)
  kAny,      ///< a YAML value of several shapes (the meaning says which)
};

/// "number", "list of numbers", ... (for the reference).
const char* KeyTypeName(KeyType type);

/// One key of a section.
struct KeySpec {
  std::string name;
  KeyType type = KeyType::kNumber;
  std::string unit;     ///< "s", "N", "rad", ...; "" for none
  std::string meaning;  ///< one or two sentences (Markdown)
  /// The key may be given in degrees as `name_deg` instead (then `unit` is rad), not both.
  bool degrees_twin = false;
  /// The default in words where the reader computes it from the document (a file's stem,
  /// another key); "" where the reader's own default is one value.
  std::string default_doc;

  /// This key with its computed default stated in words.
  KeySpec Default(std::string words) const {
    KeySpec k = *this;
    k.default_doc = std::move(words);
    return k;
  }
};

/// A key of `type` with its unit ("" for none) and meaning: no degrees twin, the reader's own
/// default.
KeySpec DeclareKey(std::string name, KeyType type, std::string unit, std::string meaning);

/// The keys of one map of a document.
struct SectionSpec {
  /// The map's path with list indices as `[]` and data keys as `*`: "" is the document,
  /// "phases[].lift_off", "expect.*".
  std::string path;
  /// "" or the value that selects these keys among others at the same path (a phase's
  /// controller, a direction's form: cone); a variant's keys are all of the map's keys then.
  std::string variant;
  std::string meaning;
  std::vector<KeySpec> keys;
  /// The keys are data, checked by the reader (metric names, a law's parameters, key paths).
  bool open = false;

  /// True if `key` is a key of this section (a degrees twin's `_deg` name too).
  bool Declares(const std::string& key) const;
  /// Every accepted name, in declaration order (`q` then `q_deg` for a twin).
  std::vector<std::string> Names() const;
};

/// Every section of one kind of document (a scenario, a study).
struct DocumentSchema {
  std::string name;  ///< "scenario", "study"
  std::vector<SectionSpec> sections;

  /// The section at `path` for `variant`, else the one without a variant; null if none.
  const SectionSpec* Find(const std::string& path, const std::string& variant) const;
};

/// The path of a child map: `parent` + "." + key, with a list's entries as `[]` and an open
/// section's keys as `*`.
std::string ChildSectionPath(const SectionSpec* parent, const std::string& parent_path,
                             const std::string& key);

/// What the readers took while reading, per "section path|variant|key": the default they
/// applied ("required" if none) and what they expected (a range, the choices). Filled only
/// while a KeyCapture is installed; the reference generator installs one.
struct CapturedKey {
  std::string default_text;
  std::string expected;
};
using KeyCapture = std::map<std::string, CapturedKey>;

/// Installs `capture` for this thread's readers (nullptr: none, the default).
void SetKeyCapture(KeyCapture* capture);
KeyCapture* CurrentKeyCapture();

/// The capture's key of (section, key).
std::string CaptureKey(const SectionSpec& section, const std::string& key);

}  // namespace ftlab
