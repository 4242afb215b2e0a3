// The phases of a scenario: each controller's keys, force-torque setpoints, gains, motion,
// the operations' parts (ops/) and approach, and a users' law.
#include "scenario/readers.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <vector>

#include "scenario/law_library.h"

namespace ftlab::read {
namespace {

namespace fs = std::filesystem;

}  // namespace

// Every parameter `law` declares, read from `m` by its type and range into *out: a
// `group.key` from the map `group` (optional, as the map itself). One reader for ftlab's own
// laws (their gains) and users' laws (their law.params).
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
      case LawParam::Type::kNumber: (*out)[p.name] = r.Number(key, p.def, range); break;
      case LawParam::Type::kFlag: (*out)[p.name] = r.Bool(key, p.def != 0.0) ? 1.0 : 0.0; break;
      case LawParam::Type::kJoints: {
        const Eigen::VectorXd v = r.Vector(key, 6, Eigen::VectorXd::Constant(6, p.def), range);
        for (int i = 0; i < 6; ++i) (*out)[JointParamName(p.name, i)] = v[i];
        break;
      }
    }
  }
  if (group) group->Done();
}

// The task law's parameters from the phase's `gains:` map.
LawParams TaskGains(MapReader& r, const std::string& task) {
  LawParams g;
  MapReader m = r.Map("gains", true);
  ReadLawParams(m, *TaskLaws().Find(BuiltInLawFor(task)), &g);
  m.Done();
  return g;
}

MovePhase ReadMove(MapReader& r) {
  MovePhase p;
  p.path = r.String("path", "cartesian", {"cartesian", "joint"}) == "joint" ? MovePhase::Path::kJoint
                                                                             : MovePhase::Path::kCartesian;
  p.profile = Profile::ParseKind(r.String("profile", "quintic", {"quintic", "trapezoidal"}));
  p.target_q = ReadAngles6(r, "target_q", std::nullopt, false);
  if (r.Has("target_pose")) {
    if (p.target_q) r.Fail("target_pose", "give either a joint target or a pose target, not both");
    MapReader pose = r.Map("target_pose");
    p.target_pose = ReadPose(pose);
  } else if (!p.target_q) {
    r.Fail("target_pose", "missing; a move needs target_pose or target_q / target_q_deg");
  }
  p.approach_distance = r.Number("approach_distance", 0.0, Range::Closed(0.0, 1.0));
  if (p.approach_distance > 0 && !p.target_pose) {
    r.Fail("approach_distance", "needs a target_pose (the approach axis is the pose's a axis)");
  }
  {
    MapReader l = r.Map("limits", true);
    MoveLimits& m = p.limits;
    m.linear_velocity = l.Number("linear_velocity", m.linear_velocity, Range::Positive());
    m.linear_acceleration = l.Number("linear_acceleration", m.linear_acceleration, Range::Positive());
    m.angular_velocity = l.Number("angular_velocity", m.angular_velocity, Range::Positive());
    m.angular_acceleration = l.Number("angular_acceleration", m.angular_acceleration, Range::Positive());
    m.joint_velocity = l.Vector("joint_velocity", 6, Eigen::VectorXd(m.joint_velocity), Range::Positive());
    m.joint_acceleration =
        l.Vector("joint_acceleration", 6, Eigen::VectorXd(m.joint_acceleration), Range::Positive());
    l.Done();
  }
  p.gains = TaskGains(r, "move");
  return p;
}

ForceTorquePhase ReadForceTorque(MapReader& r) {
  ForceTorquePhase p;
  p.force = ReadSetpoint(r, "force");
  p.torque = ReadSetpoint(r, "torque");
  p.computed_feedback = r.String("feedback", "sensor", {"sensor", "computed"}) == "computed";
  p.gains = TaskGains(r, "force_torque");
  for (const ops::RegisteredPart& part : ops::ForceParts()) {
    if (r.Has(part.part->Key().name)) p.parts.push_back({&part, part.part->Read(r, p.Core())});
  }
  if (r.Has("approach")) {
    MapReader a = r.Map("approach");
    p.approach = true;
    p.approach_speed = a.Number("speed", p.approach_speed, Range::Positive());
    p.touch_threshold = a.Number("touch_threshold", p.touch_threshold, Range::Positive());
    p.tare = a.Bool("tare", false);
    p.regulate_after_touch = a.Has("regulate_after")
                                 ? a.Number("regulate_after", std::nullopt, Range::NonNegative())
                                 : -1.0;  // resolved with the reference time constant
    a.Done();
    if (p.force.magnitude <= 0) r.Fail("approach", "needs a force setpoint (it moves along it)");
  }
  return p;
}

// law: {name, library, params: {...}}: a users' law from a library, for the phase's task, with
// every declared parameter read as a number in its range.
namespace {

thread_local bool t_for_replay = false;  // LoadScenarioForReplay: laws are not loaded

}  // namespace

void SetReadingForReplay(bool on) { t_for_replay = on; }

void ReadUserLaw(MapReader& l, const std::string& scenario_dir, Phase* ph) {
  ph->law = l.String("name", std::nullopt);
  if (t_for_replay) {
    // A replay needs no law: its library may be gone (the run's states are in the CSV).
    for (const char* k : {"library", "params", "update_timeout_s"}) {
      if (l.Has(k)) l.Raw(k);
    }
    l.Done();
    return;
  }
  std::string error;
  UserLaw law;
  if (!l.Has("library")) {
    // A law registered by the program embedding ftlab (a Python law).
    law = FindHostLaw(ph->law, &error);
    if (!law.factory) l.Fail("name", error);
  } else {
    const std::string library = l.String("library", std::nullopt);
    // A path in the file resolves against the file's folder; one from --set against the
    // working directory, as every command-line path.
    const bool from_command_line = l.context().overrides.count(l.KeyPath("library")) > 0 ||
                                   l.context().overrides.count(l.path()) > 0;
    const std::string path = FindLawLibrary(library, from_command_line ? "." : scenario_dir);
    if (path.empty()) {
      l.Fail("library", "law library '" + library + "' not found (a path, absolute or relative "
                        "to the scenario's folder, or a name looked up as lib<name>.so in "
                        "$FTLAB_LAW_PATH and in laws/ beside the ftlab executable)");
    }
    law = LoadUserLaw(path, ph->law, &error);
    if (!law.factory) {
      l.Fail(error.find("has no law") != std::string::npos ? "name" : "library", error);
    }
    // One call of the law (make, reset, update) may take this long before the watchdog stops
    // the run; generous: the controller period is a millisecond.
    ph->law_timeout_s = l.Number("update_timeout_s", 5.0, Range{0.0, 3600.0, true});
  }
  const auto& tasks = law.factory->tasks;
  if (std::find(tasks.begin(), tasks.end(), ph->controller) == tasks.end()) {
    std::string served;
    for (const std::string& t : tasks) served += (served.empty() ? "" : ", ") + t;
    l.Fail("name", "law '" + ph->law + "' serves " + served + ", not a '" + ph->controller +
                       "' phase");
  }
  MapReader p = l.Map("params", true);
  ReadLawParams(p, *law.factory, &ph->law_params);
  p.Done();
  l.Done();
  ph->user_law = std::make_shared<const UserLaw>(std::move(law));
}

JointPdPhase ReadJointPd(MapReader& r) {
  JointPdPhase p;
  p.target_q = ReadAngles6(r, "target_q", std::nullopt, false);
  if (r.Has("target_pose")) {
    if (p.target_q) r.Fail("target_pose", "give either a joint target or a pose target, not both");
    MapReader pose = r.Map("target_pose");
    p.target_pose = ReadPose(pose);
  }
  ReadLawParams(r, *TaskLaws().Find("joint_pd"), &p.gains);  // the phase's own kp, kd
  return p;
}

// Entry k of `phases:` (`last`: the final one), starting at *t_phase (advanced by its
// duration); `resolved` is the whole resolved scenario.
Phase ReadPhase(MapReader& r, size_t k, bool last, const std::string& path, const Scenario& s,
                double* t_phase, YAML::Node& resolved) {
  Phase ph;
  ph.name = r.String("name", "phase" + std::to_string(k));
  ph.controller =
      r.String("controller", std::nullopt, {"joint_pd", "move", "hold", "force_torque"});
  r.SetVariant(ph.controller);  // the task's keys
  // The control law of the task: its built-in law (control/laws.h), or a users' law from a
  // library with typed parameters (control/law_registry.h).
  const std::string& law = BuiltInLawFor(ph.controller);
  if (r.IsMap("law")) {
    MapReader l = r.Map("law");
    ReadUserLaw(l, fs::path(path).parent_path().string(), &ph);
    // The resolved copy names the library that was loaded, absolutely (as the model).
    if (ph.user_law && !ph.user_law->library.empty()) {  // (null in a replay)
      resolved["phases"][k]["law"]["library"] =
          fs::absolute(ph.user_law->library).lexically_normal().string();
    }
  } else {
    // A name: the task's built-in law, or one of ftlab's factory laws with its defaults.
    std::vector<std::string> names = {law};
    for (const std::string& n : BuiltInFactoryLaws(ph.controller)) names.push_back(n);
    ph.law = r.String("law", law, names);
    if (ph.law != law) {
      std::string error;
      auto u = std::make_shared<UserLaw>(FindHostLaw(ph.law, &error));
      YAML::Node params(YAML::NodeType::Map);
      for (const LawParam& lp : u->factory->params) {
        ph.law_params[lp.name] = lp.def;
        params[lp.name] = lp.def;
      }
      ph.user_law = std::move(u);
      // The resolved copy states the parameters, as for `law: {name, params}`.
      resolved["phases"][k]["law"] = YAML::Node(YAML::NodeType::Map);
      resolved["phases"][k]["law"]["name"] = ph.law;
      resolved["phases"][k]["law"]["params"] = params;
    }
  }
  ph.start = *t_phase;
  if (r.Has("duration") || !last) {
    ph.duration = r.Number("duration", std::nullopt, Range::Positive());
    *t_phase += *ph.duration;
    if (*t_phase > s.duration + 1e-12) {
      r.Fail("duration", "phases end at " + std::to_string(*t_phase) +
                             " s, after the scenario's duration " + std::to_string(s.duration) +
                             " s");
    }
  }
  if (ph.controller == "joint_pd") ph.spec = ReadJointPd(r);
  if (ph.controller == "move") ph.spec = ReadMove(r);
  if (ph.controller == "hold") ph.spec = HoldPhase{TaskGains(r, "hold")};
  if (ph.controller == "force_torque") ph.spec = ReadForceTorque(r);
  if (ph.user_law) {
    ph.law_factory = ph.user_law->factory;
  } else if (ph.law == law) {  // the task's law with the phase's gains
    ph.law_factory = TaskLaws().Find(law);
    std::visit([&](const auto& spec) { ph.law_params = spec.gains; }, ph.spec);
  }
  r.Done();
  return ph;
}

}  // namespace ftlab::read
