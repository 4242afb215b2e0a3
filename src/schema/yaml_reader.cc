#include "schema/yaml_reader.h"

#include <cstdio>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

namespace ftlab {
namespace {

std::string Quote(const YAML::Node& v) {
  if (!v.IsDefined() || v.IsNull()) return "nothing";
  if (v.IsScalar()) return "\"" + v.Scalar() + "\"";
  if (v.IsSequence()) return "a list of " + std::to_string(v.size());
  return "a map";
}

}  // namespace

std::string FormatNumber(double x) {
  std::ostringstream s;
  s.precision(12);
  s << x;
  return s.str();
}

namespace {

// x as the shortest text that reads back as the same double (yaml-cpp writes 17 significant
// digits: 0.99 becomes 0.98999999999999999 in the resolved scenario). An exponent gets a
// mantissa with a point (5.0e-04, not 5e-04), which YAML 1.1 readers such as PyYAML need to
// read a float rather than a string.
YAML::Node ShortestNumber(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, r.ptr);
  const size_t e = s.find('e');
  if (e != std::string::npos && s.find('.') == std::string::npos) s.insert(e, ".0");
  return YAML::Node(s);
}

}  // namespace

bool Range::Contains(double x) const {
  if (!std::isfinite(x)) return false;
  if (integer && x != std::floor(x)) return false;
  if (lo_open ? !(x > lo) : !(x >= lo)) return false;
  if (hi_open ? !(x < hi) : !(x <= hi)) return false;
  return true;
}

std::string Range::Describe() const {
  std::string what = integer ? "a whole number" : "a finite number";
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return what + " in " + (lo_open ? "(" : "[") + FormatNumber(lo) + ", " + FormatNumber(hi) +
           (hi_open ? ")" : "]");
  }
  if (has_lo) return what + (lo_open ? " > " : " >= ") + FormatNumber(lo);
  if (has_hi) return what + (hi_open ? " < " : " <= ") + FormatNumber(hi);
  return what;
}

std::string ReadContext::Locate(const std::string& path, const YAML::Mark& mark) const {
  // A value given (or replaced, with everything below it) on the command line.
  for (const auto& [key, assignment] : overrides) {
    const bool inside = path == key || path.rfind(key + ".", 0) == 0;
    const bool holds = key.rfind(path + ".", 0) == 0 && mark.is_null();  // a map --set created
    if (inside || holds) return "--set " + assignment;
  }
  if (mark.is_null()) return file;
  return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1] ? 1 : 0)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string NearestKey(const std::string& key, const std::vector<std::string>& names) {
  // A misspelling: within a third of the key's length (at least 3 edits apart is no typo) of a
  // whole name, or, for a key of 4 or more characters, within a quarter of it of a name's start
  // (a misspelt or cut-off long name: "mass_errr" for "mass_error_pct").
  std::string hint;
  size_t best = std::max<size_t>(3, key.size() / 3 + 1);
  for (const std::string& c : names) {
    const size_t dist = EditDistance(key, c);
    if (dist < best) best = dist, hint = c;
  }
  if (!hint.empty() || key.size() < 4) return hint;
  best = key.size() / 4 + 1;
  for (const std::string& c : names) {
    if (c.size() <= key.size()) continue;
    const size_t dist = EditDistance(key, c.substr(0, key.size()));
    if (dist < best) best = dist, hint = c;
  }
  return hint;
}

MapReader::MapReader(std::shared_ptr<const ReadContext> ctx, const YAML::Node& node,
                     std::string path, YAML::Node resolved)
    : MapReader(std::move(ctx), node, std::move(path), resolved, "", "") {}

MapReader::MapReader(std::shared_ptr<const ReadContext> ctx, const YAML::Node& node,
                     std::string path, YAML::Node resolved, std::string section_path,
                     std::string variant)
    : ctx_(std::move(ctx)),
      node_(node),
      path_(std::move(path)),
      resolved_(resolved),
      section_path_(std::move(section_path)),
      variant_(std::move(variant)) {
  FindSection();
  if (!node_.IsDefined() || node_.IsNull()) {
    node_ = YAML::Node(YAML::NodeType::Map);
    return;
  }
  if (!node_.IsMap()) {
    throw ScenarioError(ctx_->Locate(path_, node_.Mark()) + ": " +
                        (path_.empty() ? "(document)" : path_) + ": expected a map of keys, got " +
                        Quote(node_));
  }
  std::vector<std::string> seen;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      throw ScenarioError(ctx_->Locate(path_, kv.first.Mark()) + ": " + path_ +
                          ": keys must be plain names");
    }
    const std::string& k = kv.first.Scalar();
    if (std::find(seen.begin(), seen.end(), k) != seen.end()) {
      throw ScenarioError(ctx_->Locate(KeyPath(k), kv.first.Mark()) + ": " + KeyPath(k) +
                          ": duplicate key");
    }
    seen.push_back(k);
  }
  // A misspelt key is named before the readers' branches could take its absence for a choice
  // (a misspelt `library:` for a host law, `pose:` for `q:`); in a map whose keys depend on a
  // variant (a phase's controller), once the variant is chosen.
  const bool has_variants =
      section_ && std::any_of(ctx_->schema->sections.begin(), ctx_->schema->sections.end(),
                              [&](const SectionSpec& s) {
                                return s.path == section_->path && !s.variant.empty();
                              });
  if (!has_variants) RefuseMisspelt();
}

void MapReader::FindSection() {
  if (!ctx_->schema) return;
  section_ = ctx_->schema->Find(section_path_, variant_);
  if (!section_) {
    throw std::logic_error("ftlab: the " + ctx_->schema->name + " reader reads '" + path_ +
                           "', a map of no declared section '" + section_path_ + "'");
  }
}

void MapReader::SetVariant(const std::string& variant) {
  variant_ = variant;
  FindSection();
  RefuseMisspelt();
}

void MapReader::RefuseMisspelt() const {
  if (!section_ || section_->open) return;
  const std::vector<std::string> names = section_->Names();
  // The keys of the other variants at this path are no misspellings (Done() refuses them).
  std::vector<std::string> others;
  for (const SectionSpec& s : ctx_->schema->sections) {
    if (&s == section_ || s.path != section_->path) continue;
    for (const std::string& n : s.Names()) others.push_back(n);
  }
  for (const auto& kv : node_) {
    const std::string& k = kv.first.Scalar();
    if (std::find(names.begin(), names.end(), k) != names.end() ||
        std::find(others.begin(), others.end(), k) != others.end()) {
      continue;
    }
    std::string list;
    for (const auto& c : names) list += (list.empty() ? "" : ", ") + c;
    const std::string hint = NearestKey(k, names);
    if (hint.empty()) continue;  // no key's misspelling: Done() refuses it
    throw ScenarioError(ctx_->Locate(KeyPath(k), kv.first.Mark()) + ": " + KeyPath(k) +
                        ": unknown key; did you mean '" + hint + "'? (valid keys: " + list + ")");
  }
}

void MapReader::CheckDeclared(const std::string& key) const {
  if (!section_ || section_->open || section_->Declares(key)) return;
  throw std::logic_error("ftlab: the " + ctx_->schema->name + " reader reads '" + KeyPath(key) +
                         "', a key section '" + section_path_ + "' does not declare");
}

void MapReader::Use(const std::string& key) {
  CheckDeclared(key);
  used_.push_back(key);
}

void MapReader::Capture(const std::string& key, const std::string& default_text,
                        const std::string& expected) const {
  KeyCapture* capture = CurrentKeyCapture();
  if (!capture || !section_) return;
  const std::string id = CaptureKey(*section_, section_->open ? "*" : key);
  auto [it, fresh] = capture->emplace(id, CapturedKey{default_text, expected});
  if (fresh) return;
  CapturedKey& c = it->second;
  if (c.expected.empty()) c.expected = expected;
  // What the readers show of a key, weakest first: nothing (Raw: any shape), "required" (read
  // without a default), "none" (a key a reader asked for with Has() in a document without it:
  // optional), a default value.
  auto rank = [](const std::string& d) {
    return d.empty() ? 0 : d == "required" ? 1 : d == "none" ? 2 : 3;
  };
  if (rank(default_text) > rank(c.default_text)) {
    c.default_text = default_text;
  } else if (rank(default_text) == 3 && c.default_text != default_text) {
    // A default that depends on the document (a file's stem, another key) is not one value.
    c.default_text = "(varies)";
  }
}

std::string MapReader::KeyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

std::string MapReader::Where(const std::string& key) const {
  const YAML::Node v = Get(key);
  return ctx_->Locate(KeyPath(key), v.IsDefined() ? v.Mark() : node_.Mark());
}

YAML::Node MapReader::Get(const std::string& key) const {
  for (const auto& kv : node_) {
    if (kv.first.Scalar() == key) return kv.second;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

std::string YamlFlowText(const YAML::Node& v) {
  if (v.IsScalar()) return v.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << v;
  return e.c_str();
}

YAML::Node MapReader::Raw(const std::string& key) {
  Use(key);
  Capture(key, "", "");
  const YAML::Node v = Get(key);
  if (v.IsDefined()) resolved_[key] = YAML::Clone(v);
  return v;
}

bool MapReader::Has(const std::string& key) const {
  CheckDeclared(key);
  const YAML::Node v = Get(key);
  const bool has = v.IsDefined() && !v.IsNull();
  if (!has) Capture(key, "none", "");  // asked for and absent: an optional key
  return has;
}

void MapReader::FailAt(const std::string& key, const YAML::Node& at,
                       const std::string& message) const {
  const YAML::Mark mark = at.IsDefined() ? at.Mark() : node_.Mark();
  throw ScenarioError(ctx_->Locate(KeyPath(key), mark) + ": " + KeyPath(key) + ": " + message);
}

void MapReader::Missing(const std::string& key, const std::string& expected) const {
  // A misspelt key is the likeliest cause: name it rather than the key it stands for.
  for (const auto& kv : node_) {
    const std::string& k = kv.first.Scalar();
    if (k == key || Get(key).IsDefined()) continue;
    if (section_ && !section_->open && section_->Declares(k)) continue;  // a key of its own
    if (EditDistance(k, key) <= 2) {
      std::string list;
      for (const std::string& n : section_ && !section_->open ? section_->Names() : used_) {
        list += (list.empty() ? "" : ", ") + n;
      }
      throw ScenarioError(ctx_->Locate(KeyPath(k), kv.first.Mark()) + ": " + KeyPath(k) +
                          ": unknown key; did you mean '" + key + "'? (valid keys: " + list + ")");
    }
  }
  FailAt(key, Get(key), "missing; expected " + expected);
}

void MapReader::Fail(const std::string& key, const std::string& message) const {
  FailAt(key, Get(key), message);
}

double MapReader::ToNumber(const std::string& key, const YAML::Node& v, const Range& range) const {
  double x = 0.0;
  bool ok = v.IsScalar();
  if (ok) {
    // yaml-cpp accepts ".nan"/".inf"; both are then refused by the range check below.
    try {
      x = v.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok || !range.Contains(x)) {
    FailAt(key, v, "expected " + range.Describe() + ", got " + Quote(v));
  }
  return x;
}

double MapReader::Number(const std::string& key, std::optional<double> def, const Range& range) {
  Use(key);
  Capture(key, def ? FormatNumber(*def) : "required", range.Describe());
  const YAML::Node v = Get(key);
  double x;
  if (!v.IsDefined() || v.IsNull()) {
    if (!def) Missing(key, range.Describe());
    x = *def;
  } else {
    x = ToNumber(key, v, range);
  }
  resolved_[key] = ShortestNumber(x);
  return x;
}

int MapReader::Integer(const std::string& key, std::optional<int> def, const Range& range) {
  Range r = range;
  r.integer = true;
  return static_cast<int>(Number(key, def ? std::optional<double>(*def) : std::nullopt, r));
}

bool MapReader::Bool(const std::string& key, std::optional<bool> def) {
  Use(key);
  Capture(key, def ? (*def ? "true" : "false") : "required", "true or false");
  const YAML::Node v = Get(key);
  bool b;
  if (!v.IsDefined() || v.IsNull()) {
    if (!def) Missing(key, "true or false");
    b = *def;
  } else {
    if (!v.IsScalar()) FailAt(key, v, "expected true or false, got " + Quote(v));
    try {
      b = v.as<bool>();
    } catch (const YAML::Exception&) {
      FailAt(key, v, "expected true or false, got " + Quote(v));
    }
  }
  resolved_[key] = b;
  return b;
}

std::string MapReader::String(const std::string& key, std::optional<std::string> def,
                              const std::vector<std::string>& choices) {
  Use(key);
  const YAML::Node v = Get(key);
  std::string expected = "a string";
  if (!choices.empty()) {
    expected = "one of";
    for (const auto& c : choices) expected += " '" + c + "'";
  }
  Capture(key, def ? "\"" + *def + "\"" : "required", expected);
  std::string s;
  if (!v.IsDefined() || v.IsNull()) {
    if (!def) Missing(key, expected);
    s = *def;
  } else {
    if (!v.IsScalar()) FailAt(key, v, "expected " + expected + ", got " + Quote(v));
    s = v.Scalar();
    if (!choices.empty() && std::find(choices.begin(), choices.end(), s) == choices.end()) {
      std::string hint;
      size_t best = 3;
      for (const auto& c : choices) {
        if (EditDistance(s, c) < best) best = EditDistance(s, c), hint = c;
      }
      FailAt(key, v, "expected " + expected + ", got " + Quote(v) +
                         (hint.empty() ? "" : "; did you mean '" + hint + "'?"));
    }
  }
  resolved_[key] = s;
  return s;
}

Eigen::VectorXd MapReader::Vector(const std::string& key, int size,
                                  std::optional<Eigen::VectorXd> def, const Range& range) {
  Use(key);
  const YAML::Node v = Get(key);
  const std::string expected =
      (size >= 0 ? "a list of " + std::to_string(size) : std::string("a list of")) +
      " numbers, each " + range.Describe();
  if (CurrentKeyCapture()) {
    std::string d = def ? "[" : "required";
    for (Eigen::Index i = 0; def && i < def->size(); ++i) {
      d += (i ? ", " : "") + FormatNumber((*def)[i]);
    }
    Capture(key, def ? d + "]" : d, expected);
  }
  Eigen::VectorXd out;
  if (!v.IsDefined() || v.IsNull()) {
    if (!def) Missing(key, expected);
    out = *def;
  } else {
    if (!v.IsSequence() || (size >= 0 && static_cast<int>(v.size()) != size)) {
      FailAt(key, v, "expected " + expected + ", got " + Quote(v));
    }
    out.resize(static_cast<Eigen::Index>(v.size()));
    for (size_t i = 0; i < v.size(); ++i) {
      out[static_cast<Eigen::Index>(i)] = ToNumber(key + "." + std::to_string(i), v[i], range);
    }
  }
  YAML::Node seq(YAML::NodeType::Sequence);
  for (Eigen::Index i = 0; i < out.size(); ++i) seq.push_back(ShortestNumber(out[i]));
  seq.SetStyle(YAML::EmitterStyle::Flow);
  resolved_[key] = seq;
  return out;
}

std::vector<std::string> MapReader::StringList(const std::string& key,
                                               std::optional<std::vector<std::string>> def) {
  Use(key);
  if (CurrentKeyCapture()) {
    std::string d = def ? "[" : "required";
    for (size_t i = 0; def && i < def->size(); ++i) d += (i ? ", " : "") + (*def)[i];
    Capture(key, def ? d + "]" : d, "a list of names");
  }
  const YAML::Node v = Get(key);
  std::vector<std::string> out;
  if (!v.IsDefined() || v.IsNull()) {
    if (!def) Missing(key, "a list of names");
    out = *def;
  } else {
    if (!v.IsSequence()) FailAt(key, v, "expected a list of names, got " + Quote(v));
    for (size_t i = 0; i < v.size(); ++i) {
      if (!v[i].IsScalar()) {
        FailAt(key + "." + std::to_string(i), v[i], "expected a name, got " + Quote(v[i]));
      }
      out.push_back(v[i].Scalar());
    }
  }
  YAML::Node seq(YAML::NodeType::Sequence);
  for (const auto& s : out) seq.push_back(s);
  seq.SetStyle(YAML::EmitterStyle::Flow);
  resolved_[key] = seq;
  return out;
}

MapReader MapReader::Map(const std::string& key, bool optional_map) {
  Use(key);
  Capture(key, optional_map ? "{}" : "required", "a map");
  const YAML::Node v = Get(key);
  if ((!v.IsDefined() || v.IsNull()) && !optional_map) Missing(key, "a map");
  YAML::Node out(YAML::NodeType::Map);
  resolved_[key] = out;
  return MapReader(ctx_, v, KeyPath(key), out, ChildSectionPath(section_, section_path_, key),
                   variant_);
}

std::vector<MapReader> MapReader::MapList(const std::string& key, bool required) {
  Use(key);
  Capture(key, required ? "required" : "[]", required ? "a list of maps, at least one" : "a list of maps");
  const YAML::Node v = Get(key);
  std::vector<MapReader> out;
  YAML::Node seq(YAML::NodeType::Sequence);
  resolved_[key] = seq;
  if (!v.IsDefined() || v.IsNull()) {
    if (required) Missing(key, "a list of maps");
    return out;
  }
  if (!v.IsSequence()) FailAt(key, v, "expected a list of maps, got " + Quote(v));
  if (required && v.size() == 0) FailAt(key, v, "expected at least one entry");
  for (size_t i = 0; i < v.size(); ++i) {
    YAML::Node item(YAML::NodeType::Map);
    seq.push_back(item);
    out.push_back(MapReader(ctx_, v[i], KeyPath(key) + "." + std::to_string(i), seq[i],
                            ChildSectionPath(section_, section_path_, key) + "[]", variant_));
  }
  return out;
}

std::vector<std::string> MapReader::Keys() const {
  std::vector<std::string> keys;
  for (const auto& kv : node_) keys.push_back(kv.first.Scalar());
  return keys;
}

void MapReader::Done(const std::vector<std::string>& also_valid) {
  static const std::vector<KeySpec> kNoKeys;
  std::vector<std::string> valid;
  const std::vector<std::string>* lists[] = {&used_, &also_valid};
  for (const std::vector<std::string>* list : lists) {
    for (const auto& k : *list) {
      if (std::find(valid.begin(), valid.end(), k) == valid.end()) valid.push_back(k);
    }
  }
  // A key read in radians or degrees was read as either (the reader refuses both together).
  for (const KeySpec& k : section_ ? section_->keys : kNoKeys) {
    const bool read = std::find(used_.begin(), used_.end(), k.name) != used_.end() ||
                      std::find(used_.begin(), used_.end(), k.name + "_deg") != used_.end();
    if (!k.degrees_twin || !read) continue;
    for (const std::string& n : {k.name, k.name + "_deg"}) {
      if (std::find(valid.begin(), valid.end(), n) == valid.end()) valid.push_back(n);
    }
  }
  // The message names every key of the section (not only those this map's reading reached).
  std::vector<std::string> named = section_ && !section_->open ? section_->Names() : valid;
  for (const auto& k : valid) {
    if (std::find(named.begin(), named.end(), k) == named.end()) named.push_back(k);
  }
  for (const auto& kv : node_) {
    const std::string& k = kv.first.Scalar();
    if (std::find(valid.begin(), valid.end(), k) != valid.end()) continue;
    std::string list;
    for (const auto& c : named) list += (list.empty() ? "" : ", ") + c;
    const std::string hint = NearestKey(k, named);
    // A declared key that this map's other keys exclude (a misplaced key, not a misspelt one).
    const bool declared = section_ && !section_->open && section_->Declares(k);
    throw ScenarioError(ctx_->Locate(KeyPath(k), kv.first.Mark()) + ": " + KeyPath(k) +
                        (declared ? ": not valid here"
                                  : ": unknown key" +
                                        (hint.empty() ? "" : "; did you mean '" + hint + "'?")) +
                        " (valid keys: " + (list.empty() ? "none" : list) + ")");
  }
}

size_t FirstInvalidUtf8(const std::string& text) {
  const auto* b = reinterpret_cast<const unsigned char*>(text.data());
  const size_t n = text.size();
  for (size_t i = 0; i < n;) {
    const unsigned char c = b[i];
    size_t len = 0;
    unsigned cp = 0, min = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      len = 2, cp = c & 0x1F, min = 0x80;
    } else if ((c & 0xF0) == 0xE0) {
      len = 3, cp = c & 0x0F, min = 0x800;
    } else if ((c & 0xF8) == 0xF0) {
      len = 4, cp = c & 0x07, min = 0x10000;
    } else {
      return i;
    }
    if (i + len > n) return i;
    for (size_t k = 1; k < len; ++k) {
      if ((b[i + k] & 0xC0) != 0x80) return i;
      cp = (cp << 6) | (b[i + k] & 0x3F);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return i;
    i += len;
  }
  return std::string::npos;
}

}  // namespace ftlab
