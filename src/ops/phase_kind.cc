#include "ops/phase_kind.h"

#include <stdexcept>

#include "control/builtin_laws.h"

namespace ftlab::ops {

const std::vector<PartUse>& PhaseSpec::Parts() const {
  static const std::vector<PartUse> kNone;
  return kNone;
}

std::vector<KeySpec> LawKeys(const LawFactory& law, const std::string& group,
                             const std::map<std::string, std::string>& groups) {
  std::vector<KeySpec> out;
  std::string last_group;
  for (const LawParam& p : law.params) {
    const size_t dot = p.name.find('.');
    const std::string g = dot == std::string::npos ? "" : p.name.substr(0, dot);
    if (!group.empty()) {
      if (g == group) {
        out.push_back(DeclareKey(p.name.substr(dot + 1), KeyType::kNumber, p.unit, p.meaning));
      }
      continue;
    }
    if (!g.empty()) {
      if (g != last_group) out.push_back(DeclareKey(g, KeyType::kMap, "", groups.at(g)));
      last_group = g;
      continue;
    }
    const KeyType type = p.type == LawParam::Type::kFlag     ? KeyType::kBool
                         : p.type == LawParam::Type::kJoints ? KeyType::kNumbers
                                                             : KeyType::kNumber;
    out.push_back(DeclareKey(p.name, type, p.unit, p.meaning));
  }
  return out;
}

void ReadLawParams(MapReader& m, const LawFactory& law, LawParams* out) {
  std::optional<MapReader> group;
  std::string group_name;
  for (const LawParam& p : law.params) {
    const size_t dot = p.name.find('.');
    const std::string g = dot == std::string::npos ? "" : p.name.substr(0, dot);
    const std::string key = dot == std::string::npos ? p.name : p.name.substr(dot + 1);
    if (g != group_name) {
      if (group) group->Done();
      group.reset();
      group_name = g;
      if (!g.empty()) group.emplace(m.Map(g, true));
    }
    MapReader& r = group ? *group : m;
    const Range range{p.min, p.max, p.min_open, false};
    switch (p.type) {
      case LawParam::Type::kNumber:
        (*out)[p.name] = r.Number(key, p.def, range);
        break;
      case LawParam::Type::kFlag:
        (*out)[p.name] = r.Bool(key, p.def != 0.0) ? 1.0 : 0.0;
        break;
      case LawParam::Type::kJoints: {
        const Eigen::VectorXd v = r.Vector(key, 6, Eigen::VectorXd::Constant(6, p.def), range);
        for (int i = 0; i < 6; ++i) (*out)[JointParamName(p.name, i)] = v[i];
        break;
      }
    }
  }
  if (group) group->Done();
}

std::string PhaseKind::Law() const { return BuiltInLawFor(Name()); }

const LawFactory& KindLaw(const PhaseKind& kind) {
  const LawFactory* law = TaskLaws().Find(kind.Law());
  if (!law) {
    throw std::logic_error("ftlab: phase kind '" + kind.Name() + "' runs law '" + kind.Law() +
                           "', which is no task law (control/builtin_laws.h)");
  }
  return *law;
}

LawParams ReadTaskGains(MapReader& phase, const PhaseKind& kind) {
  LawParams g;
  MapReader m = phase.Map("gains", true);
  ReadLawParams(m, KindLaw(kind), &g);
  m.Done();
  return g;
}

}  // namespace ftlab::ops
