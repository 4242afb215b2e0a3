// Users' control laws: a registry of law factories by name, each with typed parameters that the
// scenario validates like every other key. A law library is a shared library built outside src/
// against control_law.h and this header only; it exports its laws with FTLAB_REGISTER_LAWS.
// Header-only, so a library needs no symbol of the ftlab binary.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "control/control_law.h"

namespace ftlab {

/// Bumped whenever LawInput, LawOutput, ControlLaw or this header change incompatibly; a
/// library built against another version is refused when loaded.
/// 2: LawParam gained `type` and `min_open` (ftlab's own laws declare theirs this way too).
constexpr int kLawApiVersion = 2;

/// One typed parameter of a law: the scenario reads `law.params.NAME` as a number in
/// [min, max] (default `def`), and reports a bad value with file:line:column and the range.
/// ftlab's own laws declare theirs the same way (their values are a phase's `gains:`); a name
/// `group.key` is key `key` of the map `group` there.
struct LawParam {
  /// What the scenario gives: a number, true/false (stored as 1 or 0), or one number per joint
  /// (six, stored as `NAME[0]` .. `NAME[5]`, each in the range, `def` for all by default).
  enum class Type { kNumber, kFlag, kJoints };
  std::string name;
  std::string unit;     ///< e.g. "N*s/m"
  double def = 0.0;     ///< default
  double min = 0.0;     ///< allowed range, closed (see min_open)
  double max = 1e300;
  std::string meaning;  ///< one line, for the reference of the law
  Type type = Type::kNumber;
  bool min_open = false;  ///< the range is (min, max]: min itself is refused
};

/// Parameter values by name, each validated against its LawParam.
using LawParams = std::map<std::string, double>;

/// The name a joint parameter's entry `joint` (0-based) is stored under: "kp[2]".
inline std::string JointParamName(const std::string& name, int joint) {
  return name + "[" + std::to_string(joint) + "]";
}

/// How to make a law for one phase.
struct LawFactory {
  std::string name;                ///< the scenario's `law.name`
  std::string meaning;             ///< one line
  std::vector<std::string> tasks;  ///< the tasks it serves: "force_torque", "move", "hold", "joint_pd"
  std::vector<LawParam> params;
  /// Makes the law for a phase: params has every declared parameter; dt is the controller
  /// period (s).
  std::function<std::unique_ptr<ControlLaw>(const LawParams& params, double dt)> make;
};

/// Law factories by name (one registry per loaded library; no globals).
class LawRegistry {
 public:
  /// Adds a factory; false (and nothing added) if the name is taken or the factory is empty.
  bool Add(LawFactory f) {
    if (f.name.empty() || !f.make || Find(f.name)) return false;
    laws_.push_back(std::move(f));
    return true;
  }
  const LawFactory* Find(const std::string& name) const {
    for (const LawFactory& f : laws_) {
      if (f.name == name) return &f;
    }
    return nullptr;
  }
  std::vector<std::string> Names() const {
    std::vector<std::string> n;
    for (const LawFactory& f : laws_) n.push_back(f.name);
    return n;
  }

 private:
  std::vector<LawFactory> laws_;
};

}  // namespace ftlab

/// In a law library: defines the entry points ftlab looks up, with `body` a block that adds the
/// library's laws to `registry`:  FTLAB_REGISTER_LAWS(registry) { registry->Add({...}); }
#define FTLAB_REGISTER_LAWS(registry)                                               \
  extern "C" int ftlab_law_api_version() { return ftlab::kLawApiVersion; }          \
  extern "C" void ftlab_register_laws(ftlab::LawRegistry* registry)
