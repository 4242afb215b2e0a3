#include "scenario/scenario.h"

#include "io/input_file.h"
#include "scenario/readers.h"
#include "scenario/scenario_keys.h"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "ops/registry.h"

namespace ftlab {
namespace {

using namespace read;  // the sections' readers (readers.h)

namespace fs = std::filesystem;
constexpr double kInf = std::numeric_limits<double>::infinity();

// yaml-cpp parses recursively: refuse sizes and nesting no scenario needs before it sees them.
void CheckYamlShape(const std::string& path, const std::string& text) {
  constexpr size_t kMaxBytes = 1 << 20;
  constexpr int kMaxFlowDepth = 64;
  constexpr size_t kMaxIndent = 256;
  if (text.size() > kMaxBytes) {
    throw ScenarioError(path + ": " + std::to_string(text.size()) +
                        " bytes; expected a scenario of at most 1 MiB");
  }
  if (const size_t bad = FirstInvalidUtf8(text); bad != std::string::npos) {
    const size_t line_no = 1 + std::count(text.begin(), text.begin() + bad, '\n');
    const size_t line_start = text.rfind('\n', bad == 0 ? 0 : bad - 1);
    const size_t col = bad - (line_start == std::string::npos || bad == 0 ? 0 : line_start + 1) + 1;
    char byte[8];
    std::snprintf(byte, sizeof(byte), "0x%02X", static_cast<unsigned char>(text[bad]));
    throw ScenarioError(path + ":" + std::to_string(line_no) + ":" + std::to_string(col) +
                        ": not UTF-8 text (byte " + byte + "); a scenario is UTF-8");
  }
  int depth = 0, line = 1;
  size_t col = 0;
  bool in_quote = false, leading = true;
  char quote = 0;
  for (char c : text) {
    if (c == '\n') {
      ++line, col = 0, leading = true, in_quote = false;
      continue;
    }
    ++col;
    if (leading && c == ' ') {
      if (col > kMaxIndent) {
        throw ScenarioError(path + ":" + std::to_string(line) + ": indentation deeper than " +
                            std::to_string(kMaxIndent) + " columns");
      }
      continue;
    }
    leading = false;
    if (in_quote) {
      if (c == quote) in_quote = false;
      continue;
    }
    if (c == '"' || c == '\'') {
      in_quote = true, quote = c;
    } else if (c == '#') {
      in_quote = true, quote = '\n';  // a comment runs to the end of the line
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxFlowDepth) {
        throw ScenarioError(path + ":" + std::to_string(line) + ":" + std::to_string(col) +
                            ": nesting deeper than " + std::to_string(kMaxFlowDepth) + " levels");
      }
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);
    }
  }
}

}  // namespace

bool PlantSpec::Perturbs() const {
  return tool_mass_error_pct != 0 || tool_inertia_error_pct != 0 || !tool_com_offset.isZero(0) ||
         !link_mass_error_pct.isZero(0) || !coulomb_friction.isZero(0) ||
         !viscous_friction.isZero(0) || !torque_constant_error_pct.isZero(0) ||
         !resistance_error_pct.isZero(0) || measurement_delay > 0 || actuation_delay > 0;
}

double LoadEvent::Shape(double t) const {
  if (t < start || t >= start + duration) return 0.0;
  if (rise_time <= 0.0) return 1.0;
  const double up = (t - start) / rise_time;
  const double down = (start + duration - t) / rise_time;
  return std::clamp(std::min(up, down), 0.0, 1.0);
}

YAML::Node LoadYamlFile(const std::string& path, const std::string& what) {
  std::string s;
  try {
    s = ReadInputFile(path, kMiB, what);
  } catch (const IoError& e) {
    throw ScenarioError(e.what());  // (a scenario's errors are ScenarioErrors, as before)
  }
  if (s.find('\0') != std::string::npos) {
    throw ScenarioError(path + ": not a text file (contains NUL bytes)");
  }
  CheckYamlShape(path, s);
  try {
    return YAML::Load(s);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(path + ":" + std::to_string(e.mark.line + 1) + ":" +
                        std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(path + ": cannot parse YAML: " + e.msg);
  }
}

namespace {

// One entry of `loads:`.
LoadEvent ReadLoad(MapReader& r, size_t k, const Scenario& s) {
  LoadEvent l;
  l.name = r.String("name", "load" + std::to_string(k));
  l.force = ReadVec3(r, "force", Vec3::Zero());
  l.torque = ReadVec3(r, "torque", Vec3::Zero());
  const std::string frame = r.String("frame", "world", {"world", "base", "tool"});
  l.frame = frame == "tool"   ? LoadEvent::Frame::kTool
            : frame == "base" ? LoadEvent::Frame::kBase
                              : LoadEvent::Frame::kWorld;
  l.site = r.String("site", s.model.tcp_site);
  l.start = r.Number("start", std::nullopt, Range::Closed(0.0, s.duration));
  l.after_touch = r.String("relative_to", "run", {"run", "touch"}) == "touch";
  if (l.after_touch && std::none_of(s.phases.begin(), s.phases.end(), [](const Phase& ph) {
        return ph.spec->Touches();
      })) {
    r.Fail("relative_to", "'touch' needs a force_torque phase (the touch it counts from); this "
                          "scenario has none, so the load would never act (use 'run')");
  }
  l.duration = r.Number("duration", kInf, Range{0.0, kInf, true});
  l.rise_time = r.Number("rise_time", 0.0, Range::NonNegative());
  if (2 * l.rise_time > l.duration) {
    r.Fail("rise_time", "expected at most half the load's duration (" +
                            std::to_string(l.duration) + " s)");
  }
  r.Done();
  return l;
}

// Bounded work: the physics steps must be countable (and a day's worth at most), never an
// overflowed count that runs zero steps and "passes".
void CheckStepCount(MapReader& top, const Scenario& s) {
  constexpr double kMaxSteps = 1e9;
  if (s.duration / s.timestep > kMaxSteps) {
    char what[160];
    std::snprintf(what, sizeof(what),
                  "%.6g s at physics.timestep %.6g s is %.3g physics steps; at most %.0e (a "
                  "longer timestep or a shorter run)",
                  s.duration, s.timestep, s.duration / s.timestep, kMaxSteps);
    top.Fail("duration", what);
  }
  if (std::lround(s.duration / s.timestep) < 1) {
    top.Fail("duration", "is shorter than one physics step (" + std::to_string(s.timestep) + " s)");
  }
}

}  // namespace

std::vector<std::string> ReadOverridesFile(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path, "overrides");
  std::vector<std::string> out;
  if (root.IsNull() || (root.IsMap() && root.size() == 0)) {
    throw ScenarioError(path + ": holds no overrides (expected key.path: value lines, as ftlab "
                        "tune writes them)");
  }
  if (!root.IsMap()) throw ScenarioError(path + ": expected a map of key.path: value overrides");
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (key.empty()) throw ScenarioError(path + ": empty key");
    YAML::Emitter e;
    e << YAML::Flow << kv.second;  // (a scalar too: as an override fragment states it)
    out.push_back(key + "=" + e.c_str());
  }
  return out;
}

namespace {

// model: the MJCF (a path in the file resolves against the file's folder, one from --set against
// the working directory) and the names of its sites and sensors.
void ReadModel(MapReader& top, const std::string& path, bool from_command_line, ArmNames* model,
               YAML::Node resolved) {
  MapReader m = top.Map("model");
  const std::string mjcf = m.String("mjcf", std::nullopt);
  fs::path p(mjcf);
  // A path in the file resolves against the file's folder; one given on the command line
  // (--set model.mjcf=...) against the working directory, as every command-line path.
  if (p.is_relative() && !from_command_line) p = fs::path(path).parent_path() / p;
  model->mjcf = p.lexically_normal().string();
  if (!fs::is_regular_file(model->mjcf)) {
    m.Fail("mjcf", "model file '" + model->mjcf + "' does not exist (relative paths resolve "
                   "against the scenario's folder, or with --set against the working "
                   "directory)");
  }
  model->tcp_site = m.String("tcp_site", std::nullopt);
  model->ft_site = m.String("ft_site", std::nullopt);
  model->force_sensor = m.String("force_sensor", std::nullopt);
  model->torque_sensor = m.String("torque_sensor", std::nullopt);
  model->joints = m.StringList("joints", std::vector<std::string>{});
  if (!model->joints.empty() && model->joints.size() != kArmDof) {
    m.Fail("joints", "expected 6 joint names (base to TCP), or none to find them automatically");
  }
  m.Done();
  // The resolved copy is written into the run folder, so it names the model absolutely.
  resolved["model"]["mjcf"] = fs::absolute(model->mjcf).lexically_normal().string();
}

// physics: timestep, controller period (a whole multiple of it), joint speed limit.
void ReadPhysics(MapReader& top, Scenario* s) {
  MapReader p = top.Map("physics", true);
  s->timestep = p.Number("timestep", 0.001, Range{0.0, 0.01, true, false});
  s->controller_period = p.Number("controller_period", 2 * s->timestep, Range{0.0, 1.0, true});
  const double ratio = s->controller_period / s->timestep;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio || std::round(ratio) < 1) {
    p.Fail("controller_period", "expected a whole multiple of physics.timestep (" +
                                    std::to_string(s->timestep) + " s)");
  }
  s->substeps = static_cast<int>(std::round(ratio));
  s->max_joint_speed = p.Number("max_joint_speed", 2 * M_PI, Range::NonNegative());
  p.Done();
}

// environment: contact stiffness, friction and MuJoCo's friction impedance per run.
void ReadEnvironment(MapReader& top, Scenario* s) {
  MapReader e = top.Map("environment", true);
  e.String("friction_model", std::string("mjcf"), read::FrictionModelNames());  // expanded first
  if (e.Has("contact_time_constant")) {
    s->contact_time_constant =
        e.Number("contact_time_constant", std::nullopt, Range{0.0, 1.0, true});
    if (*s->contact_time_constant < 2 * s->timestep) {
      e.Fail("contact_time_constant", "expected at least 2 physics steps (" +
                                          std::to_string(2 * s->timestep) +
                                          " s): MuJoCo's soft contacts need it for stability");
    }
  }
  if (e.Has("contact_solimp")) {
    const Eigen::VectorXd v = e.Vector("contact_solimp", 3, std::nullopt, Range{0.0, 1.0, true});
    if (!(v[0] < 1 && v[1] < 1 && v[2] > 0 && v[2] <= 0.1)) {
      e.Fail("contact_solimp", "expected [d0, d_width, width]: impedances in (0, 1) and a width "
                               "in (0, 0.1] m");
    }
    s->contact_solimp = Vec3(v[0], v[1], v[2]);
  }
  if (e.Has("friction")) s->friction = e.Number("friction", std::nullopt, Range::Closed(0, 10));
  if (e.Has("impratio")) s->impratio = e.Number("impratio", std::nullopt, Range{0.0, 1e3, true});
  if (e.Has("condim")) s->condim = e.Integer("condim", std::nullopt, Range::Count(1, 6));
  if (s->condim && *s->condim != 1 && *s->condim != 3 && *s->condim != 4 && *s->condim != 6) {
    e.Fail("condim", "expected 1, 3, 4 or 6 (MuJoCo's contact dimensions), got " +
                         std::to_string(*s->condim));
  }
  if (e.Has("noslip_iterations")) {
    s->noslip_iterations = e.Integer("noslip_iterations", std::nullopt, Range::Count(0, 1000));
  }
  e.Done();
}

// render: camera (an MJCF camera or a preset), size, rate, overlays, GL options.
RenderSpec ReadRender(MapReader& top) {
  MapReader r = top.Map("render", true);
  RenderSpec rs;
  {
    MapReader c = r.Map("camera", true);
    rs.camera.name = c.String("name", std::string());
    // A free camera placed by its keys unless a preset is named.
    const bool placed = c.Has("lookat") || c.Has("distance") || c.Has("azimuth") ||
                        c.Has("elevation");
    const std::string preset = c.String("preset", std::string(placed ? "free" : "side"),
                                        {std::begin(kPresetNames), std::end(kPresetNames)});
    PresetFromName(preset, &rs.camera.preset);
    rs.camera.lookat = ReadVec3(c, "lookat", rs.camera.lookat);
    rs.camera.distance = c.Number("distance", rs.camera.distance, Range::Positive());
    rs.camera.azimuth = c.Number("azimuth", rs.camera.azimuth, Range::Any());
    rs.camera.elevation = c.Number("elevation", rs.camera.elevation, Range::Closed(-90, 90));
    c.Done();
  }
  rs.width = r.Integer("width", rs.width, Range::Count(16, 8192));
  rs.height = r.Integer("height", rs.height, Range::Count(16, 8192));
  rs.fps = r.Number("fps", rs.fps, Range{0.0, 1000.0, true});
  rs.slow_motion = r.Number("slow_motion", rs.slow_motion, Range{0.0, 1e4, true});
  rs.multisample = r.Bool("multisample", rs.multisample);
  const std::string ov = r.String("overlays", std::string("contact"), {"contact", "tcp", "none"});
  rs.overlays = ov == "contact" ? OverlayStyle::kContact
                : ov == "tcp"   ? OverlayStyle::kTcp
                                : OverlayStyle::kNone;
  rs.force_scale = r.Number("force_scale", 0.0, Range::NonNegative());
  rs.torque_scale = r.Number("torque_scale", 0.0, Range::NonNegative());
  rs.shadows = r.Bool("shadows", rs.shadows);
  rs.reflections = r.Bool("reflections", rs.reflections);
  rs.smooth_textures = r.Bool("smooth_textures", rs.smooth_textures);
  r.Done();
  return rs;
}

}  // namespace

std::vector<Bound> ReadBounds(MapReader& parent, const std::string& key) {
  std::vector<Bound> expect;
  MapReader e = parent.Map(key, true);
  for (const std::string& metric : e.Keys()) {
    if (!ops::IsKnownMetric(metric)) {
      std::string hint;
      size_t best = 4;
      for (const auto& m : ops::AllMetrics()) {
        if (EditDistance(metric, m.name) < best) best = EditDistance(metric, m.name), hint = m.name;
      }
      e.Fail(metric, "unknown metric" + (hint.empty() ? "" : "; did you mean '" + hint + "'?") +
                         " (docs/reference/metrics.md lists them)");
    }
    MapReader b = e.Map(metric);
    Bound bound;
    bound.metric = metric;
    bound.where = e.Where(metric);
    if (b.Has("min")) bound.min = b.Number("min", std::nullopt, Range::Any());
    if (b.Has("max")) bound.max = b.Number("max", std::nullopt, Range::Any());
    if (!bound.min && !bound.max) e.Fail(metric, "expected a map with 'min' and/or 'max'");
    if (bound.min && bound.max && *bound.min > *bound.max) b.Fail("min", "is above 'max'");
    b.Done({"min", "max"});
    expect.push_back(bound);
  }
  return expect;
}


Scenario LoadScenarioForReplay(const std::string& path) {
  SetReadingForReplay(true);
  try {
    Scenario s = LoadScenario(path);
    SetReadingForReplay(false);
    return s;
  } catch (...) {
    SetReadingForReplay(false);
    throw;
  }
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  // Its path goes into every JSON output (manifest, metrics, parts): UTF-8, or one line now.
  if (const size_t bad = FirstInvalidUtf8(path); bad != std::string::npos) {
    throw ScenarioError("scenario path '" + path.substr(0, bad) + "...': not UTF-8 (byte " +
                        std::to_string(bad + 1) + "); rename the file or its folder");
  }
  auto ctx = std::make_shared<ReadContext>();
  ctx->file = path;
  ctx->schema = &ScenarioSchema();
  YAML::Node root = LoadYamlFile(path, "scenario");
  if (!root.IsMap()) throw ScenarioError(path + ": expected a YAML map of scenario keys");
  for (const auto& o : overrides) {
    std::string key;
    ApplyOverride(root, o, &key);
    ctx->overrides[key] = o;
  }

  read::ExpandPresets(root);

  Scenario s;
  s.file = path;
  YAML::Node resolved(YAML::NodeType::Map);
  MapReader top(ctx, root, "", resolved);

  s.name = top.String("name", fs::path(path).stem().string());
  if (s.name.empty() || s.name.find_first_of("/\\") != std::string::npos || s.name == "." ||
      s.name == "..") {
    top.Fail("name", "expected a non-empty name without '/' (it names the output folder)");
  }
  s.description = top.String("description", std::string());

  ReadModel(top, path, ctx->overrides.count("model.mjcf") > 0, &s.model, resolved);

  ReadPhysics(top, &s);

  s.duration = top.Number("duration", std::nullopt, Range{0.0, 1e6, true});
  CheckStepCount(top, s);

  {
    MapReader i = top.Map("initial");
    if (i.Has("pose")) {
      if (i.Has("q") || i.Has("q_deg")) i.Fail("pose", "give either q / q_deg or pose, not both");
      MapReader pose = i.Map("pose");
      s.initial_pose = ReadPose(pose);
    } else {
      s.q0 = *ReadAngles6(i, "q", std::nullopt, true);
    }
    s.qd0 = i.Vector("qd", 6, Eigen::VectorXd(Vec6::Zero()), Range::Any());
    i.Done({"q", "q_deg", "pose"});
  }

  double t_phase = 0.0;
  auto phases = top.MapList("phases", true);
  for (size_t k = 0; k < phases.size(); ++k) {
    s.phases.push_back(ReadPhase(phases[k], k, k + 1 == phases.size(), path, s, &t_phase,
                                 resolved));
  }

  auto loads = top.MapList("loads", false);
  for (size_t k = 0; k < loads.size(); ++k) s.loads.push_back(ReadLoad(loads[k], k, s));

  {
    MapReader d = top.Map("drives", true);
    s.drives = ReadDrives(d);
  }
  {
    MapReader m = top.Map("sensor", true);
    s.sensor = ReadSensor(m);
  }
  s.plant = ReadPlant(top);
  if (s.plant.torque_constant_error_pct != Vec6::Zero() || s.plant.resistance_error_pct != Vec6::Zero()) {
    if (!s.drives.dc_motor) {
      top.Fail("plant", "motor errors need DC-motor drives (drives.model: dc_motor)");
    }
  }
  s.fixture = top.String("fixture", std::string());
  ReadEnvironment(top, &s);

  {
    MapReader o = top.Map("outputs", true);
    s.out_dir = o.String("dir", "runs/" + s.name);
    s.log_decimation = o.Integer("log_decimation", 1, Range::Count(1, 1e6));
    o.Done();
  }

  s.render = ReadRender(top);

  s.expect = ReadBounds(top, "expect");
  top.Done();
  s.resolved = resolved;
  return s;
}

std::string ResolvedYaml(const Scenario& s) {
  YAML::Emitter out;
  out.SetDoublePrecision(15);
  out << YAML::Comment("ftlab resolved scenario: every value explicit, after --set overrides");
  out << s.resolved;
  return std::string(out.c_str()) + "\n";
}

}  // namespace ftlab
