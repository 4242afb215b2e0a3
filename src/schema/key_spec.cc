#include "schema/key_spec.h"

namespace ftlab {
namespace {

thread_local KeyCapture* t_capture = nullptr;

}  // namespace

KeySpec DeclareKey(std::string name, KeyType type, std::string unit, std::string meaning) {
  return KeySpec{std::move(name), type, std::move(unit), std::move(meaning), false, ""};
}

const char* KeyTypeName(KeyType type) {
  switch (type) {
    case KeyType::kNumber:
      return "number";
    case KeyType::kInteger:
      return "integer";
    case KeyType::kBool:
      return "bool";
    case KeyType::kString:
      return "string";
    case KeyType::kNumbers:
      return "list of numbers";
    case KeyType::kStrings:
      return "list of names";
    case KeyType::kMap:
      return "map";
    case KeyType::kMaps:
      return "list of maps";
    case KeyType::kAny:
      return "value";
  }
  return "value";
}

bool SectionSpec::Declares(const std::string& key) const {
  for (const KeySpec& k : keys) {
    if (k.name == key || (k.degrees_twin && k.name + "_deg" == key)) return true;
  }
  return false;
}

std::vector<std::string> SectionSpec::Names() const {
  std::vector<std::string> out;
  for (const KeySpec& k : keys) {
    out.push_back(k.name);
    if (k.degrees_twin) out.push_back(k.name + "_deg");
  }
  return out;
}

const SectionSpec* DocumentSchema::Find(const std::string& path, const std::string& variant) const {
  const SectionSpec* plain = nullptr;
  for (const SectionSpec& s : sections) {
    if (s.path != path) continue;
    if (s.variant == variant) return &s;
    if (s.variant.empty()) plain = &s;
  }
  return plain;
}

std::string ChildSectionPath(const SectionSpec* parent, const std::string& parent_path,
                             const std::string& key) {
  const std::string part = parent && parent->open ? "*" : key;
  return parent_path.empty() ? part : parent_path + "." + part;
}

void SetKeyCapture(KeyCapture* capture) { t_capture = capture; }
KeyCapture* CurrentKeyCapture() { return t_capture; }

std::string CaptureKey(const SectionSpec& section, const std::string& key) {
  return section.path + "|" + section.variant + "|" + key;
}

}  // namespace ftlab
