#include "model/arm_model.h"

#include "io/input_file.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <filesystem>
#include <map>
#include <mutex>
#include <limits>
#include <sstream>

#include "model/arm_state.h"
#include "model/mujoco_errors.h"

namespace ftlab {
namespace {

std::string NamesOfType(const mjModel* m, mjtObj type, int count,
                        const std::function<bool(int)>& keep = nullptr) {
  std::string out;
  for (int i = 0; i < count; ++i) {
    if (keep && !keep(i)) continue;
    const char* n = mj_id2name(m, type, i);
    if (!out.empty()) out += ", ";
    out += n ? n : ("#" + std::to_string(i));
  }
  return out.empty() ? "none" : out;
}

}  // namespace

bool InSubtree(const mjModel* m, int root, int body) {
  if (root < 0) return false;
  for (int b = body; b > 0; b = m->body_parentid[b]) {
    if (b == root) return true;
  }
  return root == 0;
}

ArmModel ArmModel::Load(const ArmNames& names) {
  InstallMujocoHandlers();
  char error[1024] = "";
  mjModel* m = nullptr;
  {
    // MuJoCo 2.2.2 does not promise a thread-safe XML compiler; parallel runs load one at a time.
    // Compiled models are kept per file (keyed by path, size and modification time) and each
    // caller gets a copy (0.1 ms instead of 3-6 ms for compiling), so the variants of a sweep do
    // not queue behind one another at the compiler.
    CheckInputFile(names.mjcf, 64 * kMiB, "MJCF model");  // MuJoCo would read a device forever
    static std::mutex load_mutex;
    // Within an InputSnapshot (a command, a sweep) a model is compiled once and every variant
    // runs that compile, even if the MJCF or an include is edited meanwhile.
    static std::map<std::string, std::pair<std::string, std::shared_ptr<mjModel>>> cache;
    std::lock_guard<std::mutex> lock(load_mutex);
    std::error_code ec;
    const auto size = std::filesystem::file_size(names.mjcf, ec);
    const auto mtime = std::filesystem::last_write_time(names.mjcf, ec);
    const unsigned long pinned = InputSnapshotGeneration();
    const std::string stamp =
        ec ? ""
        : pinned ? "snapshot " + std::to_string(pinned)
                 : std::to_string(size) + "@" + std::to_string(mtime.time_since_epoch().count());
    auto it = cache.find(names.mjcf);
    if (!stamp.empty() && it != cache.end() && it->second.first == stamp) {
      m = mj_copyModel(nullptr, it->second.second.get());
    } else {
      m = mj_loadXML(names.mjcf.c_str(), nullptr, error, sizeof(error));
      if (m && !stamp.empty()) {
        cache[names.mjcf] = {stamp, std::shared_ptr<mjModel>(mj_copyModel(nullptr, m), MjModelDeleter())};
      }
    }
  }
  if (!m) {
    throw ModelError(names.mjcf + ": cannot load MJCF: " +
                     (error[0] ? FoldLines(error) : std::string("unknown error")));
  }
  return FromModel(MjModelPtr(m), names, names.mjcf);
}

ArmModel ArmModel::FromModel(MjModelPtr model, const ArmNames& names, const std::string& label) {
  ArmModel arm;
  arm.model_ = std::shared_ptr<mjModel>(model.release(), MjModelDeleter());
  arm.label_ = label;
  arm.Resolve(names);
  return arm;
}

MjDataPtr ArmModel::MakeData() const {
  mjData* d = mj_makeData(model_.get());
  if (!d) Fail("cannot allocate mjData");
  return MjDataPtr(d);
}

void ArmModel::Fail(const std::string& what) const { throw ModelError(label_ + ": " + what); }

void ArmModel::Resolve(const ArmNames& names) {
  const mjModel* m = model_.get();
  auto find = [&](mjtObj type, const std::string& name, const char* kind, int count) {
    int id = name.empty() ? -1 : mj_name2id(m, type, name.c_str());
    if (id < 0) {
      Fail(std::string(kind) + " '" + name + "' not found (" + kind + "s in the model: " +
           NamesOfType(m, type, count) + ")");
    }
    return id;
  };

  tcp_site_ = find(mjOBJ_SITE, names.tcp_site, "site", m->nsite);
  const int tcp_body = m->site_bodyid[tcp_site_];
  ResolveJoints(names, tcp_body);
  if (names.ft_site.empty()) return;  // kinematics only (IK)
  ft_site_ = find(mjOBJ_SITE, names.ft_site, "site", m->nsite);
  ft_body_ = m->site_bodyid[ft_site_];

  auto sensor = [&](const std::string& name, mjtSensor type, const char* kind) {
    auto of_type = [&](int i) { return m->sensor_type[i] == type; };
    int id = name.empty() ? -1 : mj_name2id(m, mjOBJ_SENSOR, name.c_str());
    if (id < 0) {
      Fail(std::string(kind) + " sensor '" + name + "' not found (" + kind +
           " sensors in the model: " + NamesOfType(m, mjOBJ_SENSOR, m->nsensor, of_type) + ")");
    }
    if (m->sensor_type[id] != type) {
      Fail("sensor '" + name + "' is not a " + kind + " sensor (expected <" + kind + " site=\"" +
           names.ft_site + "\"/>)");
    }
    if (m->sensor_objtype[id] != mjOBJ_SITE || m->sensor_objid[id] != ft_site_) {
      const char* on = mj_id2name(m, mjOBJ_SITE, m->sensor_objid[id]);
      Fail(std::string(kind) + " sensor '" + name + "' is on site '" + (on ? on : "?") +
           "', expected the FT site '" + names.ft_site + "'");
    }
    return m->sensor_adr[id];
  };
  force_adr_ = sensor(names.force_sensor, mjSENS_FORCE, "force");
  torque_adr_ = sensor(names.torque_sensor, mjSENS_TORQUE, "torque");

  const char* ft_body_name = mj_id2name(m, mjOBJ_BODY, ft_body_);
  const std::string ft_body_str = ft_body_name ? ft_body_name : "?";
  if (ft_body_ == 0) Fail("FT site '" + names.ft_site + "' is on the world body");
  if (m->body_jntnum[ft_body_] != 0) {
    Fail("FT site '" + names.ft_site + "' is on body '" + ft_body_str +
         "', which has a joint; put it on a welded body between flange and tool (MuJoCo reports "
         "what the parent exerts on the child subtree)");
  }
  if (!InSubtree(m, ft_body_, tcp_body)) {
    Fail("TCP site '" + names.tcp_site + "' is not below the FT sensor body '" + ft_body_str +
         "'; the sensor must sit between flange and tool");
  }
}

void ArmModel::ResolveJoints(const ArmNames& names, int tcp_body) {
  const mjModel* m = model_.get();
  auto find = [&](const std::string& name) {
    const int id = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (id < 0) {
      Fail("joint '" + name + "' not found (joints in the model: " +
           NamesOfType(m, mjOBJ_JOINT, m->njnt) + ")");
    }
    return id;
  };
  // The arm joints: every joint on the path world -> TCP body, base first.
  std::vector<int> chain;
  for (int b = tcp_body; b > 0; b = m->body_parentid[b]) {
    for (int j = m->body_jntadr[b] + m->body_jntnum[b] - 1; j >= m->body_jntadr[b]; --j) {
      chain.insert(chain.begin(), j);
    }
  }
  auto joint_name = [&](int j) {
    const char* n = mj_id2name(m, mjOBJ_JOINT, j);
    return std::string(n ? n : "#" + std::to_string(j));
  };
  std::string chain_names;
  for (int j : chain) chain_names += (chain_names.empty() ? "" : ", ") + joint_name(j);
  if (!names.joints.empty()) {
    if (names.joints.size() != kArmDof) Fail("expected 6 arm joints to be listed");
    std::vector<int> listed;
    for (const auto& n : names.joints) listed.push_back(find(n));
    if (listed != chain) {
      Fail("listed joints do not match the chain from base to TCP site '" + names.tcp_site +
           "' (chain: " + chain_names + ")");
    }
  }
  if (chain.size() != kArmDof) {
    Fail("expected 6 joints between the world and TCP site '" + names.tcp_site + "', found " +
         std::to_string(chain.size()) + " (" + chain_names + ")");
  }
  for (int i = 0; i < kArmDof; ++i) {
    const int j = chain[i];
    if (m->jnt_type[j] != mjJNT_HINGE) Fail("joint '" + joint_name(j) + "' is not a hinge");
    joint_[i] = j;
    joint_names_.push_back(joint_name(j));
    qpos_adr_[i] = m->jnt_qposadr[j];
    dof_adr_[i] = m->jnt_dofadr[j];
    const bool limited = m->jnt_limited[j];
    q_min_[i] = limited ? m->jnt_range[2 * j] : -std::numeric_limits<double>::infinity();
    q_max_[i] = limited ? m->jnt_range[2 * j + 1] : std::numeric_limits<double>::infinity();
    actuator_[i] = -1;
    for (int a = 0; a < m->nu; ++a) {
      const bool motor = m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == j &&
                         m->actuator_gaintype[a] == mjGAIN_FIXED &&
                         m->actuator_biastype[a] == mjBIAS_NONE && m->actuator_dyntype[a] == mjDYN_NONE;
      if (!motor) continue;
      if (actuator_[i] >= 0) Fail("joint '" + joint_name(j) + "' has more than one motor actuator");
      actuator_[i] = a;
    }
    if (actuator_[i] < 0) {
      Fail("joint '" + joint_name(j) + "' has no <motor> actuator (torque drive) acting on it");
    }
    const int a = actuator_[i];
    gear_[i] = m->actuator_gear[6 * a] * m->actuator_gainprm[mjNGAIN * a];
    if (gear_[i] == 0) Fail("motor on joint '" + joint_name(j) + "' has zero gain");
    torque_limit_[i] = m->actuator_ctrllimited[a]
                           ? std::abs(gear_[i]) * std::max(std::abs(m->actuator_ctrlrange[2 * a]),
                                                           std::abs(m->actuator_ctrlrange[2 * a + 1]))
                           : std::numeric_limits<double>::infinity();
  }
  base_body_ = m->jnt_bodyid[joint_[0]] > 0 ? m->body_parentid[m->jnt_bodyid[joint_[0]]] : 0;
  {
    MjDataPtr d = MakeData();
    mj_kinematics(m, d.get());
    R_WB_ = BodyRotation(d.get(), base_body_);
  }
}

}  // namespace ftlab
