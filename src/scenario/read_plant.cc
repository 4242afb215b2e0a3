// The FT sensor's, the imperfect plant's and the drives' sections of a scenario, and the named
// presets of keys (plant.preset, environment.friction_model).
#include "scenario/readers.h"

#include <cmath>

namespace ftlab::read {

FtSensorSpec ReadSensor(MapReader& m) {
  FtSensorSpec s;
  s.force_bias = ReadVec3(m, "force_bias", s.force_bias);
  s.torque_bias = ReadVec3(m, "torque_bias", s.torque_bias);
  s.force_noise = m.Number("force_noise", 0.0, Range::NonNegative());
  s.torque_noise = m.Number("torque_noise", 0.0, Range::NonNegative());
  s.filter_time_constant = m.Number("filter_time_constant", 0.0, Range::NonNegative());
  s.sample_time = m.Number("sample_time", 0.0, Range::NonNegative());
  s.seed = static_cast<uint64_t>(m.Integer("seed", 1, Range::Count(0, 2e9)));
  s.force_range = m.Number("force_range", 500.0, Range::NonNegative());
  s.torque_range = m.Number("torque_range", 50.0, Range::NonNegative());
  s.force_drift = ReadVec3(m, "force_drift", s.force_drift);
  s.torque_drift = ReadVec3(m, "torque_drift", s.torque_drift);
  s.scale_error_pct = m.Number("scale_error_pct", 0.0, Range::Closed(-50, 50));
  const Vec3 mis_deg = ReadVec3(m, "misalignment_deg", Vec3::Zero());
  if (mis_deg.norm() > 30) m.Fail("misalignment_deg", "expected a rotation of at most 30 deg");
  s.misalignment = mis_deg * (M_PI / 180.0);
  s.inertia_compensation = m.Bool("inertia_compensation", false);
  m.Done();
  return s;
}

namespace {

// A named set of scenario keys (dotted paths) and their YAML values, each taken where the
// scenario does not set the key itself.
struct KeyPreset {
  const char* name;
  std::vector<std::pair<const char*, const char*>> keys;
};

// The published levels the robustness study uses (studies/robustness.yaml, force_published):
// UR5e-class joint friction (Coulomb 7-12 N*m, viscous 9-15 N*m*s/rad, measured on a UR5e by
// Gnad, Gattringer, Mueller et al., IEEE Access 2026: the large joints its upper end, the wrists
// its lower end), the Robotiq FT 300-S's signal noise (0.1 N, 0.005 N*m, its datasheet), one
// controller sample of measurement delay, and the payload's mass known to 5%.
const std::vector<KeyPreset>& PlantPresets() {
  static const std::vector<KeyPreset> kPresets = {
      {"ur5e_ft300s",
       {{"plant.joint_friction.coulomb", "[12, 12, 10, 7, 7, 7]"},
        {"plant.joint_friction.viscous", "[15, 15, 12, 9, 9, 9]"},
        {"plant.delay.measurement", "1"},
        {"plant.tool.mass_error_pct", "5"},
        {"sensor.force_noise", "0.1"},
        {"sensor.torque_noise", "0.005"}}},
  };
  return kPresets;
}

// The contact's friction (docs/notes/coulomb-friction.md). coulomb: the main solve's friction
// kept weak (impratio 0.01) so that it does not pump the normal force, MuJoCo's noslip
// post-solve making it stick below mu F_n and slide at mu F_n (on condim-3 contacts only in
// MuJoCo 2.2.2), and an impedance that starts at 0.5 at zero penetration (the MJCF's 0.95) so
// that the arm's inertia coupling does not open the contact through the stick-slip transitions.
const std::vector<KeyPreset>& FrictionModels() {
  static const std::vector<KeyPreset> kModels = {
      {"coulomb",
       {{"environment.impratio", "0.01"},
        {"environment.noslip_iterations", "10"},
        {"environment.condim", "3"},
        {"environment.contact_solimp", "[0.5, 0.99, 0.002]"}}},
  };
  return kModels;
}

std::vector<std::string> Names(const char* first, const std::vector<KeyPreset>& presets) {
  std::vector<std::string> names = {first};
  for (const KeyPreset& p : presets) names.push_back(p.name);
  return names;
}

// Writes the keys of root's section.key's preset into root where the scenario does not set
// them. An unknown name is left to the section's reader.
void ExpandKeyPreset(YAML::Node root, const char* section, const char* key,
                     const std::vector<KeyPreset>& presets) {
  const YAML::Node node = root[section];
  if (!node || !node.IsMap() || !node[key] || !node[key].IsScalar()) return;
  const std::string name = node[key].Scalar();
  for (const KeyPreset& p : presets) {
    if (name != p.name) continue;
    for (const auto& [path, value] : p.keys) {
      if (NodeAt(root, path).IsDefined()) continue;  // the scenario sets it itself
      try {
        ApplyOverride(root, std::string(path) + "=" + value, nullptr);
      } catch (const ScenarioError&) {
        // A scalar where the preset's map goes: the section's reader names it.
      }
    }
  }
}

}  // namespace

std::vector<std::string> PlantPresetNames() { return Names("none", PlantPresets()); }
std::vector<std::string> FrictionModelNames() { return Names("mjcf", FrictionModels()); }

void ExpandPresets(YAML::Node root) {
  ExpandKeyPreset(root, "plant", "preset", PlantPresets());
  ExpandKeyPreset(root, "environment", "friction_model", FrictionModels());
}

// plant: how the simulated robot differs from the controller's model (see PlantSpec).
PlantSpec ReadPlant(MapReader& top) {
  PlantSpec p;
  p.separate_model = top.Has("plant");
  MapReader r = top.Map("plant", true);
  r.String("preset", std::string("none"), PlantPresetNames());  // expanded before the reading
  // A per-joint list of 6, or one number for all six.
  auto six = [&](MapReader& m, const std::string& key, const Range& range) {
    if (m.Has(key) && !m.IsMap(key)) {
      const YAML::Node v = m.Raw(key);
      if (v.IsScalar()) {
        double x = 0;
        try {
          x = v.as<double>();
        } catch (const YAML::Exception&) {
          m.FailAt(key, v, "expected a number or a list of 6 numbers, got '" + v.Scalar() + "'");
        }
        if (!std::isfinite(x) || !range.Contains(x)) {
          m.FailAt(key, v, "expected " + range.Describe() + ", got " + v.Scalar());
        }
        return Vec6(Vec6::Constant(x));
      }
    }
    return Vec6(m.Vector(key, 6, Eigen::VectorXd(Vec6::Zero()), range));
  };
  {
    MapReader t = r.Map("tool", true);
    p.tool_mass_error_pct = t.Number("mass_error_pct", 0.0, Range{-90, 1000});
    p.tool_inertia_error_pct = t.Number("inertia_error_pct", 0.0, Range{-90, 1000});
    p.tool_com_offset = ReadVec3(t, "com_offset", Vec3::Zero());
    if (p.tool_com_offset.norm() > 0.5) t.Fail("com_offset", "expected an offset of at most 0.5 m");
    t.Done();
  }
  p.link_mass_error_pct = six(r, "link_mass_error_pct", Range{-90, 1000});
  {
    MapReader f = r.Map("joint_friction", true);
    p.coulomb_friction = six(f, "coulomb", Range{0, 1000});
    p.viscous_friction = six(f, "viscous", Range{0, 1000});
    f.Done();
  }
  {
    MapReader m = r.Map("motor", true);
    p.torque_constant_error_pct = six(m, "torque_constant_error_pct", Range{-90, 1000});
    p.resistance_error_pct = six(m, "resistance_error_pct", Range{-90, 1000});
    m.Done();
  }
  {
    MapReader d = r.Map("delay", true);
    p.measurement_delay = d.Integer("measurement", 0, Range::Count(0, 100));
    p.actuation_delay = d.Integer("actuation", 0, Range::Count(0, 100));
    d.Done();
  }
  r.Done();
  return p;
}

DriveSpec ReadDrives(MapReader& d) {
  DriveSpec spec;
  spec.dc_motor = d.String("model", "ideal", {"ideal", "dc_motor"}) == "dc_motor";
  spec.current_bandwidth = d.Number("current_bandwidth", spec.current_bandwidth, Range::Positive());
  spec.current_loop_period =
      d.Number("current_loop_period", spec.current_loop_period, Range{0.0, 0.01, true});
  d.String("motors", "ur5e", {"ur5e"});
  for (int i = 0; i < 6; ++i) spec.motors[i] = i < 3 ? Ur5eSize3Motor() : Ur5eSize1Motor();
  // Per-joint overrides of the preset, each a list of 6.
  struct Field {
    const char* key;
    double MotorParams::*member;
  };
  const Field fields[] = {{"resistance", &MotorParams::resistance},
                          {"inductance", &MotorParams::inductance},
                          {"torque_constant", &MotorParams::torque_constant},
                          {"back_emf", &MotorParams::back_emf},
                          {"gear_ratio", &MotorParams::gear_ratio},
                          {"rotor_inertia", &MotorParams::rotor_inertia},
                          {"voltage_max", &MotorParams::voltage_max},
                          {"current_max", &MotorParams::current_max}};
  for (const Field& f : fields) {
    Eigen::VectorXd preset(6);
    for (int i = 0; i < 6; ++i) preset[i] = spec.motors[i].*f.member;
    const Eigen::VectorXd v = d.Vector(f.key, 6, preset, Range::Positive());
    for (int i = 0; i < 6; ++i) spec.motors[i].*f.member = v[i];
  }
  d.Done();
  return spec;
}

}  // namespace ftlab::read
