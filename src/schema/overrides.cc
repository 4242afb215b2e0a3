// --set key.path=value: an assignment applied to a scenario's YAML before it is read.
#include "schema/yaml_reader.h"

#include <cstdlib>
#include <string>
#include <vector>

namespace ftlab {

namespace {

void SetAt(YAML::Node node, const std::vector<std::string>& parts, size_t i,
           const YAML::Node& value, const std::string& assignment) {
  const std::string& part = parts[i];
  const bool last = i + 1 == parts.size();
  if (node.IsSequence()) {
    char* end = nullptr;
    const long idx = std::strtol(part.c_str(), &end, 10);
    if (part.empty() || *end != '\0' || idx < 0 || static_cast<size_t>(idx) >= node.size()) {
      throw ScenarioError("--set " + assignment + ": '" + part + "' is not an index of a list of " +
                          std::to_string(node.size()));
    }
    if (last) {
      node[static_cast<size_t>(idx)] = value;
    } else {
      SetAt(node[static_cast<size_t>(idx)], parts, i + 1, value, assignment);
    }
    return;
  }
  if (!node.IsMap() && !node.IsNull()) {
    throw ScenarioError("--set " + assignment + ": cannot set '" + part + "' inside a scalar");
  }
  if (last) {
    node[part] = value;
    return;
  }
  YAML::Node child = node[part];
  if (!child.IsDefined() || child.IsNull()) {
    node[part] = YAML::Node(YAML::NodeType::Map);
    child = node[part];
  }
  SetAt(child, parts, i + 1, value, assignment);
}

}  // namespace

void ApplyOverride(YAML::Node root, const std::string& assignment, std::string* path_out) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioError("--set " + assignment + ": expected KEY.PATH=VALUE");
  }
  const std::string path = assignment.substr(0, eq);
  if (path.front() == '.' || path.back() == '.') {
    throw ScenarioError("--set " + assignment + ": empty key in '" + path + "'");
  }
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw ScenarioError("--set " + assignment + ": empty key in '" + path + "'");
    parts.push_back(part);
  }
  if (const size_t bad = FirstInvalidUtf8(assignment); bad != std::string::npos) {
    char byte[8];
    std::snprintf(byte, sizeof(byte), "0x%02X", static_cast<unsigned char>(assignment[bad]));
    throw ScenarioError("--set " + path + "=...: not UTF-8 text (byte " + byte + " at " +
                        std::to_string(bad + 1) + "); scenario values are UTF-8");
  }
  YAML::Node value;
  try {
    // One value: a second YAML document ("1\n---\n2") would be dropped without a word.
    const std::vector<YAML::Node> docs = YAML::LoadAll(assignment.substr(eq + 1));
    if (docs.size() > 1) {
      throw ScenarioError("--set " + path + "=...: holds " + std::to_string(docs.size()) +
                          " YAML documents; expected one value");
    }
    value = docs.empty() ? YAML::Node() : docs.front();
  } catch (const YAML::Exception& e) {
    throw ScenarioError("--set " + assignment + ": value is not valid YAML: " + e.msg);
  }
  SetAt(root, parts, 0, value, assignment);
  if (path_out) *path_out = path;
}

YAML::Node NodeAt(const YAML::Node& root, const std::string& path) {
  YAML::Node node = YAML::Clone(root);
  std::stringstream ss(path);
  for (std::string part; node && std::getline(ss, part, '.');) {
    if (node.IsSequence()) {
      char* end = nullptr;
      const long idx = std::strtol(part.c_str(), &end, 10);
      const bool ok = !part.empty() && *end == '\0' && idx >= 0 &&
                      static_cast<size_t>(idx) < node.size();
      node = ok ? node[static_cast<size_t>(idx)] : YAML::Node(YAML::NodeType::Undefined);
    } else {
      node = node.IsMap() ? node[part] : YAML::Node(YAML::NodeType::Undefined);
    }
  }
  return node;
}

}  // namespace ftlab
